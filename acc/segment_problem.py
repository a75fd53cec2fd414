"""What every search for the best segmented electrode is given (:mod:`acc.segments`,
:mod:`acc.wired_proof`, :mod:`acc.designs`): one condition's limit cycle on its stations,
the circuit constants, and the segments allowed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .one_way_field import OneWayField

__all__ = ["SegmentProblem", "gap_stations"]


# eq=False: x is an array, and two problems are the same only when they are one object
@dataclass(frozen=True, eq=False)
class SegmentProblem(OneWayField):
    """The best design of at most ``N`` segments, at least ``gap`` steps apart, sought: a
    :class:`acc.one_way_field.OneWayField` (so one range's power and best load too) with
    the segments allowed.

    Attributes
    ----------
    spec : LimitCycleSpectrum
        The limit cycle's rotation harmonics at the stations (rad), and its frequency.
    x : (n,) float array, m
        The stations: the segments' possible ends.
    c : float, F/m
        The piezoelectric layer's capacitance per electrode length.
    theta : float, N m/V
        The coupling of a segment's rotation difference to its charge.
    N : int
        The most segments, at least 1.
    gap : int
        The least station steps between neighbouring segments, at least 1
        (:func:`gap_stations` turns a distance into them).
    """

    N: int
    gap: int

    def __post_init__(self):
        if int(self.N) != self.N or self.N < 1:
            raise ValueError(f"N: must be a positive integer, got {self.N!r}")
        if int(self.gap) != self.gap or self.gap < 1:
            raise ValueError(f"gap: must be a positive number of station steps, got {self.gap!r}")
        # frozen: the normal forms are set past the dataclass's guard
        object.__setattr__(self, "x", np.asarray(self.x, dtype=float))
        object.__setattr__(self, "N", int(self.N))
        object.__setattr__(self, "gap", int(self.gap))


def gap_stations(x: np.ndarray, min_gap: float) -> int:
    """Fewest station steps that span ``min_gap`` (equally spaced stations)."""
    if min_gap < 0:
        raise ValueError(f"min_gap: must be >= 0 m, got {min_gap!r}")
    h = float(np.median(np.diff(x)))
    return max(1, int(np.ceil(min_gap / h - 1e-9)))
