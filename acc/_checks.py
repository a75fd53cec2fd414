"""Argument checks shared by the acc modules.

Every check raises :class:`ValueError` whose message names the argument, the value
(or its shape) and the rule it breaks, so that a caller can fix the call from the
message alone.
"""

from __future__ import annotations

import numpy as np

from peh_signals.checks import as_positive, as_rows, as_stations, as_times, is_uniform

__all__ = [
    "as_rows",
    "as_field",
    "as_positive",
    "as_range",
    "as_ranges",
    "as_stations",
    "as_times",
    "is_uniform",
]


def as_field(Q, nx: int, name: str = "Q") -> np.ndarray:
    """Rotation field in the paper's layout ``[nx, nt]``, finite, at least 2 time samples."""
    arr = np.asarray(Q, dtype=float)
    if arr.ndim != 2:
        raise ValueError(f"{name}: expected a 2-D array [nx, nt], got shape {arr.shape}")
    if arr.shape[0] != nx:
        hint = ""
        if arr.shape[1] == nx:
            hint = " (it looks transposed: a beam_solver psi is [nt, ns], pass psi.T)"
        raise ValueError(
            f"{name}: expected one row per station ({nx} rows, layout [nx, nt]), "
            f"got shape {arr.shape}{hint}"
        )
    if arr.shape[1] < 2:
        raise ValueError(f"{name}: needs at least 2 time samples, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        i, k = np.argwhere(~np.isfinite(arr))[0]
        raise ValueError(f"{name}: value at station {i}, time sample {k} is {arr[i, k]}")
    return arr


def as_range(x: np.ndarray, x1, x2, name: str = "range") -> tuple[float, float]:
    """Electrode ends ``x1 < x2`` inside the station span ``[x[0], x[-1]]``."""
    r = as_ranges(x, [[x1, x2]], name=name)
    return float(r[0, 0]), float(r[0, 1])


def as_ranges(x: np.ndarray, ranges, name: str = "ranges") -> np.ndarray:
    """Electrode ranges as ``[nranges, 2]``: finite, ``x1 < x2``, inside the stations.

    Ends within 1e-9 of the station span (relative to its length) are clipped onto it,
    so that ranges computed as ``x2 - coverage * length`` are accepted.
    """
    arr = np.asarray(ranges, dtype=float)
    if arr.ndim == 1 and arr.size == 2:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] == 0:
        raise ValueError(f"{name}: expected pairs [[x1, x2], ...] of shape (n, 2), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        k = int(np.flatnonzero(~np.all(np.isfinite(arr), axis=1))[0])
        raise ValueError(f"{name}[{k}]: ends must be finite, got {arr[k].tolist()}")
    lo, hi = float(x[0]), float(x[-1])
    tol = 1e-9 * (hi - lo)
    outside = (arr < lo - tol) | (arr > hi + tol)
    if np.any(outside):
        k = int(np.flatnonzero(np.any(outside, axis=1))[0])
        raise ValueError(
            f"{name}[{k}]: [{arr[k, 0]:.6g}, {arr[k, 1]:.6g}] m lies outside the stations "
            f"[{lo:.6g}, {hi:.6g}] m"
        )
    arr = np.clip(arr, lo, hi)
    bad = arr[:, 1] <= arr[:, 0]
    if np.any(bad):
        k = int(np.flatnonzero(bad)[0])
        raise ValueError(f"{name}[{k}]: needs x1 < x2, got x1={arr[k, 0]:.9g}, x2={arr[k, 1]:.9g}")
    return arr
