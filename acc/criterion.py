"""The averaged curvature criterion (paper section 3.2, Algorithms 1 and 2, section 5).

The averaged curvature of an electrode on ``[x1, x2]`` is

    alpha(x1, x2) = max_t |Q(x2, t) - Q(x1, t)| / (x2 - x1)        (1/m)

with ``Q = psi(x, t)`` the cross-section rotation (rad) in the paper's layout
``[nx, nt]``. ACC chooses the range with the largest alpha.
"""

from __future__ import annotations

import numpy as np

from ._checks import as_field, as_positive, as_range, as_ranges, as_stations
from .stations import delta_rows, rows_at, station_offsets

__all__ = [
    "averaged_curvature",
    "averaged_curvatures",
    "algorithm1",
    "algorithm2",
    "free_optimum",
    "tip_profile",
    "length_profile",
]


def _inputs(x, Q) -> tuple[np.ndarray, np.ndarray]:
    x = as_stations(x)
    return x, as_field(Q, x.size)


def averaged_curvatures(x, Q, ranges) -> np.ndarray:
    """Averaged curvature of several ranges.

    Parameters
    ----------
    x : (nx,) array, m
        Station coordinates, strictly increasing.
    Q : (nx, nt) array, rad
        Rotation field.
    ranges : (nr, 2) array, m
        Electrode ends ``[x1, x2]``; ends between stations are interpolated linearly.

    Returns
    -------
    (nr,) array, 1/m
    """
    x, Q = _inputs(x, Q)
    r = as_ranges(x, ranges)
    dq = delta_rows(x, Q, r)
    return np.max(np.abs(dq), axis=1) / (r[:, 1] - r[:, 0])


def averaged_curvature(x, Q, x1, x2) -> float:
    """``max_t |Q(x2, t) - Q(x1, t)| / (x2 - x1)``, 1/m.

    Parameters
    ----------
    x : (nx,) array, m
    Q : (nx, nt) array, rad
    x1, x2 : float, m
        Electrode ends, ``x[0] <= x1 < x2 <= x[-1]``; linear between stations.
    """
    x = as_stations(x)
    x1, x2 = as_range(x, x1, x2, name="[x1, x2]")
    return float(averaged_curvatures(x, Q, [[x1, x2]])[0])


def tip_profile(x, Q, x2) -> tuple[np.ndarray, np.ndarray]:
    """Averaged curvature of ``[x_i, x2]`` for every station ``x_i < x2``.

    Returns
    -------
    x1 : (m,) array, m
        The candidate stations.
    alpha : (m,) array, 1/m
    """
    x, Q = _inputs(x, Q)
    x2 = float(x2)
    if not (x[0] < x2 <= x[-1]):
        raise ValueError(
            f"x2: must satisfy x[0] < x2 <= x[-1] = [{x[0]:.6g}, {x[-1]:.6g}], got {x2!r}"
        )
    cand = np.flatnonzero(x < x2)
    q2 = rows_at(x, Q, [x2])[0]
    alpha = np.max(np.abs(q2[None, :] - Q[cand]), axis=1) / (x2 - x[cand])
    return x[cand], alpha


def algorithm1(x, Q, x2) -> float:
    """Paper Algorithm 1: the x1 that maximises the averaged curvature of ``[x1, x2]``.

    Parameters
    ----------
    x : (nx,) array, m
        Stations (paper: 0.120, 0.121, ..., 0.700; 581 values).
    Q : (nx, nt) array, rad
        Rotation field, one row per station.
    x2 : float, m
        Fixed end (paper: the free tip, 0.7 m). Between stations it is interpolated.

    Returns
    -------
    float
        The station x1 < x2 with the largest ``max_t |Q(x2,t) - Q(x1,t)| / (x2 - x1)``
        (the first one in station order on a tie).
    """
    x1, alpha = tip_profile(x, Q, x2)
    return float(x1[int(np.argmax(alpha))])


def _offset_for_length(x: np.ndarray, length: float) -> tuple[np.ndarray, np.ndarray]:
    """Station pairs ``(i, j)`` with ``x[j] - x[i] == length`` (to 1e-6 of the finest spacing)."""
    tol = 1e-6 * float(np.min(np.diff(x)))
    i = np.arange(x.size)
    j = np.searchsorted(x, x + length - tol, side="left")
    ok = j < x.size
    i, j = i[ok], j[ok]
    hit = np.abs(x[j] - x[i] - length) <= tol
    return i[hit], j[hit]


def length_profile(x, Q, length) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Averaged curvature of every station pair exactly ``length`` apart.

    Returns
    -------
    x1, x2 : (m,) arrays, m
    alpha : (m,) array, 1/m
    """
    x, Q = _inputs(x, Q)
    length = as_positive(length, "length")
    i, j = _offset_for_length(x, length)
    if i.size == 0:
        raise ValueError(
            f"length: no two stations are {length!r} m apart (stations span "
            f"[{x[0]:.6g}, {x[-1]:.6g}] m with spacing {np.min(np.diff(x)):.6g}.."
            f"{np.max(np.diff(x)):.6g} m); both ends must be stations"
        )
    alpha = np.max(np.abs(Q[j] - Q[i]), axis=1) / (x[j] - x[i])
    return x[i], x[j], alpha


def algorithm2(x, Q, length) -> tuple[float, float]:
    """Paper Algorithm 2: the fixed-length range with the largest averaged curvature.

    Parameters
    ----------
    x : (nx,) array, m
    Q : (nx, nt) array, rad
    length : float, m
        Electrode length (paper: 0.1 m). Both ends are stations, so some pair of
        stations must be ``length`` apart.

    Returns
    -------
    (x1, x2) : tuple of float, m
    """
    x1, x2, alpha = length_profile(x, Q, length)
    k = int(np.argmax(alpha))
    return float(x1[k]), float(x2[k])


def free_optimum(x, Q, min_length) -> tuple[float, float]:
    """ACC with both ends free: the station pair of largest averaged curvature.

    Without a lower bound on the length the criterion drifts to a zero-length
    electrode at the point of largest curvature (paper section 5), so pairs shorter
    than ``min_length`` are excluded.

    Parameters
    ----------
    x : (nx,) array, m
    Q : (nx, nt) array, rad
    min_length : float, m
        Smallest admissible ``x2 - x1`` (>= 0).

    Returns
    -------
    (x1, x2) : tuple of float, m
    """
    x, Q = _inputs(x, Q)
    min_length = float(min_length)
    span = x[-1] - x[0]
    if not (0.0 <= min_length <= span):
        raise ValueError(
            f"min_length: must lie in [0, {span:.6g}] m (the station span), got {min_length!r}"
        )
    best, best_pair = -1.0, None
    for d in station_offsets(x.size):
        lengths = x[d:] - x[:-d]
        ok = lengths >= min_length * (1.0 - 1e-12)
        if not np.any(ok):
            continue
        alpha = np.max(np.abs(Q[d:][ok] - Q[:-d][ok]), axis=1) / lengths[ok]
        k = int(np.argmax(alpha))
        if alpha[k] > best:
            i = int(np.flatnonzero(ok)[k])
            best, best_pair = float(alpha[k]), (float(x[i]), float(x[i + d]))
    if best_pair is None:  # pragma: no cover - min_length <= span guarantees one pair
        raise ValueError(f"min_length: no station pair is at least {min_length!r} m long")
    return best_pair
