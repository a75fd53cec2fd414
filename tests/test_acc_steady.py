"""LCO period, steady peak and mean power; refusals of signals that are no limit cycle."""

import numpy as np
import pytest

import acc
from acc import NotLimitCycleError


def lco(t, T=0.137, a1=1.3, a3=0.4, rise=0.0):
    env = 1.0 if rise == 0.0 else -np.expm1(-t / rise)
    return env * (a1 * np.sin(2 * np.pi * t / T) + a3 * np.sin(6 * np.pi * t / T + 0.3))


def fine_reference(T=0.137, a1=1.3, a3=0.4):
    """Peak and mean square of one period of the steady signal, on a very fine grid."""
    s = np.linspace(0.0, T, 200001)
    y = lco(s, T, a1, a3)
    return np.max(np.abs(y)), np.trapezoid(y**2, s) / T


@pytest.mark.parametrize("T", [0.0513, 0.137, 0.31])
def test_period_of_a_two_harmonic_signal(T):
    t = np.arange(0.0, 2.5, 5e-4)
    assert acc.lco_period(t, lco(t, T=T, rise=0.2)) == pytest.approx(T, rel=1e-3)


def test_period_of_a_field_and_of_unequal_samples():
    rng = np.random.default_rng(0)
    t = np.sort(np.concatenate([[0.0, 2.0], rng.uniform(0.0, 2.0, 3000)]))
    shapes = rng.standard_normal((5, 1))
    field = shapes * lco(t)[None, :] + 0.1 * shapes**2 * lco(t, a1=0.0, a3=1.0)[None, :]
    assert acc.lco_period(t, field) == pytest.approx(0.137, rel=1e-3)


def test_steady_peak_and_power_drop_the_transient():
    t = np.arange(0.0, 3.0, 5e-4)
    phi = lco(t, rise=0.15)
    peak, ms = fine_reference()
    R = 47.0
    # rise time 0.15 s: the envelope is within 1e-3 of one after 1 s; rtol 1e-3 keeps
    # only periods past that
    assert acc.steady_peak(t, phi, rtol=1e-3) == pytest.approx(peak, rel=1e-3)
    assert acc.mean_power(t, phi, R, rtol=1e-3) == pytest.approx(ms / R, rel=2e-3)
    sm = acc.steady_metrics(t, phi, R, rtol=1e-3)
    assert 0.9 < sm.start[0] < 1.3  # the transient is cut where the envelope is within 1e-3
    # the default rtol 2 % accepts the envelope from about 0.6 s on: a bias < 2 %
    loose = acc.steady_metrics(t, phi, R)
    assert loose.start[0] < sm.start[0]
    assert loose.peak[0] == pytest.approx(peak, rel=2e-2)


def test_steady_metrics_of_many_rows_equal_single_calls():
    t = np.arange(0.0, 2.0, 5e-4)
    rows = np.vstack([lco(t, rise=0.1), 0.3 * lco(t, a3=1.0, rise=0.05), -2.0 * lco(t)])
    sm = acc.steady_metrics(t, rows, 10.0, period=0.137)
    for k in range(3):
        assert sm.peak[k] == pytest.approx(acc.steady_peak(t, rows[k], period=0.137), rel=1e-14)
        assert sm.mean_power[k] == pytest.approx(
            acc.mean_power(t, rows[k], 10.0, period=0.137), rel=1e-14
        )


def test_power_integral_is_exact_for_piecewise_linear_signals():
    # a triangle wave is linear between its samples: its mean square over whole periods
    # is exactly a^2 / 3 even with period boundaries between samples
    T, a = 0.1, 2.0
    t = np.arange(0.0, 1.0, 0.00125)  # the corners at T/4 = 0.025 are on samples
    phase = (t / T) % 1.0
    tri = a * (1.0 - 4.0 * np.abs(phase - 0.5))
    assert acc.mean_power(t, tri, 1.0, period=T) == pytest.approx(a**2 / 3.0, rel=1e-12)


@pytest.mark.parametrize(
    ("signal", "match"),
    [
        (lambda t: np.exp(t) * np.sin(2 * np.pi * t / 0.137), "has not reached a limit cycle"),
        (lambda t: np.random.default_rng(1).standard_normal(t.size), "no periodic motion"),
        (lambda t: np.sin(2 * np.pi * t / 1.7), "no period found up to"),
        (
            lambda t: np.sin(2 * np.pi * (2.0 + 3.0 * t) * t),
            "not reached a limit cycle|no periodic",
        ),
        (lambda t: np.full(t.size, 0.3), "constant"),
        (lambda t: t, "no period found up to"),
    ],
)
def test_signals_that_are_no_limit_cycle_are_refused_with_a_reason(signal, match):
    t = np.arange(0.0, 3.0, 1e-3)
    with pytest.raises(NotLimitCycleError, match=match):
        acc.steady_peak(t, signal(t))


def test_too_few_periods_are_refused():
    t = np.arange(0.0, 1.0, 1e-3)
    with pytest.raises(NotLimitCycleError, match="holds 2 whole periods"):
        acc.steady_peak(t, np.sin(2 * np.pi * t / 0.4), period=0.4)


def test_too_coarse_sampling_is_refused():
    t = np.arange(0.0, 2.0, 0.02)
    with pytest.raises(NotLimitCycleError, match="spans only 5 samples"):
        acc.steady_peak(t, np.sin(2 * np.pi * t / 0.1), period=0.1)


def test_bad_arguments():
    t = np.arange(0.0, 1.0, 1e-3)
    y = np.sin(2 * np.pi * t / 0.1)
    with pytest.raises(ValueError, match="rtol"):
        acc.steady_peak(t, y, rtol=0.0)
    with pytest.raises(ValueError, match="R: must be positive"):
        acc.mean_power(t, y, -1.0)
    with pytest.raises(ValueError, match="phi: expected one signal"):
        acc.steady_peak(t, np.vstack([y, y]))
    with pytest.raises(ValueError, match="phi: value at row 0, time sample 3"):
        acc.steady_peak(t, np.where(np.arange(t.size) == 3, np.nan, y))


def test_power_integral_with_unequal_steps():
    # the same triangle wave sampled at random times plus all its corners
    T, a = 0.1, 2.0
    rng = np.random.default_rng(3)
    corners = np.arange(0.0, 1.0, T / 4)
    t = np.unique(np.concatenate([corners, rng.uniform(0.0, 1.0, 700)]))
    tri = a * (1.0 - 4.0 * np.abs((t / T) % 1.0 - 0.5))
    assert acc.mean_power(t, tri, 2.0, period=T) == pytest.approx(a**2 / 6.0, rel=1e-12)


@pytest.mark.parametrize(
    "transient",
    [
        # a decaying beat: a second frequency that dies out on top of the limit cycle
        lambda t: 1.5 * np.exp(-t / 0.2) * np.sin(2 * np.pi * 1.3 * t / 0.1),
        # an overshoot that decays onto a smaller limit cycle
        lambda t: 2.0 * np.exp(-t / 0.2) * np.sin(2 * np.pi * t / 0.1),
    ],
)
def test_steady_peak_ignores_a_larger_transient(transient):
    # limit cycle sin(2 pi t / T), T = 0.1 s, amplitude 1 (a sample sits on every crest:
    # 200 samples a period); the transient's peak is 2-3 times larger
    t = np.arange(0.0, 3.0, 5e-4)
    phi = np.sin(2 * np.pi * t / 0.1) + transient(t)
    assert np.max(np.abs(phi)) > 2.0
    assert acc.steady_peak(t, phi, rtol=1e-3) == pytest.approx(1.0, rel=2e-3)
    # mean of sin^2 over whole periods is 1/2
    assert acc.mean_power(t, phi, 10.0, rtol=1e-3) == pytest.approx(0.5 / 10.0, rel=4e-3)
    sm = acc.steady_metrics(t, phi, rtol=1e-3)
    assert sm.peak[0] == pytest.approx(1.0, rel=2e-3) and sm.start[0] > 1.0
