"""One design for every condition, exact on the station grid: the electrode range (and
load) whose one-way power or voltage is best in the worst condition, or on average over
the conditions, and what each condition loses against its own best.

Every pair of the records' stations is a candidate.

``power``
    The load is continuous: each condition's periodic power ``P_c(R)`` (exact,
    :mod:`acc.periodic`) is summed or minimised over the conditions on a logarithmic
    grid of ``R`` for every pair at once; a pair whose grid value, raised by the grid's
    proven bound (:func:`acc.periodic.log_grid_bound`), cannot reach the best is
    dropped, and the rest are refined by golden-section search in ``ln R``.
``voltage``
    The steady peak voltage at the records' load (the paper's 50 kOhm: the peak rises
    with ``R``, so it has no best load), from the time integration of every pair
    (:func:`acc.optimum.evaluate_pairs`, as the study's exact optimum).

A condition whose field holds no limit cycle serves no design (it is left out); a
range whose voltage does not settle in a condition that is on its limit cycle counts
as 0 there.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from peh_signals import NotLimitCycleError, lco_period

from .optimum import evaluate_pairs
from .params import CircuitConstants
from .periodic import (
    _G,
    _weights,
    golden_max,
    limit_cycle_spectrum,
    log_grid_bound,
    pair_power_matrix,
)
from .record import PsiRecord

__all__ = ["GOALS", "robust_design"]

GOALS = ("worst_case", "mean")
#: pairs a block of the power search (memory: about 100 MB a block for 12 conditions)
_BLOCK = 4000


def _spectra(records: Mapping[str, PsiRecord]):
    """Each condition's spectrum; those without a limit cycle are left out."""
    out = {}
    for name, rec in records.items():
        try:
            out[name] = limit_cycle_spectrum(rec.t, rec.x, rec.Q)
        except (NotLimitCycleError, ValueError):
            continue
    return out


def _aggregate(values: np.ndarray, goal: str) -> np.ndarray:
    """Over the conditions (axis 1)."""
    return values.min(axis=1) if goal == "worst_case" else values.mean(axis=1)


def _power_at(a, omega, C, theta, R):
    """``(pairs, conditions)`` power at loads ``R (pairs,)``: weights ``a (pairs, cond, K)``."""
    u = omega[None, :] * (R * C)[:, None]  # (pairs, cond)
    return 2.0 * theta**2 * omega[None, :] / C[:, None] * _G(a, u)


def _power_design(records, spectra, goal, grid: int = 64, xtol: float = 1e-7):
    rec0 = next(iter(records.values()))
    x, theta, c = rec0.x, rec0.theta, rec0.c
    names = list(spectra)
    omega = np.array([spectra[n].omega for n in names])
    K = spectra[names[0]].coefficients.shape[-1]
    i, j = np.triu_indices(x.size, 1)
    C = c * (x[j] - x[i])
    # every condition's best load lies in u_c = w_c R C in [1/K, 1]: one grid in ln(R C)
    s = np.linspace(
        math.log(1.0 / (K * omega.max())) - 0.1, math.log(1.0 / omega.min()) + 0.1, grid
    )
    h = s[1] - s[0]
    best_grid = np.empty(i.size)
    arg_grid = np.empty(i.size, dtype=int)
    for b0 in range(0, i.size, _BLOCK):
        sl = slice(b0, b0 + _BLOCK)
        a = _weights_block(spectra, names, i[sl], j[sl])
        vals = np.stack([_aggregate(_power_at(a, omega, C[sl], theta, np.exp(si) / C[sl]), goal)
                         for si in s], axis=1)  # fmt: skip
        arg_grid[sl] = np.argmax(vals, axis=1)
        best_grid[sl] = vals[np.arange(vals.shape[0]), arg_grid[sl]]
    # only pairs that the grid's bound lets reach the best grid value are refined
    keep = np.flatnonzero(best_grid * log_grid_bound(h) >= best_grid.max())
    a = _weights_block(spectra, names, i[keep], j[keep])
    Ck = C[keep]
    lo = s[np.maximum(arg_grid[keep] - 1, 0)]
    hi = s[np.minimum(arg_grid[keep] + 1, grid - 1)]

    def f(sv):
        return _aggregate(_power_at(a, omega, Ck, theta, np.exp(sv) / Ck), goal)

    sv = golden_max(f, lo, hi, h, xtol)
    score = f(sv)
    b = int(np.argmax(score))
    k = keep[b]
    R = float(math.exp(sv[b]) / C[k])
    per_cond = _power_at(a[b : b + 1], omega, C[k : k + 1], theta, np.array([R]))[0]
    return (
        (float(x[i[k]]), float(x[j[k]])),
        R,
        dict(zip(names, per_cond.tolist(), strict=True)),
        keep.size,
    )


def _weights_block(spectra, names, i, j):
    """``(pairs, conditions, K)`` weights ``k^2 mean_p |D_k|^2``."""
    return np.stack([_weights(spectra[n].difference(i, j)) for n in names], axis=1)


def _own_best_power(spectra, rec0):
    """Each condition's own best power over all pairs and loads."""
    return {n: float(np.max(pair_power_matrix(sp, rec0.x, rec0.c, rec0.theta)[0]))
            for n, sp in spectra.items()}  # fmt: skip


def _voltages(records, spectra):
    """``(pairs,)`` station indices and ``{condition: peak (pairs,)}`` at the records' R."""
    rec0 = next(iter(records.values()))
    i, j = np.triu_indices(rec0.x.size, 1)
    order = np.argsort(j - i, kind="stable")  # equal lengths share C_p: filtered together
    i, j = i[order], j[order]
    peaks = {}
    for n in spectra:
        rec = records[n]
        T = lco_period(rec.t, rec.Q)
        peak, _, settled = evaluate_pairs(
            rec.t, rec.x, rec.Q, i, j, CircuitConstants(rec.theta, rec.c, rec.R), period=T
        )
        peaks[n] = np.where(settled, peak, 0.0)
    return i, j, peaks


def robust_design(records: Mapping[str, PsiRecord], objectives=("power", "voltage")) -> list[dict]:
    """Rows (objective, goal, x1_m, x2_m, R_Ohm, condition, value, own_best, loss_percent,
    unit) for each objective and goal, one row per condition; [] for no record. The
    records share their stations and circuit constants (one beam)."""
    if not records:
        return []
    spectra = _spectra(records)
    if not spectra:
        return []
    rec0 = next(iter(records.values()))
    rows = []

    def emit(objective, goal, rng, R, values, own, unit):
        for cond, v in values.items():
            rows.append({
                "objective": objective, "goal": goal, "x1_m": rng[0], "x2_m": rng[1],
                "R_Ohm": R, "condition": cond, "value": v, "own_best": own[cond],
                "loss_percent": 100.0 * (1.0 - v / own[cond]), "unit": unit,
            })  # fmt: skip

    if "power" in objectives:
        own = _own_best_power(spectra, rec0)
        for goal in GOALS:
            rng, R, values, _ = _power_design(records, spectra, goal)
            emit("power", goal, rng, R, values, own, "W")
    if "voltage" in objectives:
        i, j, peaks = _voltages(records, spectra)
        table = np.stack([peaks[n] for n in spectra], axis=1)  # (pairs, conditions)
        own = {n: float(peaks[n].max()) for n in spectra}
        for goal in GOALS:
            b = int(np.argmax(_aggregate(table, goal)))
            values = {n: float(table[b, k]) for k, n in enumerate(spectra)}
            rng = (float(rec0.x[i[b]]), float(rec0.x[j[b]]))
            emit("voltage", goal, rng, float(rec0.R), values, own, "V")
    return rows
