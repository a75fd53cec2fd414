"""The outcome of a motion: limit cycle, decay (no flutter), growth, beating; the
envelope's rate against the rate the test signal was built with."""

import numpy as np
import pytest

from peh_signals import classify_motion, period_amplitudes

F = 13.0  # Hz, about the slow branch
T = np.arange(0.0, 1.2, 2e-4)


def test_a_steady_oscillation_is_a_limit_cycle():
    out = classify_motion(T, 0.1 * np.sin(2 * np.pi * F * T) + 0.01)
    assert out.kind == "limit cycle" and out.flutters
    assert out.period_s == pytest.approx(1 / F, rel=1e-3)


@pytest.mark.parametrize("sigma", [-3.0, -0.5, 0.5, 3.0])
def test_the_envelope_rate_is_the_signals(sigma):
    """exp(sigma t) sin: decaying below 0, growing above; the rate within 2 %."""
    y = 0.05 * np.exp(sigma * T) * np.sin(2 * np.pi * F * T)
    out = classify_motion(T, y)
    assert out.kind == ("decaying" if sigma < 0 else "growing")
    assert out.flutters == (sigma > 0)
    assert out.rate_per_s == pytest.approx(sigma, rel=0.02)
    assert out.change_per_period == pytest.approx(np.exp(sigma / F) - 1, rel=0.05)


def test_a_beating_motion_is_irregular():
    """Two close frequencies: the amplitude rises and falls, neither a decay nor a growth,
    and the steady test refuses it."""
    y = np.sin(2 * np.pi * F * T) + 0.6 * np.sin(2 * np.pi * 1.25 * F * T)
    assert classify_motion(T, y).kind == "irregular"


def test_a_pulse_that_died_out_is_no_flutter():
    # three periods of motion, then stillness for more than two periods
    y = np.where(T < 3 / F, np.sin(2 * np.pi * F * T), 0.0) * np.exp(-5 * T)
    out = classify_motion(T, y)
    assert out.kind == "decaying" and not out.flutters


def test_too_few_periods_are_not_judged():
    t = T[T < 0.2]
    assert classify_motion(t, np.sin(2 * np.pi * F * t) * (1 + t)).kind == "too short"


def test_a_record_with_no_samples_in_its_window_is_too_short():
    # a run whose time.end comes before time.settle.after: nothing to judge, no error
    for n in (0, 1):
        out = classify_motion(T[:n], np.zeros(n))
        assert out.kind == "too short" and f"{n} samples" in out.reason


def test_period_amplitudes_of_a_known_signal():
    start, length, amp = period_amplitudes(T, 0.2 * np.sin(2 * np.pi * F * T))
    np.testing.assert_allclose(length, 1 / F, rtol=1e-4)
    np.testing.assert_allclose(amp, 0.2, rtol=1e-3)
    assert start.size == 15  # 15.6 periods, the first crossing at t = 0


def test_a_window_too_short_for_periods_is_not_a_motion_that_died():
    """40 ms of a 10 Hz oscillation after a pulse (the paper flag at 6 m/s): no period fits
    in it, so it proves nothing; the same oscillation over 0.4 s, slowly decaying, is a
    decay with its rate."""
    t = np.arange(0.1, 0.14, 4e-4)
    y = 5e-3 * np.exp(-2.0 * t) * np.sin(2 * np.pi * 10 * t)
    assert classify_motion(t, y).kind == "too short"
    t = np.arange(0.1, 1.0, 4e-4)
    out = classify_motion(t, 5e-3 * np.exp(-2.0 * t) * np.sin(2 * np.pi * 10 * t))
    assert out.kind == "decaying" and out.rate_per_s == pytest.approx(-2.0, rel=0.05)
