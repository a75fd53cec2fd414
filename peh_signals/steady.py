"""Limit-cycle (LCO) metrics of a voltage signal: period, steady peak, mean power.

The period comes from the normalised autocorrelation (square difference function)
of the last part of the record. The record is then cut into whole periods counted
back from its last sample; the steady part is the longest run of trailing periods
whose peak ``|phi|`` and RMS both stay within ``rtol`` of those of the last period.
Everything before it is the transient. With fewer than ``min_periods`` steady
periods the signal has not reached a limit cycle and :class:`NotLimitCycleError`
says why.

The metrics of the paper (section 4.2): the maximum steady voltage, the largest
``|phi|`` over the steady periods, and the mean power ``phi**2 / R`` over them
(W, per the beam's width for a 2D model).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .checks import as_positive, as_rows, is_uniform

__all__ = [
    "NotLimitCycleError",
    "SteadyMetrics",
    "lco_period",
    "steady_metrics",
    "steady_peak",
    "mean_power",
]


class NotLimitCycleError(ValueError):
    """The signal has not (or not yet) settled on a limit cycle; the message says why."""


def _resample_uniform(t: np.ndarray, y: np.ndarray) -> tuple[float, np.ndarray]:
    """The rows of ``y`` on an equally spaced grid with the same number of samples."""
    if is_uniform(t):
        return (t[-1] - t[0]) / (t.size - 1), y
    grid = np.linspace(t[0], t[-1], t.size)
    i = np.clip(np.searchsorted(t, grid, side="right") - 1, 0, t.size - 2)
    w = (grid - t[i]) / (t[i + 1] - t[i])
    return grid[1] - grid[0], y[:, i] * (1.0 - w) + y[:, i + 1] * w


def lco_period(t, signal, *, tail: float = 0.5, min_correlation: float = 0.8) -> float:
    """Period of a (limit-cycle) oscillation from its normalised autocorrelation.

    The correlation at lag k is ``2 sum y[i] y[i+k] / sum (y[i]^2 + y[i+k]^2)`` over
    the overlap (the normalised square difference function): it reaches 1 at the
    period of a periodic signal without the bias that a short window gives the plain
    autocorrelation. The period is its first maximum above 95 % of the largest one
    past the first zero crossing, refined by a parabola through three lags.

    Parameters
    ----------
    t : (nt,) array, s
    signal : (nt,) or (n, nt) array
        One signal, or several sharing one period (e.g. a whole field ``[nx, nt]``:
        their correlation sums and energies are added before normalising).
    tail : float
        Fraction of the record, counted back from its end, that is analysed (the
        beginning holds the transient). Periods up to half of it can be found.
    min_correlation : float
        Smallest normalised autocorrelation at the period that counts as periodic.

    Returns
    -------
    float, s

    Raises
    ------
    NotLimitCycleError
        When the tail is constant, does not oscillate, or does not repeat itself.
    """
    t, y = as_rows(t, signal, "signal")
    if not 0.0 < tail <= 1.0:
        raise ValueError(f"tail: must lie in (0, 1], got {tail!r}")
    keep = t >= t[-1] - tail * (t[-1] - t[0])
    dt, ys = _resample_uniform(t[keep], y[:, keep])
    n = ys.shape[1]
    if n < 16:
        raise NotLimitCycleError(f"only {n} samples in the analysed tail; at least 16 are needed")
    ys = ys - ys.mean(axis=1, keepdims=True)
    if np.max(np.abs(ys)) <= 1e-12 * max(np.max(np.abs(y[:, keep])), 1e-300):
        raise NotLimitCycleError("the signal is constant over the analysed tail of the record")
    nfft = 1 << int(np.ceil(np.log2(2 * n)))
    spec = np.fft.rfft(ys, nfft, axis=1)
    r = np.fft.irfft(np.sum(spec.real**2 + spec.imag**2, axis=0), nfft)[:n]
    cum = np.concatenate(([0.0], np.cumsum(np.sum(ys * ys, axis=0))))
    lags = np.arange(n)
    m = cum[n - lags] + cum[n] - cum[lags]  # sum of y[i]^2 + y[i+k]^2 over the overlap
    # normalised square difference: 1 - sum (y[i] - y[i+k])^2 / m, exactly 1 at the
    # period of a periodic signal whatever the window (McLeod and Wyvill 2005)
    acf = np.divide(2.0 * r, m, out=np.zeros(n), where=m > 0.0)
    half = acf[: n // 2 + 1]
    window = t[-1] - t[keep][0]
    neg = np.flatnonzero(half < 0.0)
    if neg.size == 0:
        raise NotLimitCycleError(
            f"no oscillation found: the autocorrelation of the last {tail:.0%} of the record "
            f"({window:.4g} s) stays positive up to half of it; the record is too short for "
            "the period or the signal does not oscillate"
        )
    k0 = int(neg[0])
    inner = np.arange(k0 + 1, half.size - 1)
    peaks = inner[(half[inner] >= half[inner - 1]) & (half[inner] > half[inner + 1])]
    if peaks.size == 0:
        raise NotLimitCycleError(
            f"no period found up to {(half.size - 1) * dt:.4g} s, half the analysed last "
            f"{tail:.0%} of the record: the period may be longer (give a longer record or a "
            "larger tail) or the signal does not repeat"
        )
    kbest = int(peaks[np.argmax(half[peaks])])
    if half[kbest] < min_correlation:
        raise NotLimitCycleError(
            f"no periodic motion: the best normalised autocorrelation is {half[kbest]:.3f} "
            f"(lag {kbest * dt:.4g} s), below min_correlation={min_correlation}"
        )
    k = int(peaks[np.flatnonzero(half[peaks] >= 0.95 * half[kbest])[0]])
    shift = 0.0
    if 0 < k < half.size - 1:
        curv = half[k - 1] - 2.0 * half[k] + half[k + 1]
        if curv < 0.0:
            shift = 0.5 * (half[k - 1] - half[k + 1]) / curv
    return float((k + shift) * dt)


@dataclass(frozen=True)
class SteadyMetrics:
    """Limit-cycle metrics of ``n`` signals sharing one period.

    Attributes
    ----------
    period : float, s
    peak : (n,) array, V
        Largest ``|phi|`` over the steady periods (NaN where not steady).
    mean_power : (n,) array or None, W
        Mean of ``phi**2 / R`` over the steady periods (NaN where not steady);
        None when no ``R`` was given.
    steady_periods : (n,) int array
        Number of trailing whole periods that agree within ``rtol``.
    start : (n,) array, s
        Start of the steady part (end of the transient).
    change : (n,) array
        Largest relative change of peak or RMS over the last ``min_periods`` periods.
    steady : (n,) bool array
        ``steady_periods >= min_periods``.
    whole_periods : int
        Whole periods in the record.
    rtol : float
    min_periods : int
    """

    period: float
    peak: np.ndarray
    mean_power: np.ndarray | None
    steady_periods: np.ndarray
    start: np.ndarray
    change: np.ndarray
    steady: np.ndarray
    whole_periods: int
    rtol: float
    min_periods: int

    def reason(self, k: int = 0) -> str:
        """Why signal ``k`` is not on a limit cycle ('' when it is)."""
        if self.steady[k]:
            return ""
        return (
            f"peak |phi| or RMS changes by {100 * self.change[k]:.3g} % over the last "
            f"{self.min_periods} periods of T = {self.period:.5g} s (rtol {100 * self.rtol:.3g} %; "
            f"{int(self.steady_periods[k])} of {self.whole_periods} whole periods agree): "
            "the signal has not reached a limit cycle"
        )


def _prefix_at(a: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """``sum(a[:, :m])`` for each ``m`` in ``idx`` (``0 <= m < a.shape[1]``), by reduceat."""
    u, inv = np.unique(idx, return_inverse=True)
    starts = np.concatenate(([0], u))
    sums = np.add.reduceat(a, starts, axis=1)[:, :-1]  # slices [0, u0), [u0, u1), ...
    sums[:, np.flatnonzero(np.diff(starts) == 0)] = 0.0  # reduceat gives a[start] if empty
    return np.cumsum(sums, axis=1)[:, inv.ravel()]


def _window_energy(t: np.ndarray, y: np.ndarray, bounds: np.ndarray) -> np.ndarray:
    """``int y**2 dt`` of the piecewise-linear rows of ``y`` between consecutive ``bounds``.

    On a step of length h from value a to b the integral is ``h (a*a + a*b + b*b) / 3``.
    Whole steps are summed from prefix sums (with equal steps, of the squares and of
    the neighbour products separately, so no per-step array is formed); the partial
    steps at the bounds are added exactly.

    Returns
    -------
    (n, nb - 1) array, (unit of y)^2 s
    """
    i = np.clip(np.searchsorted(t, bounds, side="right") - 1, 0, t.size - 2)
    h = np.diff(t)
    if is_uniform(t):
        sq = y * y
        # sum over steps k < i of sq[k] + sq[k+1] + y[k] y[k+1]
        sq_lo = _prefix_at(sq, i)
        sq_hi = _prefix_at(sq, i + 1) - sq[:, :1]
        prod = y[:, :-1] * y[:, 1:]
        full = (sq_lo + sq_hi + _prefix_at(prod, i)) * (h[0] / 3.0)
    else:
        seg = (y[:, :-1] ** 2 + y[:, 1:] ** 2 + y[:, :-1] * y[:, 1:]) * (h / 3.0)
        full = _prefix_at(seg, i)
    hk = h[i]
    sk = (bounds - t[i]) / hk
    y0, dy = y[:, i], y[:, i + 1] - y[:, i]
    part = hk * (y0**2 * sk + y0 * dy * sk**2 + dy**2 * sk**3 / 3.0)
    return np.diff(full + part, axis=1)


def metrics_rows(
    t: np.ndarray, y: np.ndarray, R, T: float, rtol: float, min_periods: int
) -> SteadyMetrics:
    """Unchecked kernel of :func:`steady_metrics` for a block ``y`` of shape ``(n, nt)``."""
    span = t[-1] - t[0]
    K = int(np.floor(span / T * (1.0 + 1e-12)))
    if K < min_periods:
        raise NotLimitCycleError(
            f"the record ({span:.4g} s) holds {K} whole periods of T = {T:.5g} s; "
            f"at least min_periods={min_periods} are needed"
        )
    per_period = T / float(np.median(np.diff(t)))
    if per_period < 8.0:
        raise NotLimitCycleError(
            f"the period T = {T:.5g} s spans only {per_period:.3g} samples; at least 8 are needed"
        )
    bounds = t[-1] - T * np.arange(K, -1, -1, dtype=float)
    bounds[0] = max(bounds[0], t[0])
    starts = np.searchsorted(t, bounds[:-1], side="left")
    if np.any(np.diff(starts) <= 0):
        raise NotLimitCycleError(
            f"a period of T = {T:.5g} s holds no sample somewhere in the record"
        )
    peaks = np.maximum(
        np.maximum.reduceat(y, starts, axis=1), -np.minimum.reduceat(y, starts, axis=1)
    )  # (n, K) max |y| per period
    energy = _window_energy(t, y, bounds)  # (n, K), V^2 s
    rms = np.sqrt(np.maximum(energy, 0.0) / T)
    zero = peaks[:, -1] == 0.0
    with np.errstate(invalid="ignore", divide="ignore"):
        dev = np.maximum(np.abs(peaks / peaks[:, -1:] - 1.0), np.abs(rms / rms[:, -1:] - 1.0))
    dev[zero] = np.where(np.all(peaks[zero] == 0.0, axis=1, keepdims=True), 0.0, np.inf)
    ok = dev <= rtol
    rev = ok[:, ::-1]
    m = np.where(np.all(rev, axis=1), K, np.argmin(rev, axis=1))
    steady = m >= min_periods
    in_run = np.arange(K)[None, :] >= (K - m)[:, None]
    peak = np.where(steady, np.max(np.where(in_run, peaks, -np.inf), axis=1), np.nan)
    power = None
    if R is not None:
        e_run = np.sum(np.where(in_run, energy, 0.0), axis=1)
        power = np.where(steady, e_run / (np.maximum(m, 1) * T * R), np.nan)
    return SteadyMetrics(
        period=T,
        peak=peak,
        mean_power=power,
        steady_periods=m,
        start=bounds[K - m],
        change=np.max(dev[:, K - min_periods :], axis=1),
        steady=steady,
        whole_periods=K,
        rtol=rtol,
        min_periods=min_periods,
    )


def steady_metrics(
    t, phi, R=None, *, period: float | None = None, rtol: float = 0.02, min_periods: int = 3
) -> SteadyMetrics:
    """Steady peak and mean power of one or many signals (no exception for unsteady rows).

    Parameters
    ----------
    t : (nt,) array, s
    phi : (nt,) or (n, nt) array, V
    R : float or (n,) array, Ohm, optional
        Load resistance for the mean power.
    period : float, s, optional
        LCO period; detected from ``phi`` (all rows together) with :func:`lco_period`
        when not given.
    rtol : float
        Relative tolerance on the period-to-period change of peak and RMS.
    min_periods : int
        Steady periods needed to call a signal a limit cycle.

    Returns
    -------
    SteadyMetrics

    Raises
    ------
    NotLimitCycleError
        When no period is found or the record is too short for ``min_periods``.
    """
    t, y = as_rows(t, phi, "phi")
    if not 0.0 < rtol < 1.0:
        raise ValueError(f"rtol: must lie in (0, 1), got {rtol!r}")
    if int(min_periods) != min_periods or min_periods < 1:
        raise ValueError(f"min_periods: must be an integer >= 1, got {min_periods!r}")
    Rv = None
    if R is not None:
        Rv = np.asarray(R, dtype=float)
        if Rv.ndim > 1 or (Rv.ndim == 1 and Rv.size != y.shape[0]):
            raise ValueError(f"R: expected a scalar or {y.shape[0]} values, got shape {Rv.shape}")
        if np.any(~(Rv > 0.0)) or np.any(np.isinf(Rv)):
            raise ValueError(f"R: must be positive and finite for a power, got {R!r}")
    T = lco_period(t, y) if period is None else as_positive(period, "period")
    return metrics_rows(t, y, Rv, T, float(rtol), int(min_periods))


def _single(t, phi, R, period, rtol, min_periods) -> SteadyMetrics:
    y = np.asarray(phi, dtype=float)
    if y.ndim != 1:
        raise ValueError(
            f"phi: expected one signal of shape (nt,), got {y.shape}; use steady_metrics for many"
        )
    sm = steady_metrics(t, y, R, period=period, rtol=rtol, min_periods=min_periods)
    if not sm.steady[0]:
        raise NotLimitCycleError(sm.reason(0))
    return sm


def steady_peak(
    t, phi, *, period: float | None = None, rtol: float = 0.02, min_periods: int = 3
) -> float:
    """Maximum steady ``|phi|`` of a limit cycle, transient dropped.

    Parameters
    ----------
    t : (nt,) array, s
    phi : (nt,) array, V
    period, rtol, min_periods
        See :func:`steady_metrics`.

    Returns
    -------
    float, V

    Raises
    ------
    NotLimitCycleError
        With the reason, when the signal has not reached a limit cycle.
    """
    return float(_single(t, phi, None, period, rtol, min_periods).peak[0])


def mean_power(
    t, phi, R, *, period: float | None = None, rtol: float = 0.02, min_periods: int = 3
) -> float:
    """Mean power ``phi**2 / R`` over the whole steady periods of a limit cycle, W.

    Parameters
    ----------
    t : (nt,) array, s
    phi : (nt,) array, V
    R : float, Ohm
    period, rtol, min_periods
        See :func:`steady_metrics`.

    Raises
    ------
    NotLimitCycleError
        With the reason, when the signal has not reached a limit cycle.
    """
    R = as_positive(R, "R")
    return float(_single(t, phi, R, period, rtol, min_periods).mean_power[0])
