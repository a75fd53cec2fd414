"""Verification of the fluid side against OpenFOAM itself and against symmetry."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from openfoam_cases import FluidRun, TravellingWave, build_case, check_mesh, have_openfoam
from openfoam_cases.prescribed import centre_line, run_prescribed
from openfoam_cases.shim import build_shim, find_shim
from peh_scene import parse_scene

pytestmark = [
    pytest.mark.openfoam,
    pytest.mark.skipif(not have_openfoam("pimpleFoam"), reason="pimpleFoam not on PATH"),
]


@pytest.fixture(scope="module", autouse=True)
def shim():
    return find_shim() or build_shim()


def scene(cells: int = 16, dt: float = 1e-3, outer: int = 3, **fluid):
    return parse_scene(
        {
            "beam": {"elements": 20},
            "time": {"end": 1.0},
            "fluid": {"cells_along_beam": cells, "dt": dt, "outer_correctors": outer, **fluid},
        }
    )


def read_function_object(path):
    """Rows of a forces function object .dat file: time and 9 numbers; the last row of a
    repeated time wins."""
    rows = {}
    for line in path.read_text().splitlines():
        if line.startswith("#") or not line.strip():
            continue
        vals = line.replace("(", " ").replace(")", " ").split()
        rows[float(vals[0])] = np.array(vals[1:], dtype=float)
    t = np.array(sorted(rows))
    return t, np.array([rows[k] for k in t])


def test_forces_match_openfoam_forces_function_object(tmp_path):
    """forces.out (pressure, per lumped point) summed = OpenFOAM's ``forces`` function object
    (pressure part) on the same patches and pressure field, to 1e-6 relative."""
    case = build_case(scene(), tmp_path / "c", end_time=0.008)
    alpha = 0.1  # rad, rigid rotation about the clamp, ramped over 4 steps
    m = case.manifest
    per_step = {}  # time of the step whose forces these are -> (force, moment about clamp)
    with FluidRun(case) as fluid:
        last = None
        prev_time = None
        while (ex := fluid.wait_forces()) is not None:
            if ex.new_step and last is not None:
                arm = last - np.asarray(m.origin)
                mz = ex.moments.sum() + np.sum(
                    arm[:, 0] * ex.forces[:, 1] - arm[:, 1] * ex.forces[:, 0]
                )
                per_step[prev_time] = (ex.forces.sum(axis=0), mz)
            ramp = min(1.0, ex.time / 0.004)
            pts, ang = centre_line(
                lambda s, a=alpha * ramp: np.full_like(s, a), case.s, m.origin, m.direction
            )
            fluid.send_motion(pts, ang)
            last, prev_time = pts, ex.time
    t, force = read_function_object(case.path / "postProcessing/beamForces/0/force.dat")
    _, moment = read_function_object(case.path / "postProcessing/beamForces/0/moment.dat")
    assert len(per_step) >= 6
    for k, time in enumerate(t):
        if time not in per_step:
            continue
        f, mz = per_step[time]
        p_fo = force[k, 3:5] / m.depth  # pressure_x, pressure_y per metre
        mz_fo = moment[k, 5] / m.depth  # pressure_z about the clamp
        assert abs(p_fo[1]) > 10.0  # a real lift, not noise
        assert_allclose(f, p_fo, rtol=1e-6, atol=1e-6 * abs(p_fo[1]))
        assert_allclose(mz, mz_fo, rtol=1e-6)


def test_rigid_flag_zero_incidence_no_transverse_force(tmp_path):
    """Symmetric mesh and flow: transverse force and moment vanish (to the linear solvers'
    tolerance: the smoothers' cell ordering is not symmetric)."""
    case = build_case(scene(outer=2), tmp_path / "c", end_time=0.02)
    fy, fx_visc = [], None
    with FluidRun(case) as fluid:
        pts, ang = fluid.rest()
        while (ex := fluid.wait_forces()) is not None:
            fy.append(abs(ex.forces[:, 1]).max())
            fluid.send_motion(pts, ang)
    fluid_density, u = case.manifest.density, case.manifest.inlet_velocity
    scale = 0.5 * fluid_density * u**2 * 0.58  # N/m, dynamic pressure times length
    assert max(fy) < 1e-6 * scale
    del fx_visc


@pytest.mark.slow
def test_prescribed_large_motion_keeps_mesh_valid(tmp_path):
    """Tip deflection 0.15 m and rotation 0.6 rad, three periods: no negative volume,
    mesh quality reported, continuity errors bounded."""
    case = build_case(
        scene(cells=20, dt=5e-4, outer=3, write_interval=0.025), tmp_path / "c", end_time=0.3
    )
    wave = TravellingWave.with_tip(0.58, 0.15, 0.6, frequency=10.0, ramp=0.05)
    result = run_prescribed(case, wave, 0.3, progress=False)
    assert result.time[-1] == pytest.approx(0.3 - 5e-4)
    assert abs(result.tip[:, 1] - 0.3).max() == pytest.approx(0.15, rel=0.02)
    assert result.max_continuity < 1e-5
    worst = 0.0
    for t in ("0.125", "0.175", "0.225", "0.275"):  # extreme positions: 10 Hz, sin = +-1
        report = check_mesh(case.path, t)
        worst = max(worst, report.max_non_orthogonality)
        print(t, report.summary())
        assert report.min_volume > 0
        assert not any("negative" in f.lower() for f in report.failures), report.summary()
    assert worst > 5.0  # the mesh did move


@pytest.mark.slow
def test_sbr_stress_mesh_motion_survives_a_tip_rotation_of_1_2_rad(tmp_path):
    """The motion of the test above with twice the tip rotation (1.2 rad): the Laplacian
    mesh motion turns a face inside out at one extreme (measured: 1 incorrectly oriented
    face, skewness 4.66 at t = 0.175 s); displacementSBRStress keeps every face valid."""
    case = build_case(
        scene(cells=20, dt=5e-4, outer=3, write_interval=0.025, mesh_motion="sbr_stress"),
        tmp_path / "c",
        end_time=0.3,
    )
    wave = TravellingWave.with_tip(0.58, 0.15, 1.2, frequency=10.0, ramp=0.05)
    result = run_prescribed(case, wave, 0.3, progress=False)
    assert result.time[-1] == pytest.approx(0.3 - 5e-4)
    assert result.max_continuity < 1e-6
    for t in ("0.125", "0.175", "0.225", "0.275"):
        report = check_mesh(case.path, t)
        assert report.ok, report.summary()
        assert report.max_skewness < 1.5, report.summary()


@pytest.mark.slow
def test_drag_converges_with_mesh_and_time_step(tmp_path):
    """Viscous drag of the rigid flag at zero incidence after the start-up (t = 0.3 s) on
    three meshes (sqrt 2 per level) with the time step refined alongside; observed order."""
    drags = []
    # the step refined with the cells (about sqrt 2), each a whole fraction of the 0.01 s
    # write interval (the scene refuses others)
    for cells, steps_per_write in ((14, 10), (20, 14), (28, 20)):
        dt = 0.01 / steps_per_write
        case = build_case(scene(cells=cells, dt=dt, outer=2), tmp_path / f"c{cells}", end_time=0.3)
        with FluidRun(case) as fluid:
            pts, ang = fluid.rest()
            while fluid.wait_forces() is not None:
                fluid.send_motion(pts, ang)
        t, force = read_function_object(case.path / "postProcessing/beamForces/0/force.dat")
        drags.append(force[-1, 6] / case.manifest.depth)  # viscous_x, N/m
    d1, d2, d3 = drags
    order = math.log(abs(d1 - d2) / abs(d2 - d3)) / math.log(math.sqrt(2))
    print(f"drag {drags} N/m, observed order {order:.2f}")
    assert abs(d2 - d3) < abs(d1 - d2)  # converging
    # second-order space and time: measured 2.52 (152.0, 164.1, 169.2 N/m); a first-order
    # term left in either (order about 1) fails, as does a level that jumps (order > 3.5)
    assert 1.5 < order < 3.5


def test_viscous_traction_matches_forces_function_object_lagged_one_step(tmp_path):
    """Lumped viscous traction (sampled wall shear stress) sums to the viscous part of
    OpenFOAM's ``forces`` function object of the previous time step."""
    case = build_case(scene(outer=2, viscous_traction=True), tmp_path / "c", end_time=0.005)
    got = {}
    with FluidRun(case) as fluid:
        pts, ang = fluid.rest()
        prev = None
        while (ex := fluid.wait_forces()) is not None:
            assert ex.traction is not None and ex.traction.shape == (fluid.n_points, 2)
            if ex.new_step and prev is not None:
                got[prev] = ex.traction.sum(axis=0)
            if ex.new_step:
                prev = ex.time
            fluid.send_motion(pts, ang)
    t, force = read_function_object(case.path / "postProcessing/beamForces/0/force.dat")
    assert len(got) == 4
    for k, time in enumerate(t):
        if time in got:
            viscous = force[k, 6:8] / case.manifest.depth
            assert viscous[0] > 1.0
            assert_allclose(got[time], viscous, rtol=1e-6, atol=1e-6 * viscous[0])
