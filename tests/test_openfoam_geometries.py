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
from openfoam_cases.geometry.spacing import level_first_cell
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


def _fill_growth(length, cells, first):
    """The growth a cell of ``cells`` cells from ``first`` that fill ``length`` (bisection)."""
    lo, hi = 1.0 + 1e-12, 4.0
    for _ in range(200):
        g = 0.5 * (lo + hi)
        lo, hi = (g, hi) if first * (g**cells - 1) / (g - 1) < length else (lo, g)
    return 0.5 * (lo + hi)


def _nodes_on(points, a, b):
    """Distances from ``a`` of the mesh points on the segment a -> b (z = 0), sorted."""
    a, b = np.asarray(a), np.asarray(b)
    t = (b - a) / np.linalg.norm(b - a)
    p = points[points[:, 2] < 1e-9][:, :2] - a
    along, off = p @ t, np.abs(p @ np.array([-t[1], t[0]]))
    on = (off < 1e-9) & (along > -1e-9) & (along < np.linalg.norm(b - a) + 1e-9)
    return np.sort(along[on])


def test_turek_hron_layer(tmp_path):
    """fluid.layer on the benchmark: the first cell beside the flag, on the cylinder and
    along the flag at its root is the layer's on every level (the coarse level's growth
    being the one that fills each edge: 6 and 8 cells cannot reach an even core), the
    coarse nodes are nodes of fine, the wake's rows end even at the outlet, the cells at
    the tip are end_cell's and the wake starts from them; the blocks still meet face to
    face at the same cell count."""
    first, end, growth = 2e-3, 8e-3, 1.15  # the default first cell, by its documented value
    cx, cy, h = 0.2, 0.2, THICKNESS / 2
    root = math.sqrt(RADIUS**2 - h**2)
    c45 = (cx + RADIUS / math.sqrt(2), cy + RADIUS / math.sqrt(2))
    # (edge, its start and end, coarse cells): beside the flag at the box edge, radially at
    # 45 degrees, along the flag's face from its root to the box
    edges = {
        "row": ((cx + 0.1, cy + h), (cx + 0.1, cy + 0.1), 6),
        "radial": (c45, (cx + 0.1, cy + 0.1), 8),
        "flag": ((cx + root, cy + h), (cx + 0.1, cy + h), 8),
    }
    nodes, reports = {}, {}
    for level in ("coarse", "medium", "fine"):
        for layered in (False, True):
            fluid = {"geometry": "turek_hron", "density": 1000.0, "viscosity": 1.0,
                     "mesh": level, "dt": 1e-3}  # fmt: skip
            if layered:
                fluid["layer"] = {"end_cell": end}
            elif level != "coarse":
                continue
            scene = parse_scene(
                {
                    "beam": {"clamp": [ROOT, 0.2], "length": 0.6 - ROOT, "elements": 20},
                    "time": {"end": 0.01},
                    "fluid": fluid,
                }
            )
            case = build_case(scene, tmp_path / f"{level}{'L' if layered else ''}")
            r = reports[level, layered] = case.mesh_report
            assert r.ok, r.summary()
            with FoamFile(case.path / "constant/polyMesh/boundary") as f:
                assert "defaultFaces" not in dict(f[None])  # no unmatched block faces
            if layered:
                points = np.asarray(FoamFile(case.path / "constant/polyMesh/points")[None])
                nodes[level] = {k: _nodes_on(points, a, b) for k, (a, b, _) in edges.items()}
                nodes[level]["outlet"] = _nodes_on(points, (2.5, cy + h), (2.5, cy + 0.1))
                nodes[level]["wake"] = _nodes_on(points, (0.6, cy + h), (2.5, cy + h))
                nodes[level]["tip"] = _nodes_on(points, (0.3, cy + h), (0.6, cy + h))
                nodes[level]["arc"] = np.asarray(
                    sorted(
                        RADIUS * math.atan2(y - cy, x - cx)
                        for x, y, z in points
                        if z < 1e-9 and abs(math.hypot(x - cx, y - cy) - RADIUS) < 1e-9
                        and 0 < math.atan2(y - cy, x - cx) <= math.pi / 4 + 1e-9
                    )
                )  # fmt: skip
    assert reports["coarse", True].cells == reports["coarse", False].cells == 2096
    for level, s in (("coarse", 1.0), ("medium", 2**0.5)):
        for key, (a, b, cells) in edges.items():
            g = _fill_growth(math.dist(a, b), cells, first)
            assert g > growth  # the coarse edge is too short a row for the layer's growth
            expected = level_first_cell(first, g, s)
            assert expected == pytest.approx(first * (g ** (1 / s) - 1) / (g - 1), rel=1e-12)
            assert nodes[level][key][1] - nodes[level][key][0] == pytest.approx(expected, rel=1e-6)
        # on the cylinder, along the arc from the flag root (6 coarse cells over 29 mm)
        arc = nodes[level]["arc"]
        g = _fill_growth(RADIUS * (math.pi / 4 - math.asin(h / RADIUS)), 6, first)
        assert arc[1] - arc[0] == pytest.approx(level_first_cell(first, g, s), rel=1e-6)
        # the outlet's rows are even; the tip's cells end_cell's (16 cells reach the core
        # at 1.15) and the wake starts from the tip's cell
        rows = {"coarse": 6, "medium": 8}[level]
        outlet = nodes[level]["outlet"]
        assert outlet.size == rows + 1 and np.diff(outlet) == pytest.approx(0.09 / rows)
        tip_cell = np.diff(nodes[level]["tip"])[-1]
        assert tip_cell == pytest.approx(level_first_cell(end, growth, s), rel=1e-6)
        assert np.diff(nodes[level]["wake"])[0] == pytest.approx(tip_cell, rel=1e-6)
    for key in ("row", "radial", "flag"):  # Richardson's family: every coarse node is fine's
        assert nodes["fine"][key][::2] == pytest.approx(nodes["coarse"][key], abs=1e-9)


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
