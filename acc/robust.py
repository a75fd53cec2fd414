"""One design for every condition: the electrode range and load whose one-way power is
best in the worst condition (or on average over them), from each condition's rotation
field, and what each condition loses against its own best design on the same grid.

The search is exhaustive on a grid: every pair of ``stations`` equally spaced stations,
every load of ``loads``. A condition whose field holds no limit cycle serves no design
(it is left out of both goals); a range whose voltage does not settle in a condition that
is on its limit cycle counts as 0 W there.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from peh_signals import NotLimitCycleError, lco_period, steady_metrics

from .params import CircuitConstants
from .record import PsiRecord
from .voltage import voltages

__all__ = ["LOADS", "robust_design"]

#: loads of the search, Ohm
LOADS = np.logspace(1, 8, 29)


def _powers(records: Mapping[str, PsiRecord], ranges, R) -> np.ndarray:
    """(conditions, candidates) steady mean power, NaN where not steady."""
    power = np.full((len(records), len(ranges)), np.nan)
    for k, rec in enumerate(records.values()):
        try:
            T = lco_period(rec.t, rec.Q)
            circuit = CircuitConstants(rec.theta, rec.c, R)
            phi = voltages(rec.t, rec.x, rec.Q, ranges, circuit, period=T)
            m = steady_metrics(rec.t, phi, R, period=T)
        except NotLimitCycleError:
            continue
        power[k] = np.where(m.steady, m.mean_power, np.nan)
    return power


def robust_design(records: Mapping[str, PsiRecord], stations: int = 30, loads=LOADS) -> list[dict]:
    """Rows (goal, x1_m, x2_m, R_Ohm, condition, power_W, own_best_W, loss_percent) for
    the goals ``worst_case`` and ``mean``, one row per condition and goal; [] for no
    record. The records share their stations (one beam)."""
    if not records:
        return []
    x = next(iter(records.values())).x
    grid = np.linspace(x[0], x[-1], stations)
    i, j = np.triu_indices(stations, k=1)
    pairs = np.column_stack([grid[i], grid[j]])
    loads = np.asarray(loads, dtype=float)
    ranges = np.repeat(pairs, loads.size, axis=0)
    R = np.tile(loads, len(pairs))
    power = _powers(records, ranges, R)
    served = ~np.all(np.isnan(power), axis=1)  # conditions with a limit cycle
    if not served.any():
        return []
    # a range whose voltage does not settle in a condition on its limit cycle harvests
    # (next to) nothing there: 0 W, not a gap that the worst case would skip
    p = np.nan_to_num(power[served], nan=0.0)
    names = [c for c, keep in zip(records, served, strict=True) if keep]
    own_best = p.max(axis=1)
    rows = []
    for goal, score in (("worst_case", p.min(axis=0)), ("mean", p.mean(axis=0))):
        b = int(np.argmax(score))
        for k, cond in enumerate(names):
            rows.append({
                "goal": goal, "x1_m": float(ranges[b, 0]), "x2_m": float(ranges[b, 1]),
                "R_Ohm": float(R[b]), "condition": cond, "power_W": float(p[k, b]),
                "own_best_W": float(own_best[k]),
                "loss_percent": 100.0 * (1.0 - p[k, b] / own_best[k]),
            })  # fmt: skip
    return rows
