"""A warm start at another mesh level: the new mesh sits on the source's beam, the flow is
the source's, and the run goes on from the source's time."""

import json
import shutil

import numpy as np
import pytest
import pyvista as pv
from scipy.interpolate import LinearNDInterpolator
from small_flag import SCENE as BASE

from beam_solver.coupling.run_fsi import run_fsi
from peh_scene import parse_scene

pytestmark = [
    pytest.mark.openfoam,
    pytest.mark.skipif(shutil.which("pimpleFoam") is None, reason="pimpleFoam not on PATH"),
]

SCENE = {
    **BASE,
    "loads": {"pulse": {"force": 40.0, "start": 0.0, "duration": 0.01}},
    "fluid": {**BASE["fluid"], "cells_along_beam": 16, "outer_tolerance": 1.0e-6},
    "time": {"end": 0.015, "rho_inf": 0.8},
    "output": {"stations": 201},  # the centre line finely enough to compare with
}


def _read(case, time):
    """The case at ``time``: its internal mesh (cell data U, p) and beam patches."""
    (case / "case.foam").touch()
    reader = pv.POpenFOAMReader(str(case / "case.foam"))
    reader.set_active_time_value(time)
    reader.enable_all_patch_arrays()
    data = reader.read()
    patches = json.loads((case / "peh-case.json").read_text())["beam_patches"]
    beam = [data["boundary"][n] for n in patches]
    return data["internalMesh"], pv.merge(beam)


def _distance_to_line(points, line):
    """Distance of each point (m, 2) to the polyline ``line`` (n, 2)."""
    a, b = line[:-1], line[1:]
    ab = b - a
    w = np.clip(np.einsum("mkd,kd->mk", points[:, None] - a, ab) / (ab**2).sum(1), 0, 1)
    nearest = a + w[..., None] * ab
    return np.linalg.norm(points[:, None] - nearest, axis=2).min(axis=1)


def test_a_finer_level_starts_on_the_coarse_levels_beam_and_flow(tmp_path):
    coarse = parse_scene(SCENE)
    run_fsi(coarse, tmp_path / "coarse", progress=False)
    t0 = 0.015
    finer = {**SCENE, "fluid": {**SCENE["fluid"], "cells_along_beam": 20, "dt": 5.0e-4}}
    finer["time"] = {"end": 0.0175, "rho_inf": 0.8}
    summary = run_fsi(parse_scene(finer), tmp_path / "fine", progress=False,
                      warm_start=tmp_path / "coarse")  # fmt: skip
    warm = json.loads((tmp_path / "fine/warm_start.json").read_text())
    assert warm["time"] == pytest.approx(t0)
    assert warm["cells"][1] > 1.3 * warm["cells"][0]
    assert np.load(tmp_path / "fine/beam.npz")["t"][0] == pytest.approx(t0)
    assert summary["coupling"]["unconverged_steps"] == 0

    # the mesh at the start: the finer beam surface (a baffle) passes through the beam's
    # centre line at the lumped points (between them the patch is interpolated), though
    # the beam has moved by far more than the tolerance
    src_cells, _ = _read(tmp_path / "coarse/fluid", t0)
    new_cells, new_beam = _read(tmp_path / "fine/fluid", t0)
    with np.load(tmp_path / "coarse/beam.npz") as beam:
        k = int(np.argmin(np.abs(beam["t"] - t0)))
        line = np.column_stack([beam["x"][k], beam["z"][k]])
    rest = json.loads((tmp_path / "fine/fluid/peh-case.json").read_text())
    lumped = np.asarray(rest["s"]) + rest["origin"][0]  # x of the lumped points at rest
    moved = np.abs(line[:, 1] - line[0, 1]).max()
    assert moved > 1e-3
    # the patch's vertices that sit at lumped points (20 cells along the beam, 11 points)
    _, at_rest = _read(tmp_path / "fine/fluid", 0.0)
    vertex = np.abs(at_rest.points[:, 0][:, None] - lumped[None, :]).min(axis=1) < 1e-6
    assert vertex.sum() >= 2 * lumped.size  # front and back of each point
    assert _distance_to_line(new_beam.points[vertex, :2], line).max() < 0.02 * moved

    # the flow at the start: the coarse flow, against a linear interpolation of the coarse
    # cell values to the new cell centres (scipy; mapFields did the mapping). In the cells
    # where the coarse flow differs from the fresh case's uniform inflow by more than
    # 1 m/s (about the beam), a case left unmapped would be off by all of it
    old_c, new_c = (c.cell_centers().points[:, :2] for c in (src_cells, new_cells))
    for name, uniform in (("Ux", 15.0), ("p", 0.0)):
        values = [c.cell_data[name[0]] for c in (src_cells, new_cells)]
        if name == "Ux":
            values = [v[:, 0] for v in values]
        ref = LinearNDInterpolator(old_c, values[0])(new_c)
        disturbed = np.isfinite(ref) & (np.abs(ref - uniform) > (1.0 if name == "Ux" else 0.0))
        off = np.abs(values[1] - ref)[disturbed]
        if name == "Ux":
            assert disturbed.sum() > 50
            # relative to the disturbance; near the walls the two interpolations differ
            assert np.median(off / np.abs(ref - uniform)[disturbed]) < 0.3
        else:
            assert np.median(off) < 0.02 * np.nanmax(np.abs(ref))
