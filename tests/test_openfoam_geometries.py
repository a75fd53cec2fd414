"""The Turek-Hron geometry and cases one brings (inclined beam included)."""

from __future__ import annotations

import math
import shutil

import numpy as np
import pytest
from foamlib import FoamCase, FoamFieldFile, FoamFile
from numpy.testing import assert_allclose

from openfoam_cases import BuildError, FluidRun, build_case, have_openfoam
from openfoam_cases.foam import run_utility
from openfoam_cases.geometry.turek_hron import RADIUS, THICKNESS
from openfoam_cases.shim import build_shim, find_shim
from peh_scene import parse_scene

pytestmark = [
    pytest.mark.openfoam,
    pytest.mark.skipif(not have_openfoam("pimpleFoam"), reason="pimpleFoam not on PATH"),
]

ROOT = 0.2 + math.sqrt(RADIUS**2 - (THICKNESS / 2) ** 2)  # flag root on the cylinder, m


@pytest.fixture(scope="module", autouse=True)
def shim():
    return find_shim() or build_shim()


def run_at_rest(case, steps: int) -> np.ndarray:
    """Run the case with the beam held at rest; returns the lumped points after checking
    that pimpleFoam took ``steps`` steps and ended normally."""
    with FluidRun(case) as fluid:
        pts, ang = fluid.rest()
        taken = 0
        while (ex := fluid.wait_forces()) is not None:
            taken += ex.new_step
            fluid.send_motion(pts, ang)
    assert taken == steps and fluid.proc.returncode == 0
    return pts


def test_turek_hron_case(tmp_path):
    scene = parse_scene(
        {
            "beam": {"clamp": [ROOT, 0.2], "length": 0.6 - ROOT, "elements": 20},
            "time": {"end": 0.003},
            "fluid": {
                "geometry": "turek_hron",
                "density": 1000.0,
                "viscosity": 1.0,
                "inlet_velocity": 1.0,
                "dt": 1e-3,
                "outer_correctors": 2,
            },
        }
    )
    case = build_case(scene, tmp_path / "th", end_time=0.003)
    r = case.mesh_report
    assert r.ok, r.summary()
    assert_allclose(r.bounds[0][:2], (0.0, 0.0), atol=1e-12)
    assert_allclose(r.bounds[1][:2], (2.5, 0.41), atol=1e-12)
    inlet = np.asarray(FoamFieldFile(case.path / "0/U").boundary_field["inlet"]["value"])
    assert inlet[:, 0].max() == pytest.approx(1.5, rel=0.01)  # parabolic, mean 1 m/s
    pts = run_at_rest(case, steps=3)
    assert_allclose(pts[[0, -1]], [[ROOT, 0.2], [0.6, 0.2]])


def test_turek_hron_wall_grading(tmp_path):
    """Graded blocks still meet face to face; the wall cells shrink as the grading says."""
    reports = {}
    for grading in (1.0, 3.0):
        scene = parse_scene(
            {
                "beam": {"clamp": [ROOT, 0.2], "length": 0.6 - ROOT, "elements": 20},
                "time": {"end": 0.01},
                "fluid": {"geometry": "turek_hron", "wall_grading": grading, "dt": 1e-3},
            }
        )
        reports[grading] = build_case(scene, tmp_path / f"g{grading}").mesh_report
        assert reports[grading].ok, reports[grading].summary()
    assert reports[3.0].cells == reports[1.0].cells
    # smallest cell: at the flag root, graded radially (8 cells) and along the arc
    # (6 cells) by 3: (3^(1/7) - 1) / (3^(8/7) - 1) * 8 * (3^(1/5) - 1) / (3^(6/5) - 1) * 6
    expected = 0.543 * 0.539
    assert reports[3.0].min_volume / reports[1.0].min_volume == pytest.approx(expected, rel=0.1)


def test_channel_plate_with_round_ends(tmp_path):
    """A plate 7 mm thick instead of the baffle: one row of cells more, both ends half
    circles (the tip at clamp + length, the leading edge h before the clamp), the three beam
    patches, and a coupled case that runs at rest."""
    t = 0.007
    scene = parse_scene(
        {
            "beam": {"elements": 20},
            "time": {"end": 0.003},
            "fluid": {"flag_thickness": t, "dt": 1e-3, "outer_correctors": 2},
        }
    )
    case = build_case(scene, tmp_path / "plate", end_time=0.003)
    r = case.mesh_report
    assert r.ok, r.summary()
    # 4416 baffle cells + the rows before (12) and behind (40) the plate, 2 cells thick
    assert r.cells == 4416 + 2 * (12 + 40)
    assert case.manifest.beam_patches == ["flapTop", "flapBottom", "flapTip"]
    points = np.asarray(FoamFile(case.path / "constant/polyMesh/points")[None])
    with FoamFile(case.path / "constant/polyMesh/boundary") as f:
        boundary = dict(f[None])
    offsets, flat = FoamFile(case.path / "constant/polyMesh/faces")[None]  # faceCompactList

    def patch_points(name):
        start, n = boundary[name]["startFace"], boundary[name]["nFaces"]
        return points[np.unique(flat[offsets[start] : offsets[start + n]])]

    tip, root, top = (patch_points(k) for k in ("flapTip", "flapRoot", "flapTop"))
    assert tip[:, 0].max() == pytest.approx(0.12 + 0.58, abs=1e-9)  # the tip's far point
    assert root[:, 0].min() == pytest.approx(0.12 - t / 2, abs=1e-9)  # the leading edge
    assert_allclose(np.hypot(tip[:, 0] - (0.7 - t / 2), tip[:, 1] - 0.3), t / 2, rtol=1e-6)
    assert_allclose(top[:, 1], 0.3 + t / 2, atol=1e-12)
    run_at_rest(case, steps=3)


@pytest.fixture(scope="module")
def own_case(tmp_path_factory):
    """A plain 2D channel case rotated by 20 degrees about z, with no coupling in it."""
    root = tmp_path_factory.mktemp("own")
    built = build_case(
        parse_scene(
            {"beam": {"elements": 8}, "time": {"end": 0.1}, "fluid": {"cells_along_beam": 12}}
        ),
        root / "built",
    )
    own = root / "own"
    shutil.copytree(built.path, own)
    for rel in ("constant/dynamicMeshDict", "system/lumpedPointMovement",
                "0/pointDisplacement", "peh-case.json"):  # fmt: skip
        (own / rel).unlink()
    shutil.rmtree(own / "comms")
    run_utility("transformPoints", own, ["-rollPitchYaw", "(0 0 20)"])
    return own


def own_scene(path, **case):
    a = math.radians(20.0)
    clamp = (0.12 * math.cos(a) - 0.3 * math.sin(a), 0.12 * math.sin(a) + 0.3 * math.cos(a))
    spec = {"path": str(path), "beam_patches": ["flapTop", "flapBottom"], **case}
    return parse_scene(
        {
            "beam": {"clamp": list(clamp), "direction": a, "elements": 8},
            "time": {"end": 0.003},
            "fluid": {"geometry": "existing", "case": spec, "outer_correctors": 2},
        }
    )


def test_inclined_case_of_ones_own_runs_at_rest_without_moving(own_case, tmp_path):
    case = build_case(own_scene(own_case), tmp_path / "c", end_time=0.003)
    lp = FoamFile(case.path / "system/lumpedPointMovement")
    assert_allclose(lp["axis"], [math.cos(math.radians(20)), math.sin(math.radians(20)), 0])
    with FoamCase(case.path).control_dict as f:
        f["writeInterval"] = 0.003
    with FluidRun(case) as fluid:
        pts, ang = fluid.rest()
        while fluid.wait_forces() is not None:
            fluid.send_motion(pts, ang)
    assert fluid.proc.returncode == 0
    disp = FoamFieldFile(case.path / "0.003/pointDisplacement").internal_field
    assert np.abs(np.asarray(disp)).max() < 1e-10  # rest positions = no motion


def test_case_of_ones_own_refusals(own_case, tmp_path):
    with pytest.raises(BuildError, match=r"no patch 'flapTp'.*did you mean 'flapTop'"):
        build_case(own_scene(own_case, beam_patches=["flapTp", "flapBottom"]), tmp_path / "a")
    bad = tmp_path / "compressible"
    shutil.copytree(own_case, bad)
    with FoamCase(bad).control_dict as f:
        f["application"] = "rhoPimpleFoam"
    with pytest.raises(BuildError, match="rhoPimpleFoam is not an incompressible solver"):
        build_case(own_scene(bad), tmp_path / "b")
    flat = tmp_path / "three_d"
    shutil.copytree(own_case, flat)
    text = (flat / "constant/polyMesh/boundary").read_text()
    (flat / "constant/polyMesh/boundary").write_text(
        text.replace("type            empty;", "type            wall;")
    )
    with pytest.raises(BuildError, match="must be 2D in the x-y plane"):
        build_case(own_scene(flat), tmp_path / "c")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["compressible", "three_d"]
