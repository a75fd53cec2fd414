"""Limit-cycle figures of a coupled run: frequency, tip amplitude, peak voltage."""

from __future__ import annotations

import numpy as np

from acc.steady import NotLimitCycleError, steady_metrics

__all__ = ["lco_summary"]


def lco_summary(t: np.ndarray, tip: np.ndarray, voltage: np.ndarray | None = None) -> dict:
    """LCO of the transverse tip displacement ``tip`` (nt,), m, and of the voltage (nt,), V.

    Returns ``reached`` False with the reason when the record holds no limit cycle;
    else the frequency, the mean and amplitude (half the peak-to-peak) of the tip
    over the steady periods, and the steady peak |voltage|.
    """
    try:
        m = steady_metrics(t, tip)
    except NotLimitCycleError as exc:
        return {"reached": False, "reason": str(exc)}
    if not m.steady[0]:
        return {"reached": False, "reason": m.reason(0)}
    window = t >= m.start[0]
    hi, lo = float(tip[window].max()), float(tip[window].min())
    out = {
        "reached": True,
        "frequency_hz": 1.0 / m.period,
        "start_s": float(m.start[0]),
        "steady_periods": int(m.steady_periods[0]),
        "tip_mean_m": 0.5 * (hi + lo),
        "tip_amplitude_m": 0.5 * (hi - lo),
    }
    if voltage is not None:
        try:
            out["voltage_peak_V"] = float(steady_metrics(t, voltage, period=m.period).peak[0])
        except NotLimitCycleError as exc:
            out["voltage_reason"] = str(exc)
    return out
