"""Values of a station field at arbitrary axial positions, and station pairs.

A field ``Q`` is sampled at stations ``x`` (paper layout ``[nx, nt]``). Between two
stations it is taken as linear in x, so a position on a station returns that
station's row exactly.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

__all__ = ["rows_at", "delta_rows", "station_offsets", "row_chunks"]


def _weights(x: np.ndarray, xq: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Left station index and linear weight of the right station for each query point."""
    i = np.clip(np.searchsorted(x, xq, side="right") - 1, 0, x.size - 2)
    w = (xq - x[i]) / (x[i + 1] - x[i])
    return i, w


def rows_at(x: np.ndarray, Q: np.ndarray, xq) -> np.ndarray:
    """Field rows at positions ``xq``, linear between stations.

    Parameters
    ----------
    x : (nx,) array, m
        Station coordinates, strictly increasing.
    Q : (nx, nt) array
        Field at the stations.
    xq : (nq,) array, m
        Query positions inside ``[x[0], x[-1]]``.

    Returns
    -------
    (nq, nt) array
    """
    xq = np.atleast_1d(np.asarray(xq, dtype=float))
    i, w = _weights(x, xq)
    exact = w == 0.0
    out = Q[i] * (1.0 - w)[:, None] + Q[i + 1] * w[:, None]
    out[exact] = Q[i[exact]]
    return out


def delta_rows(x: np.ndarray, Q: np.ndarray, ranges: np.ndarray) -> np.ndarray:
    """``Q(x2, t) - Q(x1, t)`` for each range ``[x1, x2]``.

    Parameters
    ----------
    ranges : (nr, 2) array, m

    Returns
    -------
    (nr, nt) array
    """
    return rows_at(x, Q, ranges[:, 1]) - rows_at(x, Q, ranges[:, 0])


def station_offsets(nx: int) -> Iterator[int]:
    """Index offsets ``d = j - i`` of station pairs ``i < j``: 1, 2, ..., nx - 1.

    Station pairs are visited one offset at a time: all pairs of one offset are the
    slices ``Q[d:] - Q[:-d]``, so a loop over offsets is vectorised over pairs.
    """
    return iter(range(1, nx))


def row_chunks(nrows: int, row_bytes: int, max_bytes: int) -> Iterator[slice]:
    """Slices of at most ``max_bytes // row_bytes`` rows (at least one) covering ``nrows``."""
    step = max(1, int(max_bytes // max(1, row_bytes)))
    for start in range(0, nrows, step):
        yield slice(start, min(nrows, start + step))
