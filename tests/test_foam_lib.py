"""Our OpenFOAM library: it builds against Debian's OpenFOAM, loads, and its rbf mesh motion
holds a tip rotation of 1.5 rad where the stock Laplacian folds the mesh."""

import shutil

import numpy as np
import pytest

from openfoam_cases import build_case
from openfoam_cases.foam_lib import TYPES, check_library
from openfoam_cases.level_map import move_mesh_to
from openfoam_cases.mesh_quality import mesh_at
from openfoam_cases.prescribed import TravellingWave, centre_line
from peh_scene import parse_scene

pytestmark = [
    pytest.mark.openfoam,
    pytest.mark.skipif(shutil.which("moveDynamicMesh") is None, reason="OpenFOAM not on PATH"),
]


def test_the_library_links_and_defines_its_types(library):
    check_library(library)  # raises on an undefined symbol or a missing type name
    assert all(t.encode() in library.read_bytes() for t in TYPES)


def _case(path, motion, **fluid):
    """A channel case of 24 cells along a 20-element beam with the given mesh motion."""
    scene = parse_scene({
        "beam": {"elements": 20},
        "time": {"end": 0.01},
        "fluid": {"cells_along_beam": 24, "dt": 1.0e-3, "mesh_motion": motion, **fluid},
    })  # fmt: skip
    return build_case(scene, path)


def _peak_shape(case, rotation, deflection):
    """Lumped points and angles of a standing wave's peak with that tip rotation (rad)
    and deflection (m)."""
    s = np.asarray(case.s)
    wave = TravellingWave.with_tip(s[-1], deflection, rotation, frequency=10.0)
    return centre_line(lambda q: wave.psi(q, 0.025), s, tuple(case.manifest.origin), 0.0)


def _moved(tmp_path, motion, rotation, deflection, name=None, **fluid):
    """A coarse-ish channel case moved to a standing wave's peak shape; checkMesh of it."""
    case = _case(tmp_path / (name or motion), motion, **fluid)
    points, angles = _peak_shape(case, rotation, deflection)
    moved = move_mesh_to(case, points, angles)
    return case, moved, points, mesh_at(case.path, moved.name)


def test_rbf_motion_holds_a_tip_rotation_of_1p5_rad_where_the_laplacian_folds(tmp_path, library):
    # 1.5 rad with 0.2 m of tip deflection in the 0.6 m channel (at 0.15 m the stock motion
    # holds too: 60 deg against 71)
    _, _, _, stock = _moved(tmp_path, "laplacian", 1.5, 0.2)
    case, moved, points, rbf = _moved(tmp_path, "rbf", 1.5, 0.2)
    assert stock["wrongly_oriented_faces"] > 0
    assert rbf["wrongly_oriented_faces"] == 0 and rbf["min_volume"] > 0
    # the target: below 70 deg (about 60 here)
    assert rbf["max_non_orthogonality"] < 70
    # the beam keeps the lumped points' positions: the moved tip is where it was sent
    import pyvista as pv

    reader = pv.POpenFOAMReader(str(case.path / "case.foam"))
    reader.set_active_time_value(float(moved.name))
    reader.enable_all_patch_arrays()
    beam = reader.read()["boundary"][case.manifest.beam_patches[0]].points[:, :2]
    tip = beam[np.argmax(np.linalg.norm(beam - case.manifest.origin, axis=1))]
    assert np.linalg.norm(tip - points[-1]) < 1e-6


def test_rbf_motion_on_two_ranks_moves_the_mesh_as_in_serial(tmp_path, library):
    """The control points are chosen over all ranks, so a decomposed case moves the same."""
    from foamlib import FoamFile

    moved = {}
    for ranks in (1, 2):
        case = _case(tmp_path / f"ranks{ranks}", "rbf")
        points, angles = _peak_shape(case, 1.5, 0.2)
        written = move_mesh_to(case, points, angles, processes=ranks)
        moved[ranks] = np.asarray(FoamFile(written / "polyMesh/points")[None])
    rest_points = np.asarray(FoamFile(tmp_path / "ranks1/constant/polyMesh/points")[None])
    assert np.abs(moved[1] - rest_points).max() > 0.1
    assert np.abs(moved[2] - moved[1]).max() < 1e-9


def test_the_rotation_layer_and_the_sliding_walls_are_what_hold_1p5_rad(tmp_path, library):
    """The beam's displacement alone, interpolated to walls held in place, shears the cells
    by about the tip rotation (80 deg and more at 1.5 rad); each of the two parts removes
    one of the two shears (next to the beam, next to the walls)."""
    worst = {}
    for name, fluid in {"neither": {"rbf_layer": 0.0, "rbf_sliding_walls": False},
                        "layer": {"rbf_sliding_walls": False},
                        "both": {}}.items():  # fmt: skip
        worst[name] = _moved(tmp_path, "rbf", 1.5, 0.2, name=name, **fluid)[3]
    angle = {k: v["max_non_orthogonality"] for k, v in worst.items()}
    assert angle["neither"] > 75 and angle["layer"] > 75
    assert angle["both"] < angle["neither"] - 15


def test_sliding_wall_points_stay_on_their_walls(tmp_path, library):
    from foamlib import FoamFile

    case, moved, _, _ = _moved(tmp_path, "rbf", 1.5, 0.2)
    rest = np.asarray(FoamFile(case.path / "constant/polyMesh/points")[None])
    now = np.asarray(FoamFile(moved / "polyMesh/points")[None])
    for y in (rest[:, 1].min(), rest[:, 1].max()):  # the bottom and top walls
        wall = np.abs(rest[:, 1] - y) < 1e-12
        assert np.abs(now[wall, 1] - y).max() < 1e-12
        assert np.abs(now[wall, 0] - rest[wall, 0]).max() > 1e-3  # they slid
    for x in (rest[:, 0].min(), rest[:, 0].max()):  # the inlet and outlet
        ends = np.abs(rest[:, 0] - x) < 1e-12
        assert np.abs(now[ends, 0] - x).max() < 1e-12


def test_a_curved_wall_is_held_and_the_straight_ones_slide(tmp_path, library):
    """Turek-Hron's cylinder is curved: its points stay fixed; the channel's straight walls,
    inlet and outlet slide. The rotation layer lies along the bar's normal at rest."""
    from foamlib import FoamFile

    from openfoam_cases.geometry.turek_hron import RADIUS

    root = 0.2 + (RADIUS**2 - 0.01**2) ** 0.5
    scene = parse_scene({
        "beam": {"clamp": [root, 0.2], "length": 0.6 - root, "elements": 20},
        "time": {"end": 0.003},
        "fluid": {"geometry": "turek_hron", "density": 1000.0, "viscosity": 1.0,
                  "inlet_velocity": 1.0, "dt": 1e-3, "mesh_motion": "rbf"},
    })  # fmt: skip
    case = build_case(scene, tmp_path / "th", end_time=0.003)
    coeffs = FoamFile(case.path / "constant/dynamicMeshDict")["rbfBeamDisplacementCoeffs"]
    assert list(coeffs["fixedPatches"]) == ["cylinder"]
    assert set(coeffs["slidingPatches"]) == {"inlet", "outlet", "bottom", "top"}
    assert coeffs["layerDistance"] == pytest.approx(0.005 * scene.beam.length)
    assert list(coeffs["layerNormal"]) == [0.0, 1.0, 0.0]


@pytest.mark.parametrize("sliding", [True, False])
def test_every_wall_holds_every_second_of_its_points(tmp_path, library, sliding):
    """fixedStride counts patch by patch: counted over all the walls at once, the channel's
    two walls alternated in coordinate order and the top one got no control point, so a
    beam deflected towards it pushed the cells there through it (the prescribed bed
    diverged at 0.054 s)."""
    import re

    case, *_ = _moved(tmp_path, "rbf", 1.0, 0.14, rbf_sliding_walls=sliding)
    log = (case.path / "log.moveDynamicMesh").read_text()
    line = re.search(r"control points of the walls:(.*)", log).group(1)
    held = {name: (int(a), int(b)) for name, a, b in re.findall(r"(\w+) (\d+)/(\d+)", line)}
    assert set(held) == {"inlet", "outlet", "top", "bottom"}
    for name, (taken, points) in held.items():
        assert taken == (points + 1) // 2, name


@pytest.mark.slow  # 1500 coupled steps from rest: 15 min beside another run
def test_the_flag_at_20_m_s_passes_where_the_laplacian_stopped_with_a_valid_mesh(tmp_path, library):
    """The paper's flag at 20 m/s and 20 kg/m^3, coupled, from rest, with the rbf motion:
    with the stock Laplacian pimpleFoam stopped at 0.502 s at 1.11 rad of tip rotation
    (benchmarks/measured/mesh_motion.*); here the run goes on to 0.6 s past 1.2 rad, every
    step converged and every written mesh valid."""
    import json
    import subprocess
    import sys
    from pathlib import Path

    from openfoam_cases.mesh_quality import worst_mesh

    root = Path(__file__).resolve().parents[1]
    sets = {"circuit.coupling": "one_way", "circuit.resistance": 5.0e4,
            "loads.pulse.force": 40.0, "fluid.mesh": "coarse", "fluid.dt": 4.0e-4,
            "coupling.tolerance": 1.0e-4, "fluid.outer_tolerance": 1.0e-4,
            "fluid.mesh_flux_tolerance": 1.0e-2, "fluid.inlet_velocity": 20.0,
            "fluid.density": 20.0, "fluid.mesh_motion": "rbf", "time.span": 0.6}  # fmt: skip
    out = tmp_path / "v20"
    cmd = [sys.executable, "-m", "beam_solver", "fsi", str(root / "config/scenes/paper_flag.yaml"),
           "--out", str(out), "--quiet"]  # fmt: skip
    for key, value in sets.items():
        cmd += ["--set", f"{key}={value}"]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=3600)
    # 3: no limit cycle by the span's end (the flag is still beating), an answer here
    assert proc.returncode in (0, 3), proc.stderr[-3000:]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["end_time"] == pytest.approx(0.6, abs=1e-6)
    coupling = summary["coupling"]
    assert coupling["steps"] == 1500 and coupling["unconverged_steps"] == 0
    with np.load(out / "beam.npz") as beam:
        assert np.abs(beam["psi"][:, -1]).max() > 1.2
    mesh = worst_mesh(out / "fluid")
    assert mesh["checked_times"] >= 50
    assert mesh["wrongly_oriented_faces"] == 0 and mesh["max_non_orthogonality"] < 70
