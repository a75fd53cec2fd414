"""The accuracy study's run names and words: what a condition's name says it is, the
quantities' labels, the runs' table and the level rule in words (markdown). The numbers
are :mod:`acc.convergence`'s; the report (``report_md.py``, beside this file) and the
benchmarks (``benchmarks.accuracy``, ``benchmarks.doc_numbers``) word them alike.

Runs are named ``<branch>_<rest>`` (the conditions of ``config/accuracy.yaml``):
``<branch>_<level>`` a mesh level at its own step, ``<branch>_<level>_dt2`` / ``_dth``
its step doubled / halved, ``<branch>_<level>_cont`` the level's limit cycle
warm-started with nothing changed (the control), ``<branch>_<level>_warm`` the level
warm-started from a coarser level, anything else a lever (one parameter changed).

What each run is judged against: :mod:`acc.convergence`.
"""

from __future__ import annotations

import math
import re

from acc.convergence import LEVELS, level_rule

__all__ = [
    "NAME",
    "LABELS",
    "run_kind",
    "table",
    "breach_text",
    "level_rule_text",
    "level_rules_text",
    "level_voltage_errors",
    "nearest_branch",
    "with_error",
]

#: a run's name: its branch (one letter, the flow speed's) and the rest
NAME = re.compile(r"^(?P<branch>[a-z])_(?P<rest>.+)$")
LABELS = {
    "frequency_hz": "frequency",
    "tip_amplitude_m": "tip amplitude",
    "voltage_peak_V": "full-coverage voltage",
    "tip_acc_V": "ACC-range voltage (tip study)",
    "length_acc_V": "ACC-range voltage (length study)",
}


def run_kind(rest: str) -> tuple[str, str | None]:
    """What a run is, from its name after the branch (``NAME``'s ``rest``).

    Returns
    -------
    tuple
        ("level", level) for a mesh level, ("control", level) for the level's limit
        cycle warm-started with nothing changed, ("step", level) for its step halved or
        doubled, ("warm", level) for the level warm-started from a coarser one's limit
        cycle (its bias against the level from rest), ("lever", None) for anything else.
    """
    if rest in LEVELS:
        return "level", rest
    if rest.endswith("_cont") and rest[: -len("_cont")] in LEVELS:
        return "control", rest[: -len("_cont")]
    base, _, tail = rest.rpartition("_")
    if base in LEVELS and tail in ("dt2", "dth"):
        return "step", base
    if base in LEVELS and tail == "warm":
        return "warm", base
    return "lever", None


def table(rows: list[dict]) -> str:
    """The runs' markdown table: answers, ACC ranges (m) and voltages (V), errors or
    changes (%), cost (core-seconds a simulated period) and mesh quality (degrees).
    ``rows``: :func:`acc.convergence.with_errors`' output."""
    head = ["run", "kind", "cells", "dt (s)", "f (Hz)", "tip amp. (m)", "V full", "tip ACC (m), V",
            "length ACC (m), V", "error f / tip / V full / V ACC (%)", "core-s / period",
            "unconverged", "worst non-orth."]  # fmt: skip
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]

    def pct(r, q):
        key = f"{q}_error_percent" if r["kind"] == "level" else f"{q}_change_percent"
        v = r.get(key)
        return ("ref" if r["kind"] == "level" else "-") if v is None else f"{v:+.2f}"

    def acc(r, s):
        if f"{s}_acc_x1_m" not in r:
            return "-"
        return f"[{r[f'{s}_acc_x1_m']:.3f}, {r[f'{s}_acc_x2_m']:.3f}], {r[f'{s}_acc_V']:.1f}"

    for r in rows:
        errs = " / ".join(pct(r, q) for q in ("frequency_hz", "tip_amplitude_m",
                                              "voltage_peak_V", "tip_acc_V"))  # fmt: skip
        cost = r.get("core_s_per_period")
        mesh = r.get("max_non_orthogonality")
        lines.append(
            f"| {r['condition']} | {r['kind']} | {r.get('cells')} | {r['dt_s']:.3g} | "
            f"{r['frequency_hz']:.3f} | {r['tip_amplitude_m']:.4f} | "
            f"{r.get('voltage_peak_V') or float('nan'):.2f} | {acc(r, 'tip')} | "
            f"{acc(r, 'length')} | {errs} | {'-' if cost is None else f'{cost:.0f}'} | "
            f"{r['unconverged_steps']} | {'-' if mesh is None else f'{mesh:.1f}'} |"
        )
    lines += ["", "Errors: a mesh level against its branch's reference (the finest level, or a "
              "Richardson value where named); a step or lever: the change against the run it "
              "was changed from."]  # fmt: skip
    return "\n".join(lines)


def breach_text(breach: dict) -> str:
    """One breach of the level rule (an entry of a verdict's ``breaches``,
    :func:`acc.convergence.level_rule`) in words: a voltage's error (%) or an ACC
    range's shift (mm)."""
    run = breach["condition"]
    if "quantity" in breach:
        return f"{run} {LABELS[breach['quantity']]} {breach['error_percent']:+.1f} %"
    return f"{run} {breach['study']} ACC range moved {breach['shift_mm']:.0f} mm"


def _unmeasured_text(unmeasured) -> str:
    """A verdict's runs that are their own reference, in words (empty when none)."""
    runs = sorted({u["condition"] for u in unmeasured or ()})
    if not runs:
        return ""
    said = "is its branch's reference" if len(runs) == 1 else "are their branches' references"
    return f", but {', '.join(runs)} {said} (no clean order from three levels): unmeasured"


def _cost_text(rows: list[dict], level: str) -> str:
    """A level's cost a simulated period over the coarse level's, on the branches that
    measured both (their mean ratio): `` (6.1x coarse's core-seconds a period)``, or
    empty."""
    cost = {(r["branch"], r.get("level")): r.get("core_s_per_period") for r in rows
            if r.get("kind") == "level"}  # fmt: skip
    ratios = [c / cost[(b, "coarse")] for (b, lvl), c in cost.items()
              if lvl == level and c and cost.get((b, "coarse"))]  # fmt: skip
    if level == "coarse" or not ratios:
        return ""
    return f" ({sum(ratios) / len(ratios):.0f}x coarse's core-seconds a period)"


def level_rule_text(rows: list[dict], range_mm: float = 5.0, voltage_percent: float = 3.0,
                    rule: str = "default-level"):  # fmt: skip
    """:func:`acc.convergence.level_rule` in one paragraph (the report's and the docs'
    words); ``range_mm`` (mm) and ``voltage_percent`` (%) are the rule's tolerances,
    ``rule`` its name (the default level's at 3 %, the precise level's at 1 %). Each
    level's cost a period beside it, against coarse's, where the rows measured it."""
    chosen, verdicts = level_rule(rows, range_mm, voltage_percent)
    head = (f"The {rule} rule (the ACC ranges within {range_mm:g} mm of the finest "
            f"level's in both studies, the voltages within {voltage_percent:g} % of the "
            "reference, on every branch): ")  # fmt: skip
    verdict = (f"`{chosen}` is the cheapest level that meets it" if chosen
               else "no level run meets it")  # fmt: skip
    per = "; ".join(
        f"{v['level']}{_cost_text(rows, v['level'])}: ACC ranges within "
        f"{v['worst_range_shift_mm']:.0f} mm, voltages up to "
        f"{v['worst_voltage_error_percent']:.1f} % off" + _unmeasured_text(v.get("unmeasured"))
        for v in verdicts
    )
    return head + verdict + (f" ({per})." if per else ".")


def level_rules_text(rows: list[dict]) -> list[str]:
    """The default level's rule (voltages within 3 %) and the precise level's (1 %), a
    paragraph each (:func:`level_rule_text`): the report's and the docs' pair."""
    return [level_rule_text(rows),
            level_rule_text(rows, voltage_percent=1.0, rule="precise-level")]  # fmt: skip


def level_voltage_errors(rows: list[dict], level: str) -> dict:
    """Per branch, the accuracy study's run of ``level`` (from rest): its frequency and
    the errors (%) of its one-way voltages against the branch's reference, by study
    (``tip``, ``length``: the ACC range's voltage) and ``full`` (full coverage).

    A branch whose level run has no error yet (it is its own reference) is left out."""
    out = {}
    for r in rows:
        if r.get("kind") != "level" or r.get("level") != level or not r.get("frequency_hz"):
            continue
        errors = {"tip": r.get("tip_acc_V_error_percent"),
                  "length": r.get("length_acc_V_error_percent"),
                  "full": r.get("voltage_peak_V_error_percent")}  # fmt: skip
        if any(e is not None for e in errors.values()):
            out[r["branch"]] = {"run": r["condition"], "frequency_hz": r["frequency_hz"],
                                **errors}  # fmt: skip
    return out


def nearest_branch(errors: dict, frequency_hz) -> dict | None:
    """The branch of :func:`level_voltage_errors` nearest in flutter frequency (by ratio):
    the branch a study's condition is on. None without a frequency (no flutter)."""
    try:
        f = float(frequency_hz)
    except (TypeError, ValueError):
        return None
    if not errors or not f > 0:
        return None
    return min(errors.values(), key=lambda e: abs(math.log(f / e["frequency_hz"])))


def with_error(text: str, error_percent) -> str:
    """A table cell's value with its expected error beside it: ``91.7 (-2.7 %)``."""
    if error_percent is None or text == "-":
        return text
    return f"{text} ({error_percent:+.1f} %)"
