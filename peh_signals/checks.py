"""Argument checks of sampled signals, shared by every package that reads them.

Every check raises :class:`ValueError` whose message names the argument, the value
(or its shape) and the rule it breaks, so that a caller can fix the call from the
message alone.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["as_positive", "as_rows", "as_stations", "as_times", "is_uniform"]


def as_stations(x, name: str = "x", what: str = "stations") -> np.ndarray:
    """Station coordinates (or sample times, ``what``) as a float array: 1-D, finite,
    strictly increasing, >= 2 values."""
    arr = np.asarray(x, dtype=float)
    if arr.ndim != 1 or arr.size < 2:
        raise ValueError(
            f"{name}: expected a 1-D array of at least 2 {what}, got shape {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        bad = int(np.flatnonzero(~np.isfinite(arr))[0])
        raise ValueError(f"{name}: entry {bad} is {arr[bad]}; {what} must be finite")
    steps = np.diff(arr)
    if np.any(steps <= 0.0):
        bad = int(np.flatnonzero(steps <= 0.0)[0])
        raise ValueError(
            f"{name}: {what} must increase strictly, but {name}[{bad}]={arr[bad]!r} "
            f">= {name}[{bad + 1}]={arr[bad + 1]!r}"
        )
    return arr


def as_times(t, nt: int | None = None, name: str = "t") -> np.ndarray:
    """Sample times: 1-D, finite, strictly increasing, length ``nt`` when given."""
    arr = as_stations(t, name=name, what="sample times")
    if nt is not None and arr.size != nt:
        raise ValueError(
            f"{name}: has {arr.size} samples but the signal has {nt} time samples "
            "along its last axis"
        )
    return arr


def as_positive(value, name: str, allow_inf: bool = False) -> float:
    """A positive finite scalar (or +inf when ``allow_inf``)."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a number, got {value!r}") from None
    if math.isnan(v) or v <= 0.0 or (math.isinf(v) and not allow_inf):
        rule = "positive" + (" (inf allowed)" if allow_inf else " and finite")
        raise ValueError(f"{name}: must be {rule}, got {v!r}")
    return v


def is_uniform(t: np.ndarray, rtol: float = 1e-9) -> bool:
    """True when the steps of ``t`` are equal to within ``rtol`` of the mean step."""
    steps = np.diff(t)
    mean = (t[-1] - t[0]) / (t.size - 1)
    return bool(np.max(np.abs(steps - mean)) <= rtol * mean)


def as_rows(t, signal, name: str) -> tuple[np.ndarray, np.ndarray]:
    """Times (nt,) and finite signals as rows (n, nt), from (nt,) or (n, nt)."""
    y = np.asarray(signal, dtype=float)
    y2 = y[None, :] if y.ndim == 1 else y
    if y2.ndim != 2:
        raise ValueError(f"{name}: expected shape (nt,) or (n, nt), got {y.shape}")
    t = as_times(t, y2.shape[1])
    if not np.all(np.isfinite(y2)):
        r, k = np.argwhere(~np.isfinite(y2))[0]
        raise ValueError(f"{name}: value at row {r}, time sample {k} is {y2[r, k]}")
    return t, y2
