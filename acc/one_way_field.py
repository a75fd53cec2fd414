"""A condition's one-way circuit on its limit cycle: the rotation field's spectrum at the
stations with the circuit's constants, and what one range harvests from it at a load.
The two-way search starts from it; :class:`acc.segment_problem.SegmentProblem` is one
with a number of segments and their least gap."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .periodic import LimitCycleSpectrum, limit_cycle_spectrum, mean_power, pair_power_matrix
from .periodic import best_load as periodic_best_load
from .two_way_power import in_phase_share

__all__ = ["OneWayField"]


# eq=False: x is an array, and two fields are the same only when they are one object
@dataclass(frozen=True, eq=False)
class OneWayField:
    """A condition's one-way circuit on its limit cycle: the spectrum of its rotation
    field at stations ``x`` (m), the circuit's capacitance per length ``c`` (F/m) and
    coupling ``theta`` (N m/V)."""

    spec: LimitCycleSpectrum
    x: np.ndarray
    c: float
    theta: float

    @classmethod
    def from_record(cls, rec) -> OneWayField:
        """From an :class:`acc.record.PsiRecord` with its circuit constants."""
        if rec.theta is None or rec.c is None:
            raise ValueError(f"{rec.path}: the record holds no circuit constants (theta, c)")
        return cls(limit_cycle_spectrum(rec.t, rec.x, rec.Q), rec.x, rec.c, rec.theta)

    def station(self, x: float) -> int:
        return int(np.argmin(np.abs(self.x - x)))

    def snap(self, x1: float, x2: float) -> tuple[float, float]:
        """The range's ends on the field's stations."""
        return float(self.x[self.station(x1)]), float(self.x[self.station(x2)])

    def capacitance(self, x1: float, x2: float) -> float:
        return self.c * (x2 - x1)

    def power(self, x1: float, x2: float, R) -> np.ndarray:
        """One-way mean power (W) of the range at loads ``R`` (Ohm)."""
        i, j = self.station(x1), self.station(x2)
        D = self.spec.difference(i, j)
        return mean_power(self.spec, D, self.c * (self.x[j] - self.x[i]), R, self.theta)

    def best_load(self, x1: float, x2: float) -> tuple[float, float]:
        """The range's one-way best load (Ohm) and its power (W)."""
        i, j = self.station(x1), self.station(x2)
        R, P = periodic_best_load(
            self.spec, self.spec.difference(i, j), self.c * (self.x[j] - self.x[i]), self.theta
        )
        return float(R), float(P)

    def share(self, x1: float, x2: float, R) -> np.ndarray:
        """The circuit's in-phase share at ``R`` (:func:`acc.two_way_power.in_phase_share`)."""
        return in_phase_share(R, self.capacitance(x1, x2), self.spec.omega)

    def short_list(self, count: int, separation: float) -> list[tuple[float, float, float, float]]:
        """The ``count`` ranges of largest one-way power at their own best load, each
        differing from every range before it by at least ``separation`` (m) at one end:
        ``[(x1, x2, R, P)]``, best first."""
        P, Rm = pair_power_matrix(self.spec, self.x, self.c, self.theta)
        i, j = np.triu_indices(self.x.size, 1)
        order = np.argsort(-P[i, j])
        picked: list[tuple[int, int]] = []
        for k in order:  # best first; most are near the first and skipped at once
            a, b = int(i[k]), int(j[k])
            if all(max(abs(self.x[a] - self.x[p]), abs(self.x[b] - self.x[q])) >= separation
                   for p, q in picked):  # fmt: skip
                picked.append((a, b))
                if len(picked) == count:
                    break
        return [(float(self.x[a]), float(self.x[b]), float(Rm[a, b]), float(P[a, b]))
                for a, b in picked]  # fmt: skip
