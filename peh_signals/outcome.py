"""What a run's motion did: settled on a limit cycle, died away, kept growing, or neither.

A flag that does not flutter is an answer ("no flutter at this condition"), not a failed
run; a flag still growing needs a longer run; a beating one another start. The test works
on one signal (the tip's transverse displacement): its whole periods are cut at the
upward crossings of the tail's mean, and the amplitude of each (half its peak-to-peak)
gives the envelope. The envelope's trend over the last periods, as a rate per second, is
what tells decay from growth.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .checks import as_times
from .steady import NotLimitCycleError, steady_metrics

__all__ = ["Outcome", "classify_motion", "period_amplitudes"]

#: the outcomes, in the words a report uses
LIMIT_CYCLE, DECAYING, GROWING, IRREGULAR, TOO_SHORT = (
    "limit cycle",
    "decaying",
    "growing",
    "irregular",
    "too short",
)


@dataclass(frozen=True)
class Outcome:
    """kind: one of ``limit cycle``, ``decaying`` (no flutter), ``growing``, ``irregular``,
    ``too short``; rate_per_s: the envelope's exponential rate over the last periods
    (negative: decay), 1/s; change_per_period: the last periods' mean relative change of
    the amplitude; amplitude: the last whole period's; period_s: the mean of the last
    periods; periods: whole periods found; reason: one line for a log or a report."""

    kind: str
    rate_per_s: float | None
    change_per_period: float | None
    amplitude: float | None
    period_s: float | None
    periods: int
    reason: str

    @property
    def flutters(self) -> bool:
        """False only for a motion that dies away."""
        return self.kind != DECAYING

    def as_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def period_amplitudes(t, y) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Whole periods of ``y`` cut at its upward crossings of the mean of its second half:
    (start times, lengths, amplitudes = half the peak-to-peak in each), oldest first."""
    t = as_times(t, np.size(y))
    y = np.asarray(y, dtype=float)
    level = float(np.mean(y[y.size // 2 :]))
    z = y - level
    up = np.flatnonzero((z[:-1] < 0.0) & (z[1:] >= 0.0))
    if up.size < 2:
        return np.empty(0), np.empty(0), np.empty(0)
    # the crossing time by linear interpolation between the two samples
    tc = t[up] - z[up] * (t[up + 1] - t[up]) / (z[up + 1] - z[up])
    # per period: the max and min of the samples between its two crossings
    idx = np.searchsorted(t, tc)
    hi = np.maximum.reduceat(y, idx)[:-1]
    lo = np.minimum.reduceat(y, idx)[:-1]
    return tc[:-1], np.diff(tc), 0.5 * (hi - lo)


def classify_motion(t, y, *, rtol: float = 0.02, min_periods: int = 4) -> Outcome:
    """The outcome of the motion ``y(t)`` (the tip's transverse displacement, say).

    A limit cycle holds ``min_periods`` steady whole periods (peak and RMS within ``rtol``,
    as :func:`peh_signals.steady.steady_metrics`). Otherwise the amplitudes of the last
    ``min_periods`` periods decide: each smaller than the one before is a decay, each
    larger a growth, anything else irregular. A record that has died out to below a
    thousandth of its largest swing, with no whole period left, also counts as decaying.
    """
    if np.size(t) < 2 and np.size(y) == np.size(t):
        # a run that ended before its window opened (time.end before time.settle.after)
        return Outcome(TOO_SHORT, None, None, None, None, 0,
                       f"{np.size(t)} samples, too few to judge")  # fmt: skip
    t = as_times(t, np.size(y))
    y = np.asarray(y, dtype=float)
    try:
        m = steady_metrics(t, y, rtol=rtol, min_periods=min_periods)
        if m.steady[0]:
            return Outcome(
                LIMIT_CYCLE, 0.0, 0.0, None, m.period, int(m.steady_periods[0]),
                f"{int(m.steady_periods[0])} steady periods of {m.period:.4g} s",
            )  # fmt: skip
    except NotLimitCycleError:
        pass
    start, length, amp = period_amplitudes(t, y)
    swing = float(np.ptp(y))
    if amp.size < min_periods + 1:
        # died out: it oscillated (a whole period at least), and since its last upward
        # crossing, for two of its periods or a third of the record, it has stayed within
        # a thousandth of its largest swing (a window too short to hold a period proves
        # nothing: 40 ms of a 10 Hz flag after its pulse is no decay)
        if amp.size >= 1 and swing > 0.0:
            quiet = t >= start[-1] + length[-1]
            mean_period = float(np.mean(length))
            needed = min(2.0 * mean_period, (t[-1] - t[0]) / 3.0)
            if t[-1] - (start[-1] + length[-1]) >= needed:
                tail = float(np.ptp(y[quiet]))
                if tail < 1e-3 * swing:
                    return Outcome(DECAYING, None, None, tail / 2, mean_period, int(amp.size),
                                   "the motion died out")  # fmt: skip
        return Outcome(
            TOO_SHORT, None, None, None, None, int(amp.size),
            f"{amp.size} whole periods, fewer than the {min_periods + 1} needed to judge",
        )  # fmt: skip
    last = amp[-(min_periods + 1) :]
    ratio = last[1:] / np.maximum(last[:-1], np.finfo(float).tiny)
    period = float(np.mean(length[-min_periods:]))
    # the envelope's rate: a least-squares line through log(amplitude) against time
    mid = start[-(min_periods + 1) :] + 0.5 * length[-(min_periods + 1) :]
    rate = float(np.polyfit(mid, np.log(np.maximum(last, np.finfo(float).tiny)), 1)[0])
    change = float(np.mean(ratio) - 1.0)
    args = (rate, change, float(amp[-1]), period, int(amp.size))
    trend = (
        f"amplitude {100 * change:+.1f} % a period (rate {rate:.3g} 1/s) over the last "
        f"{min_periods} periods"
    )
    if np.all(ratio < 1.0):
        return Outcome(DECAYING, *args, f"decaying: {trend}")
    if np.all(ratio > 1.0):
        return Outcome(GROWING, *args, f"growing: {trend}")
    spread = float(np.ptp(ratio))
    return Outcome(
        IRREGULAR, *args,
        f"irregular: the amplitude changed by {100 * (ratio.min() - 1):+.1f} to "
        f"{100 * (ratio.max() - 1):+.1f} % a period over the last {min_periods} periods "
        f"(spread {100 * spread:.1f} %)",
    )  # fmt: skip
