"""Hard coupled cases, short versions (benchmarks/hard_cases.py runs the long ones)."""

import numpy as np
import pytest

from beam_solver.coupling.stand_in import run

# the paper's bimorph by hand (sec. 4.1): theta = e31 b (hS + hP), C_p = 2 b eps33 L / hP
THETA = -12.54 * 1.0 * (3.0e-4 + 1.0e-4)
C_P = 2.0 * 1.0 * 1.3281e-8 * 0.58 / 1.0e-4


@pytest.mark.parametrize("ratio", [2.0, 5.0, 10.0])
def test_iqn_ils_converges_every_step_under_strong_added_mass(ratio):
    out = run(ratio=ratio, periods=1.0)
    assert out.completed, out.reason
    assert out.unconverged == 0
    assert out.iterations_mean < 12


def test_constant_relaxation_fails_where_iqn_ils_does_not():
    """Unrelaxed fixed-point iteration on an added mass of 5: each iterate multiplies
    the error by about the mass ratio (the classical added-mass instability)."""
    out = run(ratio=5.0, method="constant", omega=1.0, periods=0.5)
    assert not out.completed or out.unconverged > 0


def test_short_circuit_limit():
    """R = 10 Ohm: omega R C_p << 1, so the voltage follows -R theta d(dpsi)/dt."""
    out = run(resistance=10.0, periods=2.0, steps_per_period=80)
    assert out.completed and out.unconverged == 0, out.reason
    t, dpsi, phi = out.t, out.dpsi, out.phi
    assert 2 * np.pi * out.f_wet * 10.0 * C_P < 1e-2
    rate = np.gradient(dpsi, t)
    late = t > 0.5 / out.f_wet
    expected = -10.0 * THETA * rate[late]
    err = np.abs(phi[late] - expected).max() / np.abs(expected).max()
    assert err < 0.03, err


def test_open_circuit_limit():
    """R = 10 MOhm: omega R C_p >> 1, so the charge C_p phi + theta dpsi stays at zero."""
    out = run(resistance=1.0e7, periods=2.0, steps_per_period=80)
    assert out.completed and out.unconverged == 0, out.reason
    expected = -THETA * out.dpsi / C_P
    err = np.abs(out.phi - expected).max() / np.abs(expected).max()
    assert err < 0.01, err


def test_stiff_circuit_range_is_stable_with_one_time_step():
    peaks = {}
    for R in (10.0, 1.0e3, 5.0e4, 1.0e7):
        out = run(resistance=R, periods=1.5)
        assert out.completed and out.unconverged == 0, (R, out.reason)
        assert np.all(np.isfinite(out.phi))
        # no growth: after the pulse the free vibration only decays (numerical damping,
        # the load's dissipation); the beam's own energy is no measure here, the added
        # mass trades kinetic energy with it
        T = 1.0 / out.f_wet
        first = np.abs(out.tip[(out.t > 0.2 * T) & (out.t <= 1.2 * T)]).max()
        last = np.abs(out.tip[out.t > out.t[-1] - 0.5 * T]).max()
        assert last <= 1.01 * first, R
        peaks[R] = np.abs(out.phi).max()
    # the voltage rises with the load up to its open-circuit value
    assert peaks[10.0] < peaks[1.0e3] < peaks[5.0e4] <= 1.01 * peaks[1.0e7]


def test_forced_response_stays_stationary():
    """Base-driven at 0.8 of the wet mode-1 frequency for 40 periods: once the start-up
    transient has gone (rho_inf 0.8 removes it), the amplitude repeats period after period
    (benchmarks/hard_cases.py runs 200 periods: drift 5e-17 in amplitude, 8e-6 in energy
    per period)."""
    out = run(base=(0.05, 0.8), periods=40, steps_per_period=40)
    assert out.completed and out.unconverged == 0, out.reason
    T = 1.0 / (0.8 * out.f_wet)
    k = np.floor((out.t - out.t[0]) / T).astype(int)
    amp = np.array([np.ptp(out.tip[k == i]) / 2 for i in range(k.max())])
    assert amp[:3].std() / amp[:3].mean() > 0.05  # a real transient at the start ...
    last = amp[-10:]
    assert last.std() / last.mean() < 1e-4  # ... gone by the end
    assert abs(last.mean() / amp[-20:-10].mean() - 1.0) < 1e-3
