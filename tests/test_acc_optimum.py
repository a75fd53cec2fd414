"""Exact optimum over station pairs and optimal load, against the harmonic solution."""

import numpy as np
import pytest

import acc
from acc import NotLimitCycleError, modes

THETA = -5.016e-3  # N m/V


def harmonic_field(nx=41, mode=2, D=0.02, f=5.0, dt=1e-3, t_end=2.0):
    x = np.linspace(0.0, 1.0, nx)
    t = np.arange(0.0, t_end + 0.5 * dt, dt)
    shape = D * modes.mode_slope(x, mode)
    return t, x, np.outer(shape, np.sin(2 * np.pi * f * t)), shape


def harmonic_peak(shape_diff, length, w, c, R):
    """Steady |phi| of dpsi = s sin(w t): |theta s| w R / sqrt(1 + (w R c L)^2)."""
    return np.abs(THETA * shape_diff) * w * R / np.hypot(1.0, w * R * c * length)


def test_exact_optimum_matches_the_harmonic_solution_for_every_pair():
    t, x, Q, shape = harmonic_field()
    c, R, w = 1e-3, 50.0, 2 * np.pi * 5.0  # w tau from 0.04 to 1.6 over the pair lengths
    ex = acc.exact_optimum(
        t, x, Q, acc.CircuitConstants(THETA, c, R), steady=acc.SteadyTest(rtol=5e-4)
    )
    i = np.searchsorted(x, ex.x1)
    j = np.searchsorted(x, ex.x2)
    assert ex.x1.size == 41 * 40 // 2 and np.all(ex.steady)
    expected = harmonic_peak(shape[j] - shape[i], x[j] - x[i], w, c, R)
    np.testing.assert_allclose(ex.peak, expected, rtol=1e-3)
    np.testing.assert_allclose(ex.power, expected**2 / (2 * R), rtol=2e-3)
    k = int(np.argmax(expected))
    assert ex.by_voltage == (x[i[k]], x[j[k]])
    assert ex.period == pytest.approx(0.2, rel=1e-4)


def loop_exact(t, x, Q, c, R, period, min_length=0.0):
    best_v, best_p, out = (-1.0, None), (-1.0, None), {}
    for i in range(len(x)):
        for j in range(i + 1, len(x)):
            if x[j] - x[i] < min_length:
                continue
            phi = acc.voltage(t, x, Q, x[i], x[j], acc.CircuitConstants(THETA, c, R))
            v = acc.steady_peak(t, phi, period=period)
            p = acc.mean_power(t, phi, R, period=period)
            out[(x[i], x[j])] = (v, p)
            best_v = max(best_v, (v, (x[i], x[j])), key=lambda e: e[0])
            best_p = max(best_p, (p, (x[i], x[j])), key=lambda e: e[0])
    return best_v[1], best_p[1], out


@pytest.mark.parametrize("uniform_stations", [True, False])
def test_exact_optimum_equals_a_loop_over_pairs_in_small_blocks(uniform_stations):
    rng = np.random.default_rng(2)
    x = (
        np.linspace(0.12, 0.7, 13)
        if uniform_stations
        else np.sort(np.concatenate([[0.12, 0.7], rng.uniform(0.12, 0.7, 11)]))
    )
    t = np.arange(0.0, 1.5, 1e-3)
    Q = modes.rotation_field(
        x,
        t,
        clamp_x=0.12,
        length=0.58,
        amplitudes=[0.02, 0.008, 0.003],
        phases=[0.0, 1.3, 2.1],
        frequency=6.0,
        rise_time=0.05,
    )
    c, R = 2.6562e-4, 2e3
    # max_bytes small enough for blocks of one to three pairs
    ex = acc.exact_optimum(
        t, x, Q, acc.CircuitConstants(THETA, c, R), min_length=0.1, max_bytes=3 * 8 * 8 * t.size
    )
    by_v, by_p, table = loop_exact(t, x, Q, c, R, ex.period, min_length=0.1)
    assert ex.by_voltage == by_v and ex.by_power == by_p
    got = {(a, b): (v, p) for a, b, v, p in zip(ex.x1, ex.x2, ex.peak, ex.power, strict=True)}
    assert got.keys() == table.keys()
    for key, (v, p) in table.items():
        assert got[key][0] == pytest.approx(v, rel=1e-10)
        assert got[key][1] == pytest.approx(p, rel=1e-10)


def test_constrained_optima_are_subsets_of_all_pairs():
    t, x, Q, _ = harmonic_field(nx=31, mode=3)
    c, R = 1e-3, 50.0
    full = acc.exact_optimum(t, x, Q, acc.CircuitConstants(THETA, c, R))
    tip = acc.exact_optimum(t, x, Q, acc.CircuitConstants(THETA, c, R), x2=1.0)
    assert np.all(tip.x2 == 1.0) and tip.x1.size == 30
    sel = full.x2 == 1.0
    np.testing.assert_allclose(np.sort(tip.peak), np.sort(full.peak[sel]), rtol=1e-12)
    fixed = acc.exact_optimum(t, x, Q, acc.CircuitConstants(THETA, c, R), length=0.2)
    np.testing.assert_allclose(fixed.x2 - fixed.x1, 0.2, atol=1e-12)
    assert fixed.x1.size == 25
    with pytest.raises(ValueError, match="x2: must be a station"):
        acc.exact_optimum(t, x, Q, acc.CircuitConstants(THETA, c, R), x2=0.99)


def test_exact_optimum_refuses_a_field_without_limit_cycle():
    x = np.linspace(0.0, 1.0, 11)
    t = np.arange(0.0, 1.0, 1e-3)
    Q = np.outer(modes.mode_slope(x, 1), np.exp(3 * t) * np.sin(2 * np.pi * 10 * t))
    with pytest.raises(NotLimitCycleError, match="none of the 55 ranges has reached a limit cycle"):
        acc.exact_optimum(t, x, Q, acc.CircuitConstants(THETA, 1e-3, 50.0))


def test_optimal_resistance_of_a_harmonic_motion():
    # P(R) = (theta D w)^2 R / (2 (1 + (w R C_p)^2)) is largest at R = 1 / (w C_p)
    t, x, Q, _ = harmonic_field(nx=21, mode=1, f=5.0, t_end=1.6)
    c, w = 2.6562e-4, 2 * np.pi * 5.0
    x1, x2 = 0.3, 0.8
    R_opt = acc.optimal_resistance(t, x, Q, x1, x2, acc.CircuitConstants(THETA, c, 1.0))
    assert R_opt == pytest.approx(1.0 / (w * c * (x2 - x1)), rel=1e-2)
    with pytest.raises(ValueError, match="widen bounds"):
        acc.optimal_resistance(
            t, x, Q, x1, x2, acc.CircuitConstants(THETA, c, 1.0), bounds=(1.0, 100.0)
        )


def test_an_optimal_load_beside_unsteady_loads_is_not_called_an_optimum():
    """A motion steady in displacement but not in rate (a beating fifth harmonic): the
    voltage of a small load, which follows the rate, changes by more than the 2 % a
    period the steady test allows, that of a large load does not. The best steady load
    is then an edge of the steady loads (421.7 Ohm against the harmonic 1 / (w C_p) =
    240 Ohm), and no optimum."""
    x = np.linspace(0.0, 1.0, 21)
    t = np.arange(0.0, 1.6 + 5e-4, 1e-3)
    w = 2 * np.pi * 5.0
    beat = np.sin(w * t) + 0.02 * (1.0 + np.sin(w * t / 3.3)) * np.sin(5 * w * t)
    Q = np.outer(0.02 * modes.mode_slope(x, 1), beat)
    circuit = acc.CircuitConstants(THETA, 2.6562e-4, 1.0)
    with pytest.raises(NotLimitCycleError, match="borders one whose voltage is not on"):
        acc.optimal_resistance(t, x, Q, 0.3, 0.8, circuit)
    # the same harmonic without the beat: the optimum, as above
    Q = np.outer(0.02 * modes.mode_slope(x, 1), np.sin(w * t))
    R = acc.optimal_resistance(t, x, Q, 0.3, 0.8, circuit)
    assert R == pytest.approx(1.0 / (w * 2.6562e-4 * 0.5), rel=1e-2)


@pytest.mark.parametrize("max_rows", [1, 3, 7, 50])
def test_pair_blocks_cover_every_pair_once(max_rows):
    from acc.optimum import _blocks

    d = np.repeat([1, 2, 3, 5, 8], [9, 1, 1, 20, 2])
    slices = list(_blocks(d, max_rows))
    covered = np.concatenate([np.arange(d.size)[s] for s in slices])
    np.testing.assert_array_equal(covered, np.arange(d.size))
    assert all(s.stop - s.start <= max_rows for s in slices)
    # a block holds a single offset whenever its run is at least max_rows long
    for s in slices:
        if np.any(np.bincount(d)[np.unique(d[s])] >= max_rows):
            assert np.unique(d[s]).size == 1
