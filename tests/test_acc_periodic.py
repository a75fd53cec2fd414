"""The one-way circuit on a limit cycle (acc.periodic) and its wirings (acc.wiring),
against a direct time integration of the circuit equations (scipy's solve_ivp, with the
rotation's time derivative from its formula) and against the harmonic closed form.

The field is a trigonometric polynomial in time with a travelling phase along x, so
that different ranges see different waveforms and phases (a standing wave would hide a
wrong polarity or a wrong phase sum).
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

from acc.periodic import best_load, limit_cycle_spectrum, log_grid_bound, mean_power, peak_voltage
from acc.wiring import design_power

F = 20.0
W = 2 * np.pi * F
X = np.linspace(0.0, 0.5, 51)
THETA, CPL = -5.0e-3, 2.6e-4  # N m/V, F/m: the paper's flag
#: (harmonic, amplitude per m, wavenumber rad/m, phase)
TERMS = ((1, 0.8, 6.0, 0.0), (2, 0.12, 9.0, 0.7), (3, 0.05, 4.0, -1.1))


def psi(x, t):
    x, t = np.asarray(x, dtype=float), np.asarray(t, dtype=float)
    return sum(a * x[..., None] * np.cos(k * W * t - q * x[..., None] + p) for k, a, q, p in TERMS)


def dpsi_dt(x, t):
    return sum(-a * x * k * W * np.sin(k * W * t - q * x + p) for k, a, q, p in TERMS)


def _spectrum():
    t = np.arange(0.0, 4.0 / F, 1.0 / (F * 400))  # linear between samples: -0.002 %
    return limit_cycle_spectrum(t, X, psi(X, t), period=1.0 / F)


def _integrate(rhs, n_states, R, periods=60):
    """Mean power over the last period of a circuit started at rest."""
    T = 1.0 / F

    def f(t, y):
        return np.append(rhs(t, y[:-1]), y[:-1].sum() ** 2 / R if n_states else 0.0)

    sol = solve_ivp(f, (0.0, periods * T), np.zeros(n_states + 1), method="LSODA",
                    rtol=1e-10, atol=1e-12, dense_output=True)  # fmt: skip
    e = sol.sol((periods - 1) * T)[-1], sol.sol(periods * T)[-1]
    return (e[1] - e[0]) / T


def test_one_electrode_matches_the_integrated_circuit_and_its_best_load():
    spec = _spectrum()
    i, j = 10, 45
    L = X[j] - X[i]
    Cp = CPL * L
    D = spec.difference(i, j)
    R_best, P_best = best_load(spec, D, Cp, THETA)
    for R in (0.3 * R_best, R_best, 5.0 * R_best):

        def rhs(t, y, R=R):
            return [(-THETA * (dpsi_dt(X[j], t) - dpsi_dt(X[i], t)) - y[0] / R) / Cp]

        assert mean_power(spec, D, Cp, R, THETA) == pytest.approx(_integrate(rhs, 1, R), rel=1e-4)
    # the best load, against scipy's bounded search on the same power
    res = minimize_scalar(lambda s: -mean_power(spec, D, Cp, np.exp(s), THETA),
                          bounds=(np.log(R_best) - 2, np.log(R_best) + 2), method="bounded",
                          options={"xatol": 1e-10})  # fmt: skip
    assert R_best == pytest.approx(np.exp(res.x), rel=1e-5)
    assert P_best == pytest.approx(-res.fun, rel=1e-9)


def test_a_harmonic_signal_has_the_closed_form_load_power_and_peak():
    t = np.arange(0.0, 3.0 / F, 1.0 / (F * 400))
    A = 0.03
    Q = (A * X / X[-1])[:, None] * np.cos(W * t)[None, :]
    spec = limit_cycle_spectrum(t, X, Q, period=1.0 / F)
    Cp = CPL * 0.5
    R, P = best_load(spec, spec.difference(0, 50), Cp, THETA)
    assert R == pytest.approx(1.0 / (W * Cp), rel=1e-6)
    assert P == pytest.approx(THETA**2 * W * A**2 / (4 * Cp), rel=1e-4)
    # open circuit (R -> inf): phi = -theta dpsi / C_p, peak theta A / C_p
    assert peak_voltage(spec, spec.difference(0, 50), Cp, 1e12, THETA) == pytest.approx(
        abs(THETA) * A / Cp, rel=1e-4
    )


@pytest.mark.parametrize("wiring", ["separate", "parallel", "series"])
def test_two_segments_of_opposite_polarity_match_the_integrated_circuit(wiring):
    spec = _spectrum()
    ii, jj, s = np.array([3, 30]), np.array([20, 48]), np.array([1, -1])
    Cn = CPL * (X[jj] - X[ii])
    R = 150.0 if wiring != "separate" else np.array([150.0, 90.0])
    P, _ = design_power(spec, X, CPL, THETA, ii, jj, s, wiring, R=R)

    def drive(t):  # each segment's source current, -s theta d(dpsi)/dt
        return -s * THETA * (dpsi_dt(X[jj], t) - dpsi_dt(X[ii], t))

    if wiring == "separate":
        direct = sum(_integrate(lambda t, y, n=n: [(drive(t)[n] - y[0] / R[n]) / Cn[n]], 1, R[n])
                     for n in range(2))  # fmt: skip
    elif wiring == "parallel":
        direct = _integrate(lambda t, y: [(drive(t).sum() - y[0] / R) / Cn.sum()], 1, R)
    else:  # each segment's voltage v_n: C_n v_n' = I_n - phi / R, phi = sum v_n
        direct = _integrate(lambda t, y: (drive(t) - y.sum() / R) / Cn, 2, R)
    assert float(P) == pytest.approx(direct, rel=1e-4)


def test_one_load_harvests_no_more_than_the_segments_on_their_own_loads():
    spec = _spectrum()
    rng = np.random.default_rng(3)
    ends = np.sort(rng.choice(51, size=(200, 4), replace=True), axis=1)
    ends = ends[(np.diff(ends, axis=1) > 0).all(axis=1)]
    ii, jj = ends[:, 0::2], ends[:, 1::2]
    s = rng.choice([-1, 1], size=ii.shape)
    separate, _ = design_power(spec, X, CPL, THETA, ii, jj, s, "separate")
    for wiring in ("parallel", "series"):
        wired, _ = design_power(spec, X, CPL, THETA, ii, jj, s, wiring)
        assert np.all(wired <= separate * (1 + 1e-12))
        assert np.any(wired < 0.9 * separate)  # the bound is not trivially tight


def test_the_log_grid_bound_holds_for_sums_and_minima_of_conditions():
    spec = _spectrum()
    D = spec.difference(np.arange(0, 20), np.arange(25, 45))
    Cp = CPL * (X[25:45] - X[0:20])
    s = np.linspace(np.log(1.0), np.log(1e4), 25)
    h = s[1] - s[0]
    grid = np.array([mean_power(spec, D, Cp, np.exp(v), THETA) for v in s])  # (grid, ranges)
    fine = np.array(
        [mean_power(spec, D, Cp, np.exp(v), THETA) for v in np.linspace(s[0], s[-1], 2000)]
    )
    for agg in (np.sum, np.min):
        assert agg(fine, axis=1).max() <= agg(grid, axis=1).max() * log_grid_bound(h)
