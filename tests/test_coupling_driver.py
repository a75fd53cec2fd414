"""The coupling loop against a pure added-mass fluid stand-in (no OpenFOAM needed)."""

import numpy as np
import pytest

from beam_solver import BeamModel, DynamicBeam, modes
from beam_solver.coupling import (
    IQNILS,
    Aitken,
    ConstantRelaxation,
    CouplingDriver,
    CouplingError,
    InterfaceMap,
)
from beam_solver.coupling.stand_in import AddedMassFluid
from beam_solver.loads import SceneLoads

RATIO = 5.0  # added mass / beam mass, as for the paper's flag (rho_f L / rhoA)


def _coupled(scene, accelerator, steps_per_period=40, periods=3, on_max="error", predictor="beam"):
    sc = scene(
        beam={"elements": 20},
        loads={"pulse": {"force": 1e-3, "start": 0.0, "duration": 0.2}},
        time={"dt": 1e-3, "end": 1.0},  # only the pulse is read: the fluid keeps the clock
    )
    model = BeamModel(sc)
    f_dry = modes(model, 1).frequencies_hz[0]
    f_wet = f_dry / np.sqrt(1.0 + RATIO)
    dt = 1.0 / f_wet / steps_per_period
    steps = int(periods * steps_per_period)
    s_points = model.s_nodes
    iface = InterfaceMap(model, s_points)
    h = model.length / (model.n_nodes - 1)
    m_a = RATIO * model.section.rhoA * h * np.ones(iface.n)
    m_a[[0, -1]] *= 0.5  # tributary lengths at the ends
    # the stand-in ends a step only once the driver holds the interface exactly still,
    # as pimpleFoam does with cellDisplacement in residualControl: the coupling decides
    # when a step is done (a tolerance on the motion's change instead ended steps while
    # the quasi-Newton update was tiny but the residual still above the coupling's)
    fluid = AddedMassFluid(iface.rest, model.normal, m_a, dt, steps, motion_tol=0.0)
    beam = DynamicBeam(model, 0.8, 1e-10, 30)
    zero = np.zeros(model.n_dofs)
    loads = SceneLoads(model, sc)
    beam.start(0.0, zero, zero, loads(0.0))
    tips = []
    drv = CouplingDriver(
        beam,
        fluid,
        iface,
        accelerator,
        external_load=loads,
        on_max_iterations=on_max,
        on_commit=lambda s: tips.append((s.t, s.d[-2])),
        predictor=predictor,
    )
    drv.run()
    return drv, np.array(tips), f_wet


def test_iqn_ils_converges_where_plain_iteration_diverges(scene):
    with pytest.raises((CouplingError, FloatingPointError, ValueError)):
        _coupled(scene, ConstantRelaxation(1.0, tol=1e-6), periods=0.5)
    drv, tips, _ = _coupled(scene, IQNILS(omega0=0.1, reuse=8, tol=1e-6))
    s = drv.summary()
    assert s["unconverged_steps"] == 0
    assert s["iterations_mean"] < 8, s


def test_added_mass_lowers_the_frequency_as_it_should(scene):
    drv, tips, f_wet = _coupled(scene, IQNILS(omega0=0.1, reuse=8, tol=1e-8), 80, 4)
    t, w = tips[:, 0], tips[:, 1]
    after = t > 0.3
    t, w = t[after], w[after]
    up = np.where((w[:-1] < 0) & (w[1:] >= 0))[0]
    tc = t[up] - w[up] * (t[up + 1] - t[up]) / (w[up + 1] - w[up])
    f = (tc.size - 1) / (tc[-1] - tc[0])
    # lumped added mass on a consistent-mass beam and the fluid's backward
    # difference: 1 % from the continuous sqrt(1 + ratio) law
    assert f == pytest.approx(f_wet, rel=0.01)


def test_accelerators_agree_on_the_converged_solution(scene):
    _, a, _ = _coupled(scene, IQNILS(omega0=0.1, reuse=8, tol=1e-9))
    _, b, _ = _coupled(scene, Aitken(omega0=0.1, tol=1e-9))
    np.testing.assert_allclose(a[:, 1], b[:, 1], atol=1e-6 * np.abs(a[:, 1]).max())


def test_unconverged_steps_stop_or_are_counted(scene):
    with pytest.raises(CouplingError, match="unconverged"):
        _coupled(scene, Aitken(omega0=0.01, tol=1e-14, atol=0.0), periods=0.2)
    with pytest.warns(UserWarning, match="unconverged"):
        drv, _, _ = _coupled(
            scene, Aitken(omega0=0.01, tol=1e-14, atol=0.0), periods=0.2, on_max="warn"
        )
    assert drv.summary()["unconverged_steps"] > 0


def test_predictors_start_the_step_differently_and_end_alike(scene):
    beam, a, _ = _coupled(scene, IQNILS(omega0=0.1, reuse=8, tol=1e-9))
    taylor, b, _ = _coupled(scene, IQNILS(omega0=0.1, reuse=8, tol=1e-9), predictor="taylor")
    np.testing.assert_allclose(a[:, 0], b[:, 0])
    np.testing.assert_allclose(a[:, 1], b[:, 1], atol=1e-6 * np.abs(a[:, 1]).max())
    assert taylor.summary()["unconverged_steps"] == 0
    first = [r.iterations for r in beam.records], [r.iterations for r in taylor.records]
    assert first[0] != first[1]  # a different first iterate


def test_predictor_is_checked(scene):
    with pytest.raises(ValueError, match="predictor: expected"):
        _coupled(scene, IQNILS(omega0=0.1, reuse=8, tol=1e-6), periods=0.1, predictor="cubic")


def test_newton_restarts_from_the_steps_last_trial(scene, monkeypatch):
    """Every solve of a step after the first starts Newton from the step's last trial: the
    same motion as starting each from the committed state, in fewer Newton iterations."""
    warm, a, _ = _coupled(scene, IQNILS(omega0=0.1, reuse=8, tol=1e-9))
    solve = DynamicBeam.solve_step
    monkeypatch.setattr(
        DynamicBeam, "solve_step", lambda self, dt, g1, guess=None: solve(self, dt, g1)
    )
    cold, b, _ = _coupled(scene, IQNILS(omega0=0.1, reuse=8, tol=1e-9))
    np.testing.assert_allclose(a[:, 1], b[:, 1], atol=1e-6 * np.abs(a[:, 1]).max())
    # the coupling's own iterations may differ by one where a residual sits at tol
    its = [sum(r.iterations for r in d.records) for d in (warm, cold)]
    assert abs(its[0] - its[1]) <= 0.05 * its[1], its
    n_warm, n_cold = warm.beam.stats.newton_iterations, cold.beam.stats.newton_iterations
    assert n_warm < 0.9 * n_cold, (n_warm, n_cold)  # measured 1400 against 1635
