"""Limit cycle of a coupled run: its figures (frequency, tip amplitude, peak voltage), and
the test that ends a run once it is on it (``time.settle``)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from acc import CircuitConstants, StudySpec, criterion_range, voltages
from peh_signals import NotLimitCycleError, classify_motion, period_amplitudes, steady_metrics

if TYPE_CHECKING:
    from ..model import BeamModel
    from ..record import Recorder

__all__ = [
    "criterion_ranges_steady",
    "lco_summary",
    "Settled",
    "on_limit_cycle",
    "settle_state",
    "tip_motion",
    "watched_voltages",
    "NO_FLUTTER",
]

#: how a run that ends on its own (time.settle) ended without a limit cycle
NO_FLUTTER = "no flutter"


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


class Settled(Exception):
    """The run reached its limit cycle, or its motion died away (time.settle): end it
    here. ``args[0]`` says which: "limit cycle" or "no flutter"."""


def tip_motion(recorder: Recorder, model: BeamModel, since: float = 0.0):
    """(t, transverse tip displacement) of the recorded samples from ``since``."""
    n = recorder.n
    t = recorder.t[:n]
    keep = t >= since
    return t[keep], recorder.d[:n, -3:-1][keep] @ model.normal


def settle_state(recorder: Recorder, model: BeamModel, settle, since: float) -> str | None:
    """ "limit cycle" once the tip motion and the voltage hold ``settle.periods`` steady
    periods; "no flutter" once the tip's amplitude has fallen by more than ``settle.rtol``
    in each of the last ``settle.periods`` periods and is below half the largest it had
    since ``since`` (a decay after the start pulse, not a dip on the way up); else None."""
    if on_limit_cycle(recorder, model, settle, since):
        return "limit cycle"
    t, tip = tip_motion(recorder, model, since)
    if t.size < 16:
        return None
    out = classify_motion(t, tip, rtol=settle.rtol, min_periods=settle.periods)
    if out.kind != "decaying":
        return None
    if out.change_per_period is None:  # died out
        return NO_FLUTTER
    _, _, amp = period_amplitudes(t, tip)
    if out.change_per_period < -settle.rtol and out.amplitude < 0.5 * float(amp.max()):
        return NO_FLUTTER
    return None


def on_limit_cycle(recorder: Recorder, model: BeamModel, settle, since: float) -> bool:
    """True when the tip motion (and the voltage) recorded after ``since`` hold
    ``settle.periods`` steady whole periods."""
    t, tip = tip_motion(recorder, model, since)
    if t.size < 16:
        return False
    try:
        m = steady_metrics(t, tip, rtol=settle.rtol, min_periods=settle.periods)
        if not m.steady[0] or model.electrode is None:
            return bool(m.steady[0])
        voltage = watched_voltages(recorder, model)[:, recorder.t[: recorder.n] >= since]
        mv = steady_metrics(
            t, voltage, period=m.period, rtol=settle.rtol, min_periods=settle.periods
        )
        if not mv.steady.all():
            return False
        return criterion_ranges_steady(recorder, model, settle, since, m.period)
    except NotLimitCycleError:
        return False


def watched_voltages(recorder: Recorder, model: BeamModel) -> np.ndarray:
    """(rows, n) the recorded voltages whose limit cycle the settle test waits for: every
    load's. Separate loads: each segment's (each is a power of its own); series: the one
    load's, the sum of the segment voltages (a segment's own voltage is no power; past
    the load's they differ only by charges that never decay); parallel: the one voltage."""
    circuit = model.scene.circuit
    if circuit is not None and circuit.wiring == "series":
        return recorder.load_voltage()[None, :]
    return recorder.voltages().T


#: the share of ``settle.rtol`` that the criterion's ranges must hold in the run: the
#: ranking tests them again on the written record (its stations, every other sample, its
#: own period from the whole field), and the two estimates of one 2 % test differ by a few
#: hundredths of a per cent: v13p4_r20p6 passed the run's test and its ACC range then
#: changed by 2.03 % in the ranking's, which refused it and stopped the study
RANKING_MARGIN = 0.75


def criterion_ranges_steady(
    recorder: Recorder, model: BeamModel, settle, since: float, period: float
) -> bool:
    """True when the range that the criterion chooses in each of ``settle.studies``
    holds a steady one-way voltage over ``settle.periods`` periods within
    ``RANKING_MARGIN * settle.rtol``: what the ranking tests of its answer
    (``acc.rank_study``, at ``settle.rtol``), on the rotation field recorded since
    ``since``, its criterion read from the last periods as the ranking reads it."""
    if not settle.studies or model.electrode is None:
        return True
    n = recorder.n
    keep = recorder.t[:n] >= since
    t = recorder.t[:n][keep]
    _, _, at_stations = model.sampler(recorder.s)
    Q = np.asarray(at_stations @ recorder.d[:n][keep].T)  # (stations, times)
    cycle = t >= t[-1] - settle.periods * period
    spec = StudySpec(length=settle.electrode_length, min_length=settle.min_length)
    ranges = np.array([criterion_range(s, recorder.s, Q[:, cycle], spec) for s in settle.studies])
    e = model.electrode
    # c per length from the section: a parallel wiring's one electrode spans gaps
    circuit = CircuitConstants(theta=e.theta, c=model.section.capacitance_per_length, R=e.R)
    phi = voltages(t, recorder.s, Q, ranges, circuit, period=period)
    m = steady_metrics(t, phi, period=period, rtol=RANKING_MARGIN * settle.rtol,
                       min_periods=settle.periods)  # fmt: skip
    return bool(m.steady.all())
