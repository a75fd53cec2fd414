import numpy as np
import pytest

from beam_solver.coupling.lco import lco_summary


def test_lco_of_a_saturating_oscillation():
    t = np.linspace(0.0, 1.0, 5001)
    envelope = 0.1 * np.tanh(t / 0.1)
    tip = 0.002 + envelope * np.sin(2 * np.pi * 24.0 * t)
    out = lco_summary(t, tip, 300.0 * tip)
    assert out["reached"]
    assert out["frequency_hz"] == pytest.approx(24.0, rel=1e-3)
    assert out["tip_amplitude_m"] == pytest.approx(0.1, rel=1e-3)
    assert out["tip_mean_m"] == pytest.approx(0.002, abs=1e-4)
    assert out["voltage_peak_V"] == pytest.approx(300.0 * 0.102, rel=1e-3)


def test_a_growing_oscillation_is_no_limit_cycle():
    t = np.linspace(0.0, 1.0, 5001)
    out = lco_summary(t, np.exp(3 * t) * np.sin(2 * np.pi * 20.0 * t))
    assert not out["reached"] and "limit cycle" in out["reason"]
