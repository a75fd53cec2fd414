"""Our second-order wall shear stress (secondOrderWallShearStress, in our OpenFOAM library)
against exact channel flows and OpenFOAM's own wallShearStress.

A plane channel between walls at y = 0 and y = H, its cells graded towards both walls,
with an exact velocity field imposed at the cell centres (and on the boundaries); both
function objects run once on it (``pimpleFoam -postProcess``), with the project's own
schemes (templates/system). Poiseuille's parabola is exact for our quadratic and off by
half the first cell's height for the one-sided gradient; Couette's line (walls moving) is
exact for both, as is a rigid rotation's zero stress on walls that turn with it; on the
flag's own layer a Stokes layer's stress is 0.7 % off in ours, 5.7 % in OpenFOAM's. Last,
a case the project builds with ``fluid.wall_gradient: second_order`` hands ours over.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from foamlib import FoamCase, FoamFieldFile, FoamFile

from openfoam_cases import have_openfoam
from openfoam_cases.case_setup import write_dict
from openfoam_cases.foam import foamlib_runs, run_utility

pytestmark = [
    pytest.mark.openfoam,
    pytest.mark.skipif(not have_openfoam("pimpleFoam"), reason="OpenFOAM not on PATH"),
]

TEMPLATES = Path(__file__).resolve().parents[1] / "openfoam_cases/templates"
NU = 0.01  # m^2/s, templates/constant/transportProperties
H = 1.0  # m, the channel's height
WALLS = ("bottom", "top")


def _block_mesh(cells_y: int, growth: float, height: float) -> dict:
    """A 1 m x ``height`` channel, 4 cells along, ``cells_y`` across (even, or 1): each half
    grows by ``growth`` from its wall."""
    half = cells_y // 2
    ratio = growth ** (half - 1)  # last over first cell of a half
    grading = [[0.5, half, ratio], [0.5, half, 1.0 / ratio]] if cells_y > 1 else 1
    vertices = [[0, 0, 0], [1, 0, 0], [1, height, 0], [0, height, 0],
                [0, 0, 0.1], [1, 0, 0.1], [1, height, 0.1], [0, height, 0.1]]  # fmt: skip
    block = ["hex", list(range(8)), [4, cells_y, 1], "simpleGrading", [1, grading, 1]]
    return {
        "convertToMeters": 1,
        "vertices": vertices,
        "blocks": block,
        "boundary": [
            ("bottom", {"type": "wall", "faces": [[0, 1, 5, 4]]}),
            ("top", {"type": "wall", "faces": [[3, 7, 6, 2]]}),
            ("inlet", {"type": "patch", "faces": [[0, 4, 7, 3]]}),
            ("outlet", {"type": "patch", "faces": [[1, 2, 6, 5]]}),
            ("frontAndBack", {"type": "empty", "faces": [[0, 3, 2, 1], [4, 5, 6, 7]]}),
        ],
    }


def _viscous_forces(path: Path) -> dict[float, np.ndarray]:
    """Time -> the viscous force (x, y) of a ``forces`` function object's force.dat (the
    last row of a repeated time)."""
    rows = {}
    for line in path.read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            values = line.replace("(", " ").replace(")", " ").split()
            rows[float(values[0])] = np.array(values[7:9], dtype=float)
    return rows


def _shear(tmp_path, library, velocity, cells_y=10, growth=1.2, height=H, first_order=0):
    """Both wall shear stresses of the exact ``velocity`` (a function of the points,
    (m, 3) -> (m, 3)): {"ours"|"openfoam": {wall: (faces, 3)}}, and the first cell's
    height. ``first_order``: the wall faces ours should find no second cell for."""
    case = tmp_path / "channel"
    shutil.rmtree(case, ignore_errors=True)
    for part in ("system", "constant"):
        shutil.copytree(TEMPLATES / part, case / part)
    (case / "constant/dynamicMeshDict").unlink()  # a fixed mesh
    controls = {"application": "pimpleFoam", "startFrom": "startTime", "startTime": 0,
                "stopAt": "endTime", "endTime": 1, "deltaT": 1, "writeControl": "timeStep",
                "writeInterval": 1, "writeFormat": "ascii", "writePrecision": 17}  # fmt: skip
    controls["functions"] = {
        "openfoam": {"type": "wallShearStress", "libs": ["fieldFunctionObjects"],
                     "patches": list(WALLS)},
        "ours": {"type": "secondOrderWallShearStress", "libs": [f'"{library}"'],
                 "patches": list(WALLS)},
    }  # fmt: skip
    write_dict(case / "system/controlDict", controls)
    write_dict(case / "system/blockMeshDict", _block_mesh(cells_y, growth, height))
    run_utility("blockMesh", case)
    (case / "0").mkdir()
    with FoamFieldFile(case / "0/p") as f:
        f.dimensions = [0, 2, -2, 0, 0, 0, 0]
        f.internal_field = 0.0
        f.boundary_field = {
            "frontAndBack": {"type": "empty"},
            '"(bottom|top|inlet|outlet)"': {"type": "zeroGradient"},
        }
    with foamlib_runs():
        written = FoamCase(case)[0].cell_centers()  # writeCellCentres: 0/C
    cells = np.asarray(written.internal_field, dtype=float).reshape(-1, 3)
    faces = {p: np.asarray(written.boundary_field[p]["value"], dtype=float).reshape(-1, 3)
             for p in (*WALLS, "inlet", "outlet")}  # fmt: skip
    for name in ("C", "Cx", "Cy", "Cz", "V"):
        (case / "0" / name).unlink(missing_ok=True)
    boundary = {p: {"type": "fixedValue", "value": velocity(x)} for p, x in faces.items()}
    boundary["frontAndBack"] = {"type": "empty"}
    with FoamFieldFile(case / "0/U") as f:
        f.dimensions = [0, 1, -1, 0, 0, 0, 0]
        f.internal_field = velocity(cells)
        f.boundary_field = boundary
    run_utility("pimpleFoam", case, ["-postProcess", "-time", "0"])
    log = (case / "log.pimpleFoam").read_text()
    assert f"8 wall faces, {first_order} with no second cell" in log, log[-2000:]  # 4 a wall
    out = {}
    for key, field in (("ours", "secondOrderWallShearStress"), ("openfoam", "wallShearStress")):
        values = FoamFieldFile(case / "0" / field).boundary_field
        # a uniform value is written once
        out[key] = {w: np.broadcast_to(np.asarray(values[w]["value"], dtype=float),
                                       faces[w].shape) for w in WALLS}  # fmt: skip
    first = 0.5 * height / sum(growth**k for k in range(cells_y // 2)) if cells_y > 1 else height
    return out, first


def test_poiseuille_is_exact_where_the_one_sided_gradient_is_first_order(tmp_path, library):
    """u = 4 U (y/H) (1 - y/H): the wall stress nu 4 U / H, against the flow (the stress on
    the fluid) on both walls. The one-sided gradient u1 / n1 = (4 U / H)(1 - n1 / H) is
    low by n1 / H, half the first cell's height: 3.4 % on 10 cells graded 1.2."""
    u_max = 1.0

    def parabola(x):
        v = np.zeros_like(x)
        v[:, 0] = 4.0 * u_max * x[:, 1] / H * (1.0 - x[:, 1] / H)
        return v

    shear, first = _shear(tmp_path, library, parabola)
    exact = -NU * 4.0 * u_max / H
    for wall in WALLS:
        ours, theirs = shear["ours"][wall], shear["openfoam"][wall]
        assert np.abs(ours[:, 0] / exact - 1.0).max() < 1e-9  # 0.5 % asked; exact here
        assert np.abs(ours[:, 1:]).max() < 1e-12 * abs(exact)
        # OpenFOAM's: first order, low by n1 / H
        np.testing.assert_allclose(theirs[:, 0] / exact, 1.0 - 0.5 * first / H, rtol=1e-9)
        assert np.all(1.0 - theirs[:, 0] / exact > 0.02)


def test_couette_between_moving_walls_agrees_with_openfoam_and_the_exact_stress(tmp_path, library):
    """Both walls moving (0.3 and 1 m/s along x): the line u = U_b + (U_t - U_b) y / H is
    exact for both gradients once the wall's own velocity is taken off. The stress on the
    fluid: -nu dU/H at the bottom (the faster fluid is held back), +nu dU/H at the top
    (dragged along)."""
    u_bottom, u_top = 0.3, 1.0

    def line(x):
        v = np.zeros_like(x)
        v[:, 0] = u_bottom + (u_top - u_bottom) * x[:, 1] / H
        return v

    shear, _ = _shear(tmp_path, library, line)
    stress = NU * (u_top - u_bottom) / H
    for wall, sign in (("bottom", -1.0), ("top", 1.0)):
        ours, theirs = shear["ours"][wall], shear["openfoam"][wall]
        np.testing.assert_allclose(ours[:, 0], sign * stress, rtol=1e-9)
        np.testing.assert_allclose(theirs[:, 0], sign * stress, rtol=1e-9)
        np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-9 * stress)


def test_walls_turning_with_a_rigid_rotation_carry_no_stress(tmp_path, library):
    """u = omega x (r - r0): no stress anywhere. Relative to a wall face's own velocity
    the flow still shears along the normal (by omega); the tangential derivative of the
    normal velocity, which wallShearStress's symmetric gradient holds and ours keeps,
    cancels it. Without it the stress would be nu omega."""
    omega, r0 = 2.0, np.array([0.4, 0.3, 0.0])

    def rotation(x):
        d = x - r0
        return np.stack([-omega * d[:, 1], omega * d[:, 0], np.zeros(len(x))], axis=1)

    shear, _ = _shear(tmp_path, library, rotation)
    for wall in WALLS:
        for key in ("ours", "openfoam"):
            assert np.abs(shear[key][wall]).max() < 1e-9 * NU * omega, (key, wall)


def test_on_the_flags_layer_a_stokes_layer_is_within_1_percent_where_openfoam_is_5_off(
    tmp_path, library
):
    """The flag's coarse layer (first cell 2 mm growing by 1.15) under the oscillating
    (Stokes) layer of the default flag, sqrt(2 nu / omega) = 12 mm at 22 Hz: the profile
    u = 1 - exp(-(1 + i) y / delta) relative to the wall, its real and imaginary parts two
    fields, the wall gradient (1 + i) / delta. OpenFOAM's one-sided gradient is 5.7 % off
    in the complex amplitude (and 2.4 deg behind in phase), ours 0.67 % (0.4 deg)."""
    first, growth, cells, delta = 2.0e-3, 1.15, 22, 12.0e-3
    height = 2.0 * first * sum(growth**k for k in range(cells // 2))

    def part(k):
        def profile(x):
            u = 1.0 - np.exp(-(1.0 + 1.0j) * x[:, 1] / delta)
            v = np.zeros_like(x)
            v[:, 0] = (u.real, u.imag)[k]
            return v

        return profile

    parts = []
    for k in (0, 1):
        shear, got = _shear(tmp_path, library, part(k), cells, growth, height)
        assert got == pytest.approx(first)
        parts.append({key: shear[key]["bottom"][:, 0] for key in shear})
    exact = -NU * (1.0 + 1.0j) / delta
    ratio = {key: (parts[0][key] + 1.0j * parts[1][key]) / exact for key in parts[0]}
    error = {key: np.abs(r - 1.0).max() for key, r in ratio.items()}
    assert error["ours"] < 0.01
    assert error["openfoam"] > 0.04


def test_without_a_second_cell_it_is_openfoams_first_order_stress(tmp_path, library):
    """One cell across the channel: the face opposite each wall face is the other wall,
    so every face falls back to the one-sided gradient, OpenFOAM's value."""

    def parabola(x):
        v = np.zeros_like(x)
        v[:, 0] = 4.0 * x[:, 1] / H * (1.0 - x[:, 1] / H)
        return v

    shear, _ = _shear(tmp_path, library, parabola, cells_y=1, first_order=8)
    for wall in WALLS:
        np.testing.assert_allclose(shear["ours"][wall], shear["openfoam"][wall], atol=1e-15)
        assert np.abs(shear["ours"][wall][:, 0]).min() > 0.0


def test_a_built_case_samples_ours_and_hands_it_over_as_the_viscous_traction(tmp_path, library):
    """fluid.wall_gradient: second_order builds the case with our function object, its
    field is what the sampler writes every step, and the lumped traction is made of it.
    On the still flag in a flow started from rest it lies above the viscous part of
    OpenFOAM's ``forces`` (the one-sided gradient's) by 24 % after the first step and 7 %
    after the fourth: the first-order error shrinks as the layer grows from the wall."""
    from openfoam_cases import FluidRun, build_case
    from openfoam_cases.traction import SAMPLER
    from peh_scene import parse_scene

    scene = parse_scene({
        "beam": {"elements": 20},
        "time": {"end": 1.0},
        "fluid": {"cells_along_beam": 16, "dt": 1e-3, "outer_correctors": 2,
                  "wall_gradient": "second_order"},
    })  # fmt: skip
    case = build_case(scene, tmp_path / "c", end_time=0.005)
    functions = FoamFile(case.path / "system/controlDict")["functions"]
    assert functions["beamShear"]["type"] == "secondOrderWallShearStress"
    got = {}
    with FluidRun(case) as fluid:
        pts, ang = fluid.rest()
        prev = None
        while (ex := fluid.wait_forces()) is not None:
            if ex.new_step and prev is not None:
                got[prev] = ex.traction.sum(axis=0)
            if ex.new_step:
                prev = ex.time
            fluid.send_motion(pts, ang)
    sample = next((case.path / "postProcessing" / SAMPLER).rglob("*.vtp")).read_bytes()
    assert b"Name='secondOrderWallShearStress'" in sample
    viscous = _viscous_forces(case.path / "postProcessing/beamForces/0/force.dat")
    assert len(got) == 4
    ratio = [got[t][0] / (viscous[t][0] / case.manifest.depth) for t in sorted(got)]
    assert 1.0 < ratio[-1] < 1.1 and ratio[0] > 1.2
    assert np.all(np.diff(ratio) < 0)
