"""A convergence study's errors: each run of a mesh-level, step or lever study against
the best value available, from rows of numbers (one dict a run).

A row has its ``condition`` (its name), ``branch``, ``kind`` (``level``, ``control``,
``step``, ``warm`` or ``lever``), ``level`` (one of :data:`LEVELS`), for a warm start
``warm_start_from`` (the name of its source) and the quantities of :data:`QUANTITIES`.
The study's run names, the quantities' labels and its tables in words are
``workflow/scripts/accuracy_text.py``'s.

Errors, per branch: a mesh level against the finest level run, or against a Richardson
extrapolation when the three finest levels converge monotonically with an observed
order in [1, 4] (the reference says which, with the order); a step or lever against the
control of its source (what the continuation alone moves), else the run it was changed
from; every run also against the finest level run, and its ACC ranges' shift from the
finest level's.
"""

from __future__ import annotations

import math

__all__ = [
    "LEVELS",
    "RATIO",
    "QUANTITIES",
    "observed_order",
    "richardson",
    "references",
    "with_errors",
    "merged",
    "level_rule",
    "order_band",
    "two_level_estimates",
]

#: mesh levels in order; each has twice the cells of the one before (sqrt 2 a direction)
LEVELS = ("coarse", "medium", "fine", "finer", "finest")
RATIO = math.sqrt(2.0)
QUANTITIES = ("frequency_hz", "tip_amplitude_m", "voltage_peak_V", "tip_acc_V", "length_acc_V")
#: the voltages the level rule judges, and the studies whose ACC ranges it compares
RULE_VOLTAGES = ("voltage_peak_V", "tip_acc_V", "length_acc_V")
RULE_STUDIES = ("tip", "length")


def observed_order(values: list[float]) -> float | None:
    """The observed order of three levels refined by RATIO, coarsest first, when their
    differences keep one sign (negative: the differences grow); else None."""
    q1, q2, q3 = values
    if q2 == q3 or q1 == q2:
        return None
    ratio = (q1 - q2) / (q2 - q3)
    return math.log(ratio) / math.log(RATIO) if ratio > 0 else None


def richardson(values: list[float]) -> tuple[float, float] | None:
    """(extrapolated value, observed order) of three levels refined by RATIO, when they
    converge monotonically with an order in [1, 4]; else None. Below first order the
    levels are not in the asymptotic range of a second-order discretisation, and the
    extrapolation (a correction of 1 / (RATIO**p - 1), 4.4 times the last difference at
    p = 0.5) says more about the order than about the limit."""
    order = observed_order(values)
    if order is None or not 1.0 <= order <= 4.0:
        return None
    q2, q3 = values[1:]
    return q3 + (q3 - q2) / (RATIO**order - 1.0), order


def references(rows: list[dict]) -> dict:
    """Per branch and quantity: the value the mesh levels are judged against, and how."""
    out = {}
    for branch in sorted({r["branch"] for r in rows}):
        levels = sorted((r for r in rows if r["branch"] == branch and r["kind"] == "level"),
                        key=lambda r: LEVELS.index(r["level"]))  # fmt: skip
        for q in QUANTITIES:
            have = [r for r in levels if r.get(q) is not None]
            if not have:
                continue
            ref = {"value": have[-1][q], "run": have[-1]["condition"],
                   "how": f"finest level run ({have[-1]['level']})"}  # fmt: skip
            if len(have) >= 3:
                three = [r[q] for r in have[-3:]]
                got = richardson(three)
                if got is not None:
                    ref = {"value": got[0], "order": got[1],
                           "how": f"Richardson from {', '.join(r['level'] for r in have[-3:])}"
                                  f" (observed order {got[1]:.2f})"}  # fmt: skip
            if len(have) >= 4:
                # is the order steady? the same from the three levels before
                coarser = have[-4:-1]
                ref["order_coarser"] = observed_order([r[q] for r in coarser])
                ref["coarser_levels"] = [r["level"] for r in coarser]
            out[(branch, q)] = ref
    return out


def with_errors(rows: list[dict]) -> tuple[list[dict], dict]:
    """Each run's errors, added to its row in place.

    A run finds what it is compared with by name: a warm-started level, the level run
    ``<branch>_<level>``; a step or lever, the control of its source
    (``<warm_start_from>_cont``), else its source, else ``<branch>_coarse``.

    Returns
    -------
    rows : list of dict
        ``rows`` with ``<quantity>_error_percent`` (against the reference, %),
        ``<quantity>_change_percent`` (against ``compared_with``, %),
        ``<quantity>_vs_finest_percent`` (%) and ``<study>_acc_shift_mm`` (mm).
    references : dict
        :func:`references`' values by ``"branch:quantity"``.
    """
    refs = references(rows)
    by_name = {r["condition"]: r for r in rows}
    finest_of = {}  # per branch: its finest level run
    for x in rows:
        if x["kind"] == "level":
            f = finest_of.get(x["branch"])
            if f is None or LEVELS.index(x["level"]) > LEVELS.index(f["level"]):
                finest_of[x["branch"]] = x
    for r in rows:
        base = None
        if r["kind"] == "warm":  # against the same level from rest
            base = by_name.get(f"{r['branch']}_{r['level']}")
            r["compared_with"] = base["condition"] if base else None
        elif r["kind"] not in ("level", "control"):
            # a warm-started run against the same warm start with nothing changed (the
            # control: what the continuation alone moves), else against its source
            src = r.get("warm_start_from")
            control = by_name.get(f"{src}_cont") if src and src != "rest" else None
            base = control or by_name.get(src) or by_name.get(f"{r['branch']}_coarse")
            r["compared_with"] = base["condition"] if base else None
        for q in QUANTITIES:
            if r.get(q) is None:
                continue
            ref = refs.get((r["branch"], q))
            if ref is not None and ref.get("run") != r["condition"]:  # not its own reference
                r[f"{q}_error_percent"] = 100.0 * (r[q] / ref["value"] - 1.0)
            if base is not None and base.get(q) is not None:
                r[f"{q}_change_percent"] = 100.0 * (r[q] / base[q] - 1.0)
        finest = finest_of.get(r["branch"])
        if finest is not None and finest is not r:  # beside the reference: the finest run
            for q in QUANTITIES:
                if r.get(q) is not None and finest.get(q):
                    r[f"{q}_vs_finest_percent"] = 100.0 * (r[q] / finest[q] - 1.0)
        for study in RULE_STUDIES:
            if finest is not None and f"{study}_acc_x1_m" in r and f"{study}_acc_x1_m" in finest:
                shift = max(abs(r[f"{study}_acc_x1_m"] - finest[f"{study}_acc_x1_m"]),
                            abs(r[f"{study}_acc_x2_m"] - finest[f"{study}_acc_x2_m"]))  # fmt: skip
                r[f"{study}_acc_shift_mm"] = 1000.0 * shift
    return rows, {f"{b}:{q}": v for (b, q), v in refs.items()}


#: keys :func:`with_errors` derives from the rows (computed anew for every table)
DERIVED = ("_error_percent", "_change_percent", "_vs_finest_percent", "_shift_mm")


def merged(runs: list[dict], earlier: list[dict], key: str = "condition") -> list[dict]:
    """The rows measured now and those of an earlier record that were not run again,
    sorted by ``key``: a study that reruns some runs keeps the others' measurements.
    The earlier rows lose their derived errors (:data:`DERIVED`, ``compared_with``):
    :func:`with_errors` computes them anew over the union."""
    names = {r[key] for r in runs}
    kept = [{k: v for k, v in r.items() if not k.endswith(DERIVED) and k != "compared_with"}
            for r in earlier if r[key] not in names]  # fmt: skip
    return sorted([*runs, *kept], key=lambda r: str(r[key]))


def level_rule(rows: list[dict], range_mm: float = 5.0, voltage_percent: float = 3.0):
    """The default level by the accuracy study's rule: the cheapest mesh level whose ACC
    ranges equal the finest level's within ``range_mm`` (mm) in every study and branch,
    and whose voltages are within ``voltage_percent`` (%) of the reference (the finest
    level or the Richardson value) in every branch.

    Parameters
    ----------
    rows : list of dict
        :func:`with_errors`' output.
    range_mm : float
        The largest shift of an ACC range's ends from the finest level's (mm).
    voltage_percent : float
        The largest error of a voltage against its reference (%).

    Returns
    -------
    chosen : str or None
        The level's name, or None when no level run meets the rule.
    verdicts : list of dict
        Per level (coarsest first, only levels run on every branch): ``level``,
        ``meets``, ``worst_voltage_error_percent``, ``worst_range_shift_mm``,
        ``unmeasured`` (below) and ``breaches``, one record a breach of the rule:
        ``condition``, ``quantity`` (one of :data:`RULE_VOLTAGES`) and ``error_percent``
        for a voltage; ``condition``, ``study`` and ``shift_mm`` for an ACC range.

    A level that is its own reference (the finest run where the three finest levels
    have no clean order) has no error: its voltage is ``unmeasured`` (``condition``,
    ``quantity``), and a level with an unmeasured voltage does not meet the rule (it
    would by construction).
    """
    branches = sorted({r["branch"] for r in rows})
    by = {(r["branch"], r["level"]): r for r in rows if r["kind"] == "level"}
    verdicts, chosen = [], None
    for level in LEVELS:
        runs = [by.get((b, level)) for b in branches]
        if not runs or any(r is None for r in runs):
            continue
        breaches, unmeasured, worst_v, worst_mm = [], [], 0.0, 0.0
        for r in runs:
            for q in RULE_VOLTAGES:
                e = r.get(f"{q}_error_percent")
                if e is None:
                    if r.get(q) is not None:  # its own reference: no error to judge
                        unmeasured.append({"condition": r["condition"], "quantity": q})
                    continue
                worst_v = max(worst_v, abs(e))
                # the same allowance as the range's: an error of exactly the tolerance,
                # computed from the voltages (3.0000000000000027), meets it
                if abs(e) > voltage_percent + 1e-9:
                    breaches.append({"condition": r["condition"], "quantity": q,
                                     "error_percent": e})  # fmt: skip
            for study in RULE_STUDIES:
                mm = r.get(f"{study}_acc_shift_mm")
                if mm is None:
                    continue
                worst_mm = max(worst_mm, mm)
                if mm > range_mm + 1e-9:
                    breaches.append({"condition": r["condition"], "study": study,
                                     "shift_mm": mm})  # fmt: skip
        meets = not breaches and not unmeasured
        verdicts.append({"level": level, "meets": meets, "breaches": breaches,
                         "unmeasured": unmeasured, "worst_voltage_error_percent": worst_v,
                         "worst_range_shift_mm": worst_mm})  # fmt: skip
        if meets and chosen is None:
            chosen = level
    return chosen, verdicts


def order_band(rows: list[dict], quantities=RULE_VOLTAGES + ("tip_amplitude_m",)) -> tuple:
    """The least and largest observed order of three levels over every branch and
    ``quantities`` where the order is clean (in [0.5, 4]): ``(p_lo, p_hi)`` or None.
    Below 0.5 a difference is as much noise as trend."""
    orders = []
    for branch in sorted({r["branch"] for r in rows}):
        levels = sorted((r for r in rows if r["branch"] == branch and r["kind"] == "level"),
                        key=lambda r: LEVELS.index(r["level"]))  # fmt: skip
        for q in quantities:
            have = [r[q] for r in levels if r.get(q) is not None]
            if len(have) >= 3:
                p = observed_order(have[-3:])
                if p is not None and 0.5 <= p <= 4.0:
                    orders.append(p)
    return (min(orders), max(orders)) if orders else None


def two_level_estimates(rows, refs, band, levels=("coarse", "medium"), quantities=RULE_VOLTAGES):
    """Richardson from two levels refined by RATIO, at an order only known to lie in
    ``band`` (from a study of three levels, :func:`order_band`): per branch and quantity
    the estimate at the band's middle, its band (the estimates at the band's ends; the
    estimate is convex in the order, so ``band_percent`` is the larger side), and its
    error against ``refs`` (:func:`with_errors`' references, ``"branch:quantity"``).

    A level of its own, as cheap as its two levels: a study that runs both on every
    condition reports the estimate with its band."""
    p_lo, p_hi = band
    by = {(r["branch"], r["level"]): r for r in rows if r["kind"] == "level"}
    out = []
    for branch in sorted({r["branch"] for r in rows}):
        pair = [by.get((branch, lv)) for lv in levels]
        if any(r is None for r in pair):
            continue
        for q in quantities:
            a, b = (r.get(q) for r in pair)
            ref = refs.get(f"{branch}:{q}")
            if a is None or b is None or ref is None:
                continue
            # monotone in the order: the band's ends give its extremes
            lo, hi = sorted(b + (b - a) / (RATIO**p - 1.0) for p in (p_lo, p_hi))
            mid = b + (b - a) / (RATIO ** (0.5 * (p_lo + p_hi)) - 1.0)
            out.append({
                "branch": branch, "quantity": q, "levels": list(levels), "estimate": mid,
                "band": [lo, hi], "band_percent": 100.0 * max(mid - lo, hi - mid) / mid,
                "reference": ref["value"], "reference_how": ref["how"],
                "error_percent": 100.0 * (mid / ref["value"] - 1.0),
                "finer_level_error_percent": 100.0 * (b / ref["value"] - 1.0),
            })  # fmt: skip
    return out
