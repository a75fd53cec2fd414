"""One-way voltage (paper Eq. 6) against solve_ivp, its limits and the harmonic solution."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import acc
from acc import modes

THETA = -12.54 * 1.0 * (3e-4 + 1e-4)  # N m/V
C = 2 * 1.3281e-8 / 1e-4  # F/m
R = 5e4  # Ohm


def reference_ivp(t, dpsi, theta, C_p, R, forcing=None):
    """solve_ivp of C_p phi' + phi/R = -theta dpsi' with dpsi linear between samples.

    Integrated sample interval by sample interval, so that the kinks of the
    piecewise-linear forcing fall on interval ends; ``forcing`` replaces the
    piecewise-constant derivative by a smooth one.
    """
    phi = np.zeros_like(t)
    for k in range(t.size - 1):
        g = (dpsi[k + 1] - dpsi[k]) / (t[k + 1] - t[k])

        def rhs(s, y, g=g):
            d = g if forcing is None else forcing(s)
            return [(-theta * d - y[0] / R) / C_p]

        sol = solve_ivp(rhs, (t[k], t[k + 1]), [phi[k]], method="DOP853", rtol=1e-12, atol=1e-14)
        phi[k + 1] = sol.y[0, -1]
    return phi


def smooth_dpsi(t, w=2 * np.pi * 7.0):
    return 0.01 * np.sin(w * t) * (1 - np.exp(-t / 0.05)) + 0.003 * np.sin(3 * w * t + 0.4)


@pytest.mark.parametrize("R_load", [5e2, 5e4, 5e6])
def test_uniform_steps_match_solve_ivp(R_load):
    t = np.linspace(0.0, 0.3, 301)
    d = smooth_dpsi(t)
    C_p = C * 0.1
    ref = reference_ivp(t, d, THETA, C_p, R_load)
    got = acc.one_way_voltage(t, d, THETA, C_p, R_load)
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-9 * np.max(np.abs(ref)))


def test_unequal_steps_match_solve_ivp():
    rng = np.random.default_rng(0)
    t = np.sort(np.concatenate([[0.0, 0.3], rng.uniform(0.0, 0.3, 250)]))
    d = smooth_dpsi(t)
    C_p = C * 0.05
    ref = reference_ivp(t, d, THETA, C_p, R)
    got = acc.one_way_voltage(t, d, THETA, C_p, R)
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-9 * np.max(np.abs(ref)))


def test_filter_and_scan_paths_agree():
    # the same samples once on an exactly uniform grid (lfilter) and once with
    # a 1e-7 jitter of the times (prefix scan)
    t = np.linspace(0.0, 0.5, 1001)
    jitter = t + 1e-7 * np.sin(np.arange(t.size)) * (t[1] - t[0])
    jitter[0], jitter[-1] = t[0], t[-1]
    d = np.vstack([smooth_dpsi(t), 0.5 * smooth_dpsi(t) ** 2])
    C_p = np.array([C * 0.1, C * 0.3])
    a = acc.one_way_voltage(t, d, THETA, C_p, R)
    b = acc.one_way_voltage(jitter, d, THETA, C_p, R)
    np.testing.assert_allclose(b, a, atol=1e-5 * np.max(np.abs(a)))


def test_second_order_convergence_to_the_smooth_solution():
    # the exact-for-linear-samples integrator converges like h^2 to the smooth ODE
    w = 2 * np.pi * 7.0
    C_p, R_load = C * 0.1, 5e3

    def forcing(s):
        return 0.01 * w * np.cos(w * s)

    t_ref = np.linspace(0.0, 0.2, 41)
    ref = reference_ivp(t_ref, 0.01 * np.sin(w * t_ref), THETA, C_p, R_load, forcing=forcing)
    errors = []
    for n in (40, 80, 160):
        t = np.linspace(0.0, 0.2, n + 1)
        phi = acc.one_way_voltage(t, 0.01 * np.sin(w * t), THETA, C_p, R_load)
        errors.append(np.max(np.abs(phi[:: n // 40] - ref)))
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    np.testing.assert_allclose(rates, 2.0, atol=0.15)


def test_open_circuit_limit():
    t = np.linspace(0.0, 0.2, 401)
    d = smooth_dpsi(t) + 0.002  # dpsi(0) != 0: phi follows dpsi - dpsi(0)
    C_p = C * 0.2
    expected = -THETA * (d - d[0]) / C_p
    np.testing.assert_allclose(
        acc.one_way_voltage(t, d, THETA, C_p, np.inf),
        expected,
        atol=1e-12 * np.max(np.abs(expected)),
    )
    # large but finite R: relative departure ~ t / tau = 0.2 / (1e10 * 5.3e-5) ~ 4e-7
    np.testing.assert_allclose(
        acc.one_way_voltage(t, d, THETA, C_p, 1e10), expected, atol=1e-6 * np.max(np.abs(expected))
    )


def test_short_circuit_limit():
    # tau = R C_p = 1e-3 h: phi settles within each step on -R theta times the step slope
    w = 2 * np.pi * 5.0
    t = np.linspace(0.0, 0.2, 2001)
    h = t[1] - t[0]
    C_p = C * 0.1
    R_small = 1e-3 * h / C_p
    phi = acc.one_way_voltage(t, 0.01 * np.sin(w * t), THETA, C_p, R_small)
    mid = t[1:] - 0.5 * h
    expected = -R_small * THETA * 0.01 * w * np.cos(w * mid)
    np.testing.assert_allclose(phi[1:], expected, atol=2e-3 * np.max(np.abs(expected)))


def test_harmonic_steady_amplitude():
    # dpsi = D sin(w t): steady |phi| = |theta| D w R / sqrt(1 + (w R C_p)^2)
    w, D = 2 * np.pi * 5.0, 0.02
    t = np.arange(0, 4001) * 2.5e-4
    C_p, R_load = C * 0.3, 30.0  # w tau = 0.75, tau = 2.4 ms
    phi = acc.one_way_voltage(t, D * np.sin(w * t), THETA, C_p, R_load)
    amp = abs(THETA) * D * w * R_load / np.hypot(1.0, w * R_load * C_p)
    # rtol 1e-3 drops the first period, which holds the circuit's start-up
    assert acc.steady_peak(t, phi, rtol=1e-3) == pytest.approx(amp, rel=1e-3)
    power = acc.mean_power(t, phi, R_load, rtol=1e-3)
    assert power == pytest.approx(amp**2 / (2 * R_load), rel=1e-3)


def test_voltages_equal_single_voltage_calls():
    x = np.linspace(0.12, 0.7, 59)
    t = np.linspace(0.0, 0.5, 500)
    Q = modes.rotation_field(
        x, t, clamp_x=0.12, length=0.58, amplitudes=[0.02, 0.01], phases=[0.0, 1.0], frequency=6.0
    )
    ranges = np.array([[0.12, 0.7], [0.3, 0.4], [0.305, 0.407], [0.5, 0.6], [0.3, 0.4]])
    many = acc.voltages(t, x, Q, ranges, acc.CircuitConstants(THETA, C, R))
    for k, (a, b) in enumerate(ranges):
        np.testing.assert_allclose(
            many[k], acc.voltage(t, x, Q, a, b, acc.CircuitConstants(THETA, C, R)), rtol=1e-12
        )
    # and with the difference taken by hand
    dpsi = np.array(
        [np.interp(0.407, x, Q[:, k]) - np.interp(0.305, x, Q[:, k]) for k in range(t.size)]
    )
    np.testing.assert_allclose(
        many[2], acc.one_way_voltage(t, dpsi, THETA, C * 0.102, R), rtol=1e-10, atol=1e-12
    )


def test_voltage_sign_follows_theta():
    t = np.linspace(0.0, 0.1, 101)
    d = 0.01 * t  # rising rotation difference
    phi = acc.one_way_voltage(t, d, THETA, C * 0.1, R)
    assert np.all(phi[1:] > 0.0)  # theta < 0: -theta d(dpsi)/dt > 0
    np.testing.assert_allclose(acc.one_way_voltage(t, d, -THETA, C * 0.1, R), -phi)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"theta": 0.0}, "theta: must be finite and non-zero"),
        ({"C_p": -1.0}, "C_p: must be positive"),
        ({"R": 0.0}, r"R: must be positive \(inf: open circuit\)"),
        ({"R": [1.0, 2.0]}, "R: expected a scalar or 1 values"),
        ({"t": np.array([0.0, 0.1, 0.1, 0.3])}, "t: sample times must increase strictly"),
        ({"t": np.linspace(0, 1, 5)}, "t: has 5 samples but the signal has 4"),
    ],
)
def test_bad_arguments(kwargs, match):
    args = {
        "t": np.linspace(0, 1, 4),
        "delta_psi": np.zeros(4),
        "theta": THETA,
        "C_p": 1e-5,
        "R": R,
    }
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        acc.one_way_voltage(**args)


@pytest.mark.parametrize("length", [0.17, 0.58])  # the ACC range of the flag, full coverage
def test_a_record_started_mid_cycle_gives_the_limit_cycle_voltage(length):
    """A warm-started run's record begins on the limit cycle, with dpsi(t0) != 0. Started
    at phi(t0) = 0 the circuit (tau = R C_p = 2.3 s and 7.7 s against a 41 ms period)
    carries a free decay through every steady period; without it the peak is the
    harmonic solution's theta R w A / sqrt(1 + (w R C_p)^2)."""
    from peh_signals import steady_metrics

    f, A, phase = 24.2, 0.3, 1.1  # Hz, rad, rad: dpsi(t0) = A sin(1.1), near its peak
    w, C_p = 2 * np.pi * f, C * length
    t = np.arange(0.0, 0.24, 4e-4)  # 5.8 periods, as the study's warm starts
    dpsi = A * np.sin(w * t + phase)
    T = 1.0 / f
    exact = abs(THETA) * R * w * A / np.hypot(1.0, w * R * C_p)
    started = acc.one_way_voltage(t, dpsi, THETA, C_p, R)
    cycle = acc.one_way_voltage(t, dpsi, THETA, C_p, R, period=T)
    m_started = steady_metrics(t, started, R, period=T, rtol=0.02, min_periods=3)
    m_cycle = steady_metrics(t, cycle, R, period=T, rtol=0.02, min_periods=3)
    assert m_cycle.steady[0]
    assert m_cycle.peak[0] == pytest.approx(exact, rel=2e-3)
    # what the free decay did: the study's failure (not steady to 2 %), or a peak off by
    # several per cent
    assert not m_started.steady[0] or abs(m_started.peak[0] / exact - 1.0) > 0.03
    # and the harmonic solution itself, sample by sample, over the last period:
    # phi = -theta A w R / sqrt(1 + (w R C_p)^2) sin(w t + phase + atan(1 / (w R C_p)))
    k = t >= t[-1] - T
    lead = np.arctan2(1.0, w * R * C_p)
    harmonic = -THETA * R * w * A / np.hypot(1.0, w * R * C_p) * np.sin(w * t + phase + lead)
    np.testing.assert_allclose(cycle[k], harmonic[k], atol=3e-3 * exact)
