"""The measured numbers of README.md and docs/, written from the records in
benchmarks/measured/ so that no number in the text can drift from its record.

A document holds generated blocks between two markers::

    <!-- BEGIN measured:study_table -->
    ...
    <!-- END measured:study_table -->

    python -m benchmarks.doc_numbers            # rewrite every block from the records
    python -m benchmarks.doc_numbers --check    # exit 1 naming each stale block (a test)
"""

from __future__ import annotations

import argparse
import json
import re
import sys
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MEASURED = ROOT / "benchmarks/measured"
DOCUMENTS = ("README.md", "docs/results.md", "docs/fluid-notes.md")
BLOCK = re.compile(
    r"(<!-- BEGIN measured:(?P<name>[a-z0-9_]+) -->\n)(?P<body>.*?)"
    r"(<!-- END measured:(?P=name) -->)",
    re.S,
)


def _load(name: str):
    return json.loads((MEASURED / name).read_text())


def _md_table(head, rows) -> str:
    """A markdown table of a header and rows of cells."""
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    return "\n".join(lines + ["| " + " | ".join(str(c) for c in r) + " |" for r in rows])


def _span(values, spec: str) -> str:
    lo, hi = min(values), max(values)
    return (
        format(lo, spec)
        if format(lo, spec) == format(hi, spec)
        else (f"{format(lo, spec)}-{format(hi, spec)}")
    )


#: the commit of the latest fresh-clone run of the default study (study_record.py --out
#: benchmarks/measured/study_flag_<commit>), on a machine shared with other runs
RECHECKED = "259ab55"


#: the default study's record (benchmarks.study_cost and benchmarks.study_record), and the
#: mesh it ran
STUDY = "study_flag_ends8"
STUDY_MESH = "the flag's near-wall layer with 8 mm cells at the clamp and the tip"


def study_summary() -> str:
    """The default study on its mesh, with its two-way searches."""
    wall, rows = _load(f"{STUDY}_wall.json"), _load(f"{STUDY}.json")
    minutes, seconds = divmod(int(wall["wall_s"]), 60)
    done = [r for r in rows if r["state"] == "limit cycle"]
    checked = sum(int(r["checked_times"] or 0) for r in rows)
    c = wall["confirm"]
    ranked = _load(f"{STUDY}_rankings.json")["rows"]
    same = sum(r[s]["acc_m"] == r[s]["best_m"] for r in ranked for s in ("tip", "length"))
    others = "other" if wall["rankings"] - same == 1 else f"other {wall['rankings'] - same}"
    within = (f" and within {wall['acc_within_best_percent']:g} % of it in the {others}"
              if same < wall["rankings"] else "")  # fmt: skip
    searches = ", ".join(f"{k} {v / 60:.0f} min" for k, v in wall.get("search_job_s", {}).items())
    return (
        f"Measured on commit {wall['commit']} ({STUDY_MESH}, the rbf motion) in a fresh "
        f"clone: **{minutes} min {seconds} s**, {wall['jobs']} jobs, exit "
        f"{wall['exit_status']}; {wall['what'].split(', ', 1)[-1]}."
        + (f" Its two-way searches' jobs: {searches}." if searches else "")
        + f" {len(done)} of {len(rows)} conditions on their limit cycles with "
        f"{sum(int(r['unconverged_steps']) for r in rows)} unconverged steps "
        f"({_span([r['frequency_hz'] for r in done], '.1f')} Hz, tip amplitude "
        f"{_span([r['tip_amplitude_m'] for r in done], '.3f')} m); checkMesh of "
        f"{checked} written times: worst non-orthogonality "
        f"{max(r['max_non_orthogonality'] for r in rows):.1f} deg, "
        f"{sum(int(r['wrongly_oriented_faces']) for r in rows)} wrongly oriented faces. ACC "
        f"is the best range in {same} of {wall['rankings']} rankings{within}; at "
        f"{c['condition']} two-way {c['tip']['two_way_V']:g} V against "
        f"{c['tip']['one_way_V']:g} V one-way (tip study), {c['length']['two_way_V']:g} "
        f"against {c['length']['one_way_V']:g} V (length study)."
    )


def study_table() -> str:
    rows = _load(f"{STUDY}.json")
    head = ("condition", "started from", "state", "simulated (periods)", "steps",
            "wall of its steps", "iterations / correctors a step", "f", "tip amplitude",
            "largest tip rotation", "worst non-orthogonality", "job wall")  # fmt: skip
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for r in rows:
        lines.append(
            f"| {r['condition']} | {r['warm_start_from']} | {r['state']} | "
            f"{r['simulated_s']:.2f} s ({r['periods_simulated']:.1f}) | {r['steps']} | "
            f"{r['wall_of_steps_s']:.0f} s | {r['iterations_per_step']:.2f} / "
            f"{r['correctors_per_step']:.2f} | {r['frequency_hz']:.2f} Hz | "
            f"{r['tip_amplitude_m']:.4f} m | {r['tip_rotation_max_rad']:.2f} rad | "
            f"{r['max_non_orthogonality']:.1f} deg | {r['job_wall_s']:.0f} s |"
        )
    return "\n".join(lines)


def turek_hron() -> str:
    """Every recorded Turek-Hron run against the current reference (Featflow's tables),
    its error against the 2006 values beside it: the errors are computed here from each
    run's amplitude and frequency, so a record made against the 2006 values is read
    against today's."""
    from openfoam_cases.geometry.turek_hron import REFERENCE, REFERENCE_2006

    head = ("case", "mesh", "cells", "step", "wall grading", "viscous traction", "amplitude",
            "error", "2006", "frequency", "error", "2006", "wall per simulated s",
            "coupling iterations a step")  # fmt: skip
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for case in ("fsi3", "fsi2"):
        # the runs of the first records had no viscous traction; *_viscous ones have it
        # and *_dt the time-step study (the scene's step halved and quartered)
        names = [n for n in (case, f"{case}_viscous", f"{case}_layer", f"{case}_dt")
                 if (MEASURED / f"turek_hron_{n}.json").exists()]  # fmt: skip
        recs = [_load(f"turek_hron_{n}.json") for n in names]
        ref, old = REFERENCE[case], REFERENCE_2006[case]
        for r in (r for rec in recs for r in rec["runs"]):
            if not r.get("limit_cycle"):
                continue
            a, f = r["amplitude_m"], r["frequency_hz"]
            lines.append(
                f"| {case.upper()} | {r['mesh']} | {r['cells']} | {r['dt_s']:g} s | "
                f"{r.get('wall_grading', 1.0):g} | "
                f"{'on' if r.get('viscous_traction') else 'off'} | {1000 * a:.1f} mm | "
                f"{100 * (a / ref['amplitude_m'] - 1):+.1f} % | "
                f"{100 * (a / old['amplitude_m'] - 1):+.1f} % | "
                f"{f:.3f} Hz | {100 * (f / ref['frequency_hz'] - 1):+.1f} % | "
                f"{100 * (f / old['frequency_hz'] - 1):+.1f} % | "
                f"{r['wall_per_simulated_s']:.0f} s | {r['iterations_mean']:.2f} |"
            )
        lines.append(
            f"| {case.upper()} | Featflow (today) | | {ref['dt_s']:g} s | | | "
            f"{1000 * ref['amplitude_m']:.2f} mm | "
            f"| | {ref['frequency_hz']:g} Hz | | | | |"
        )
        lines.append(
            f"| {case.upper()} | Turek & Hron 2006 | | | | | {1000 * old['amplitude_m']:.2f} mm | "
            f"| | {old['frequency_hz']:g} Hz | | | | |"
        )
    return "\n".join(lines)


def study_rankings() -> str:
    rec = _load(f"{STUDY}_rankings.json")
    lines = ["| condition | tip study: ACC range, V | best range, V | length study: ACC range, V "
             "| best range, V |", "| --- | --- | --- | --- | --- |"]  # fmt: skip
    for r in rec["rows"]:
        cells = []
        for study in ("tip", "length"):
            s = r[study]
            for which in ("acc", "best"):
                a, b = s[f"{which}_m"]
                cells.append(f"[{a:.3f}, {b:.3f}] m, {s[f'{which}_V']:.1f} V")
        lines.append(f"| {r['condition']} | " + " | ".join(cells) + " |")
    worst = min(min(r[s]["acc_V"] / r[s]["best_V"] for s in ("tip", "length")) for r in rec["rows"])
    lines += ["", f"ACC over best, worst of the {2 * len(rec['rows'])} rankings: {worst:.4f}."]
    return "\n".join(lines)


def step_end() -> str:
    head = ("run", "steps", "unconverged", "iterations / correctors a step", "wall",
            "worst non-orth.")  # fmt: skip
    return _md_table(head, [
        (r["case"], r["steps"], r["unconverged_steps"],
         f"{r['iterations_per_step']:.2f} / {r['correctors_per_step']:.2f}",
         f"{r['seconds']:.0f} s", f"{r['max_non_orthogonality']:.1f} deg")
        for r in _load("hard_cases_step_end.json")
    ])  # fmt: skip


def _stopped(cause: str) -> str:
    """A stopped run's cause, short: without its step and time, up to its details."""
    text = cause.split("): ", 1)[-1]
    return text.split(" in ")[0].split(" (")[0]


def coupling_levers() -> str:
    """Coupling variants of FSI3 coarse against the scene's settings (coupling_levers.py)."""
    head = ("lever", "steps counted to", "coupling iterations a step",
            "the scene's settings over the same span", "outer correctors a step",
            "stopped")  # fmt: skip
    rows = []
    for r in _load("turek_hron_fsi3_coupling_levers.json")["rows"]:
        changed = json.loads(r["changed"])
        lever = ", ".join(f"{k}: {v}" for k, v in changed.items()) or "the scene's settings"
        rows.append((lever, f"{r['end_s']:.2f} s", f"{r['iterations_mean']:.2f}",
                     f"{r['base_iterations_mean_same_span']:.2f}", f"{r['correctors_mean']:.2f}",
                     _stopped(r["stopped"]) if r["stopped"] else ""))  # fmt: skip
    return _md_table(head, rows)


def accuracy_table() -> str:
    from workflow.scripts.accuracy_text import table  # the accuracy study's table, from its record

    return table(_load("accuracy_runs.json"))


def accuracy_rbf_table() -> str:
    """The mesh levels again with the default study's rbf motion, and the level rule."""
    from workflow.scripts.accuracy_text import level_rule_text, table

    rows = _load("accuracy_rbf_runs.json")
    return table(rows) + "\n\n" + level_rule_text(rows)


def accuracy_ends_table() -> str:
    """The default study's mesh (the layer with 8 mm ends, rbf): its accuracy study's
    runs, and the default and the precise level's rules."""
    from workflow.scripts.accuracy_text import level_rules_text, table

    rows = _load("accuracy_layer_ends8_runs.json")
    return "\n\n".join([table(rows), *level_rules_text(rows)])


def accuracy_two_level() -> str:
    """Richardson from coarse and medium at an order known only to a band, on the rbf
    levels (acc.convergence.two_level_estimates)."""
    from acc.convergence import order_band, two_level_estimates
    from workflow.scripts.accuracy_text import LABELS

    rows = _load("accuracy_rbf_runs.json")
    band = order_band(rows)
    out = two_level_estimates(rows, _load("accuracy_rbf_references.json"), band)
    cost = {r["condition"]: r["core_s_per_period"] for r in rows if r["kind"] == "level"}
    lines = [
        "| branch | quantity | coarse + medium estimate | its band | error | medium's error"
        " | reference |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for r in out:
        lines.append(
            f"| {r['branch']} | {LABELS[r['quantity']]} | {r['estimate']:.1f} V |"
            f" {r['band'][0]:.1f}-{r['band'][1]:.1f} V (+-{r['band_percent']:.1f} %) |"
            f" {r['error_percent']:+.1f} % | {r['finer_level_error_percent']:+.1f} % |"
            f" {r['reference_how']} |"
        )
    pair = [cost.get(f"{b}_{lv}") for b in "fs" for lv in ("coarse", "medium")]
    lines += ["", f"Orders observed on three levels (clean ones, in [0.5, 4]): {band[0]:.2f}-"
              f"{band[1]:.2f}; the estimate takes the middle. Its cost is both levels':"
              f" {_span([c for c in pair if c], '.0f')} core-seconds a period each."]  # fmt: skip
    return "\n".join(lines)


def level_rule() -> str:
    """The default level by the accuracy study's rule (acc.convergence.level_rule)."""
    from workflow.scripts.accuracy_text import level_rule_text

    return level_rule_text(_load("accuracy_runs.json"))


def _order(p: float | None) -> str:
    return "no monotone order" if p is None else f"{p:.2f}"


def accuracy_summary() -> str:
    rows = {r["condition"]: r for r in _load("accuracy_runs.json")}
    refs = _load("accuracy_references.json")
    names = {
        "frequency_hz": "frequency",
        "tip_amplitude_m": "tip amplitude",
        "voltage_peak_V": "full-coverage voltage",
        "tip_acc_V": "tip-study ACC voltage",
    }
    lines = []
    for branch, name in (("f", "fast branch (15 m/s)"), ("s", "slow branch (12.1 m/s)")):
        levels = sorted((r for r in rows.values() if r["branch"] == branch
                         and r["kind"] == "level"), key=lambda r: r["cells"])  # fmt: skip
        if len(levels) < 2:
            continue
        finest = levels[-1]
        for r in levels[:-1]:
            lines.append(
                f"- {name}: {r['condition']} ({r['cells']} cells) against {finest['condition']} "
                f"({finest['cells']} cells): "
                + ", ".join(f"{label} {r[f'{q}_vs_finest_percent']:+.1f} %"
                            for q, label in names.items() if f"{q}_vs_finest_percent" in r)
                + f", at {r['core_s_per_period']:.0f} against "
                f"{finest['core_s_per_period']:.0f} core-seconds per simulated period; both "
                "studies' ACC ranges "
                + ("the same" if max(r.get("tip_acc_shift_mm", 0), r.get("length_acc_shift_mm", 0))
                   == 0 else "shifted") + "."
            )  # fmt: skip
        extrapolated = [(q, refs[f"{branch}:{q}"]) for q in names
                        if "order" in refs.get(f"{branch}:{q}", {})]  # fmt: skip
        if extrapolated:
            how = extrapolated[0][1]["how"].split(" (")[0]  # "Richardson from a, b, c"
            lines.append(
                f"- {name}, {how}: "
                + ", ".join(f"{names[q]} {ref['value']:.4g} (observed order {ref['order']:.2f}"
                            + (f", {_order(ref['order_coarser'])} from "
                               f"{', '.join(ref['coarser_levels'])}" if "coarser_levels" in ref
                               else "")
                            + f"; {finest['condition']} "
                            f"{100 * (finest[q] / ref['value'] - 1):+.1f} %)"
                            for q, ref in extrapolated)
                + ". A quantity not listed has no clean order (below first order, or not "
                "monotone); the orders differ between quantities, so these values "
                "indicate, they do not bound."
            )  # fmt: skip
    for r in (r for r in rows.values() if r["kind"] == "warm"):
        src = r.get("warm_start_from") or "a coarser level"
        rest = rows[r["compared_with"]]
        shift = max(abs(r[f"{s}_acc_{e}_m"] - rest[f"{s}_acc_{e}_m"])
                    for s in ("tip", "length") for e in ("x1", "x2"))  # fmt: skip
        lines.append(
            f"- the warm start's bias: {r['condition']} ({r['level']}, warm-started from the "
            f"limit cycle of {src}) against {r['compared_with']} from rest: frequency "
            f"{r['frequency_hz_change_percent']:+.2f} %, tip amplitude "
            f"{r['tip_amplitude_m_change_percent']:+.2f} %, full-coverage voltage "
            f"{r['voltage_peak_V_change_percent']:+.2f} %, tip-study ACC voltage "
            f"{r['tip_acc_V_change_percent']:+.2f} %, both studies' ACC ranges within "
            f"{1000 * shift:.0f} mm of the run from rest's; {r['periods_simulated']:.0f} "
            "periods from the warm start to the end of its limit-cycle test."
        )
    meshed = [r for r in rows.values() if r.get("checked_times")]
    if meshed:
        bad = [r for r in meshed if int(r["wrongly_oriented_faces"])]
        lines.append(
            f"- checkMesh of {sum(int(r['checked_times']) for r in meshed)} written times "
            f"of {len(meshed)} runs: worst non-orthogonality "
            f"{_span([r['max_non_orthogonality'] for r in meshed if r not in bad], '.0f')} "
            "deg with no wrongly oriented face"
            + "".join(f"; {r['condition']}: {r['max_non_orthogonality']:.0f} deg and "
                      f"{r['wrongly_oriented_faces']} wrongly oriented faces" for r in bad)
            + "."
        )  # fmt: skip
    return "\n".join(lines)


def accuracy_two_way() -> str:
    head = ("condition", "study", "range (m)", "two-way V", "one-way V", "two-way / one-way",
            "settled")  # fmt: skip
    return _md_table(head, [
        (r["condition"], r["study"], f"[{r['x1_m']:.3f}, {r['x2_m']:.3f}]",
         f"{r['two_way_V']:.2f}", f"{r['one_way_V']:.2f}",
         f"{r['two_way_over_one_way_percent']:+.1f} %", "yes" if r["settled"] else "no")
        for r in _load("accuracy_two_way.json")
    ])  # fmt: skip


def accuracy_linear() -> str:
    r = _load("accuracy_linear.json")
    rest, warm = r["from_rest"], r["warm_from_the_geometrically_exact_limit_cycle"]
    return (
        f"- The linear beam from rest: stopped after t = {rest['after_t_s']:.3g} s with "
        f"{rest['tip_rotation_max_rad']:.2f} rad at the tip ({rest['cause']}); switched on at "
        f"the geometrically exact limit cycle ({warm['tip_rotation_max_rad']:.2f} rad) it "
        f"stopped in step {warm['step']} ({warm['cause'].split(' (')[0]}). Without the "
        "geometric stiffening the flag's motion has no limit cycle to settle on."
    )


def outcomes_study() -> str:
    """The three ends of a condition through one study (config/outcomes.yaml)."""
    rows = _load("outcomes_study.json")
    body = []
    for r in rows:
        end = r["state"].split(":")[0]
        how = "-"
        if r.get("tip_amplitude_m") is not None:
            how = (f"limit cycle: {r['frequency_hz']:.2f} Hz, tip {r['tip_amplitude_m']:.4f} m, "
                   f"{r['voltage_peak_V']:.1f} V at full coverage")  # fmt: skip
        elif r.get("outcome"):
            how = (f"{r['outcome']}, {100 * r['outcome_change_per_period']:+.1f} % a period "
                   f"({r['outcome_rate_per_s']:+.2f} 1/s)")  # fmt: skip
        body.append([r["condition"], end, f"{r['simulated_to_s']:.2f}", how, r["steps"],
                     r["unconverged_steps"], f"{r['wall_of_steps_s'] / 60:.1f}"])  # fmt: skip
    head = ["condition", "end", "t (s)", "motion at the end", "steps", "unconverged",
            "steps' wall (min)"]  # fmt: skip
    return _md_table(head, body)


def outcome_v6() -> str:
    r = _load("outcome_v6p0.json")
    o = r["outcome"]
    return (
        f"The paper flag at 6 m/s (20 kg/m^3, coarse level, from rest with the 40 N pulse): "
        f"**{r['stopped']}** at t = {r['end_time_s']:.2f} s, the tip amplitude "
        f"{100 * o['change_per_period']:+.1f} % a period (rate {o['rate_per_s']:.2f} 1/s, "
        f"period {o['period_s']:.3f} s), {r['steps']} steps, {r['unconverged_steps']} "
        f"unconverged, {r['wall_s'] / 60:.1f} min."
    )


def static_motion() -> str:
    """Worst non-orthogonality (wrongly oriented faces) per motion, level and shape."""
    rows = _load("mesh_motion_static.json")["rows"]
    shapes = sorted({(r["tip_rotation"], r["tip_deflection"]) for r in rows})
    cells = {}
    for r in rows:
        cell = f"{r['max_non_orthogonality']:.0f} ({r['wrongly_oriented_faces']})"
        cells.setdefault((r["motion"], r["mesh"], r["cells"]), {})[
            (r["tip_rotation"], r["tip_deflection"])
        ] = cell
    head = ["motion", "mesh (cells)"] + [f"{a:g} rad, {d:g} m" for a, d in shapes]
    body = [
        [m, f"{mesh} ({n})", *(v.get(k, "") for k in shapes)]
        for (m, mesh, n), v in sorted(cells.items(), key=lambda kv: (kv[0][2], kv[0][0]))
    ]
    return _md_table(head, body)


def designs_summary() -> str:
    """The default study's designs beyond the paper (benchmarks/designs_record.py)."""
    rec = _load("designs_flag.json")
    rows, rb = rec["rows"], rec["robust"]
    n = len(rows)
    same = sum(1 for r in rows if r["power_criterion_same_range"])
    pcrit = [r["power_criterion_percent"] for r in rows]
    tip = [r["acc_tip_power_percent"] for r in rows if "acc_tip_power_percent" in r]
    tip_own = [r["acc_tip_own_load_percent"] for r in rows if "acc_tip_own_load_percent" in r]
    sep3 = [r["seg3_separate_gain_percent"] for r in rows]
    wired = [max(r["seg3_parallel_gain_percent"], r["seg3_series_gain_percent"]) for r in rows]
    gaps = [
        min(r["seg3_parallel_bound_gap_percent"], r["seg3_series_bound_gap_percent"]) for r in rows
    ]
    nodes = [r["strain_nodes_separate_percent"] for r in rows]
    lines = [
        f"- Measured on {n} conditions of the default study (commit {rec['commit']}), one-way, "
        "power per metre of width.",
        f"- The power criterion (max A^2 / (x2 - x1) from psi alone) picks the exact power "
        f"optimum in {same} of {n} conditions and {_span(pcrit, '.1f')} % of it in all.",
        f"- The tip study's ACC range at the study's 50 kOhm harvests {_span(tip, '.2f')} % of "
        f"the power optimum; on its own best load {_span(tip_own, '.0f')} %.",
        f"- Three segments on their own loads: +{_span(sep3, '.0f')} % over the best single "
        f"range (exact on the 581 stations); the strain-node segmentation on own loads "
        f"{_span(nodes, '.0f')} % of the single optimum.",
        f"- Three segments on one load (parallel or series, the better): "
        f"+{_span(wired, '.1f')} %, each within {_span(gaps, '.1f')} % of its proven bound.",
    ]
    for key, label in (("power_worst_case", "worst-case power"), ("power_mean", "mean power"),
                       ("voltage_worst_case", "worst-case voltage at 50 kOhm")):  # fmt: skip
        d = rb[key]
        loss = list(d["loss_percent"].values())
        lines.append(
            f"- Robust design, {label}: [{d['x1_m']:.3f}, {d['x2_m']:.3f}] m, "
            f"R = {d['R_Ohm']:.3g} Ohm; loss against each condition's own best "
            f"{_span(loss, '.1f')} %."
        )
    return "\n".join(lines)


def wired_proof() -> str:
    """The wired optima proven per condition and wiring (benchmarks/wired_proof.py)."""
    rec = _load("wired_proof_flag.json")
    single = {r["condition"]: r["power_optimum_W"] for r in _load("designs_flag.json")["rows"]}
    lines = []
    for wiring in ("parallel", "series"):
        rows = [r for r in rec["rows"] if r["wiring"] == wiring]
        if not rows:
            continue
        proven = [r for r in rows if r["proven"]]
        optimal = [r for r in rows if r["study_design_optimal"]]
        tol = 100.0 * max(r["rtol"] for r in rows)
        # against the best single range of the same study's fields (older rows: the record's);
        # a single range evaluated two ways differs by rounding: that is no loss
        base = [r.get("single_power_W") or single[r["condition"]] for r in rows]
        gains = [100.0 * (r["proof_power_W"] / b - 1.0) for r, b in zip(rows, base, strict=True)]
        gains = [0.0 if abs(g) < 1e-9 else g for g in gains]
        conds = {r["condition"] for r in rows}
        Ns = sorted({r["segments_allowed"] for r in rows})
        lines += [
            f"- {wiring.capitalize()}: {len(conds)} conditions, at most"
            f" {' and '.join(map(str, Ns))} segments ({len(rows)} searches): {len(proven)}"
            f" proven within {tol:g} % of their bound (the study's own bounds:"
            f" {_span([r['study_gap_percent'] for r in rows], '.1f')} %). The study's"
            f" design is the proven optimum in {len(optimal)} of {len(rows)};"
            f" {sum(r['segments'] == 1 for r in rows)} of the {len(rows)} optima are one"
            f" range, and the proven designs gain {_span(gains, '+.1f')} % over the best"
            f" single range. {_span([r['seconds'] for r in rows], '.0f')} s a search"
            f" ({_span([r['vertices'] for r in rows], 'd')} directions bounded), one core"
            f" each, commit {', '.join(sorted({r['commit'] for r in rows}))} on the study of"
            f" {', '.join(sorted({r['study_commit'] for r in rows}))}"
            f" ({'; '.join(sorted({r['ran'] for r in rows if r['ran']}))}).",
        ]
        split = [(r, g) for r, g in zip(rows, gains, strict=True) if r["segments"] > 1]
        if split:
            lines.append(f"  - Where a split wins ({wiring}): " + "; ".join(
                f"{r['condition']} N = {r['segments_allowed']}: "
                + ", ".join(f"{'+-'[s < 0]}[{a:.3f}, {b:.3f}]"
                            for a, b, s in zip(r["x1_m"], r["x2_m"], r["polarity"], strict=True))
                + f" m, {g:+.2f} %" for r, g in split) + ".")  # fmt: skip
    return "\n".join(lines)


def cost_estimate() -> str:
    """The paper study's and the default study's estimates (workflow/cost_estimate.py)."""
    lines = []
    for name, label in (("estimate_paper_1x2.json", "the paper study (config/paper.yaml)"),
                        ("estimate_paper_4x32.json", "the paper study (config/paper.yaml)"),
                        ("estimate_flag_1x2.json", "the default study")):  # fmt: skip
        e = _load(name)
        on = (
            f" through SLURM (each job {e['job_start_s']:.0f} s to start, "
            f"{e['job_latency_s']:.0f} s status poll)"
            if e.get("job_latency_s")
            else " locally"
        )
        lines.append(
            f"- {label}, {sum(n for r, n in e['jobs'].items() if r != 'all')} jobs: "
            f"{e['core_hours']:.1f} core-hours, critical path {e['critical_path_h']:.2f} h, "
            f"{e['wall_h']:.2f} h on {e['nodes']} node(s) of {e['cores']} cores{on}."
        )
    flag = _load("study_flag_ends8_wall.json")
    lines.append(
        f"- measured, the default study (the layer with 8 mm ends, rbf motion) on 2 cores: "
        f"{flag['wall_s'] / 3600:.2f} h wall, {flag['job_core_minutes'] / 60:.2f} core-hours of "
        f"jobs (commit {flag['commit']}; the estimate takes its rule costs from that same run, "
        "so this checks the schedule, not the costs)."
    )
    for path in sorted(MEASURED.glob("paper_slice_*.json")):
        sl = json.loads(path.read_text())
        per = sl["per_job_measured_to_estimate"]
        done = sl["measured"]["per_rule"]
        parts = [f"{rule} {q['measured_s']:.0f} s a job against {q['estimated_s']:.0f} s "
                 f"({q['ratio']:.2f}x, {done[rule]['jobs']} job(s))"
                 for rule, q in sorted(per.items(), key=lambda kv: -(kv[1]["measured_s"] or 0))
                 if q["ratio"] is not None and (q["measured_s"] or 0) > 60]  # fmt: skip
        whole = ""
        if sl["complete"]:
            r = sl["ratio_measured_to_estimate"]
            whole = (f"; in all {sl['measured']['core_hours']:.3f} core-hours and "
                     f"{sl['measured']['wall_h']:.3f} h against {sl['estimate']['core_hours']:.3f}"
                     f" and {sl['estimate']['wall_h']:.3f} h ({r['core_hours']:.2f}x, "
                     f"{r['wall']:.2f}x)")  # fmt: skip
            first = sl.get("estimate_at_start")
            if first:
                whole += (
                    f"; the estimate made before the run (an earlier cost estimate) said "
                    f"{first['core_hours']:.3f} core-hours and {first['wall_h']:.3f} h "
                    f"({sl['measured']['core_hours'] / first['core_hours']:.2f}x, "
                    f"{sl['measured']['wall_h'] / first['wall_h']:.2f}x)"
                )
            else:
                whole += "; estimated before the run"
        lines.append(
            f"- measured, a slice of the paper study through SLURM (`benchmarks/paper_slice.py`, "
            f"{sl['slice']['condition']}, {len(sl['slice']['coverages'])} coverages and "
            f"{len(sl['slice']['x_mid'])} centres, commit {sl['commit']}"
            f"{'' if sl['complete'] else ', stopped after its first jobs'}): "
            + "; ".join(parts)
            + whole
            + "."
        )
    return "\n".join(lines)


def designs_two_way() -> str:
    """Power designs run two-way at 15 m/s (benchmarks/confirm_segments.py)."""
    lines = []
    runs = (
        ("popt_two_way_v15.json", "the power-optimal range on its load"),
        ("segments_two_way_v15.json", "the 3 segments on their own loads"),
    )
    for name, label in runs:
        rec = _load(name)
        tot, hist = rec["total"], rec["history"]
        first = sum(hist[0]["power_W"])
        last = sum(hist[-1]["power_W"])
        amp0, amp1 = hist[0]["tip_amplitude_m"], hist[-1]["tip_amplitude_m"]
        lines.append(
            f"- {label}: one-way {tot['one_way_W']:.1f} W; two-way, warm-started from the "
            f"one-way limit cycle, {first:.1f} W over the first period and {last:.2f} W over "
            f"the {len(hist)}th, the tip amplitude from {amp0:.3f} to {amp1:.3f} m, "
            f"{tot['frequency_one_way_hz']:.1f} -> {tot['frequency_two_way_hz']:.1f} Hz "
            f"({tot['outcome']})."
        )
    return "\n".join(lines)


def two_way_loads() -> str:
    """One range two-way at several loads (15 m/s, the layer's mesh): the energy balance
    of acc.two_way_power fitted on two of them and checked on the others."""
    import numpy as np

    from acc import fit_two_way, in_phase_share

    loads = sorted(
        (_load(p.name) for p in MEASURED.glob("two_way_load_v15_R*.json")),
        key=lambda r: r["rows"][0]["R_Ohm"],
    )
    rows = [r["rows"][0] for r in loads]
    R = np.array([r["R_Ohm"] for r in rows])
    p1 = np.array([r["one_way_power_W"] for r in rows])
    p2 = np.array([r["two_way_power_W"] for r in rows])
    f1 = loads[0]["total"]["frequency_one_way_hz"]
    # the electrode's capacitance from the study's flag, as the solver builds it
    from beam_solver import BeamModel
    from peh_scene import load_scene

    c = BeamModel(load_scene(ROOT / "config/scenes/paper_flag.yaml")).section
    c = c.capacitance_per_length
    g = in_phase_share(R, c * (rows[0]["x2_m"] - rows[0]["x1_m"]), 2 * np.pi * f1)
    fit = [int(np.argmin(R)), int(np.argmax(R))]  # the loads below and above the matched
    model = fit_two_way(p1[fit], p2[fit], g[fit])
    matched = int(np.argmin(abs(g - 0.5)))  # omega R C nearest 1
    damper = fit_two_way(p1[[matched]], p2[[matched]])  # the matched load alone
    head = ("load", "omega R C", "one-way", "two-way", "tip amplitude", "f",
            "model (fitted at the ends)", "damping only (fitted at the matched load)")  # fmt: skip
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for k, (r, rec) in enumerate(zip(rows, loads, strict=True)):
        pm, pd = model.power(p1[k], g[k])[0], damper.power(p1[k])[0]
        lines.append(
            f"| {r['R_Ohm']:.0f} Ohm | {np.sqrt(g[k] / (1 - g[k])):.2f} | {p1[k]:.2f} W | "
            f"{p2[k]:.2f} W | {rec['total']['tip_amplitude_two_way_m']:.4f} m | "
            f"{rec['total']['frequency_two_way_hz']:.2f} Hz | {pm:.2f} W "
            f"({100 * (pm / p2[k] - 1):+.1f} %) | {pd:.2f} W ({100 * (pd / p2[k] - 1):+.1f} %) |"
        )
    lines += ["", f"Fitted at {R[fit[0]]:.0f} and {R[fit[1]]:.0f} Ohm: Pc = "
              f"{model.capacity_W:.1f} W, sigma = {model.stiffening:.3f}; damping only, at "
              f"{R[matched]:.0f} Ohm: Pc = {damper.capacity_W:.1f} W."]  # fmt: skip
    # across designs: damping only, fitted on the graded mesh's power-optimum run, tried on
    # the three segments' run (several electrodes, one near the clamp), which it did not see
    popt, segs = (_load(n)["total"] for n in ("popt_two_way_v15.json", "segments_two_way_v15.json"))
    one = fit_two_way([popt["one_way_W"]], [popt["two_way_W"]])
    guess = one.power(segs["one_way_W"])[0]
    lines.append(
        f"Across designs (the graded mesh's records): fitted on the power optimum's run "
        f"(Pc = {one.capacity_W:.1f} W), damping only predicts {guess:.1f} W for the "
        f"three segments' {segs['one_way_W']:.1f} W one-way, whose flutter dies "
        "two-way: across designs the model is not shown to hold."
    )
    return "\n".join(lines)


#: the default study's searches (its own mesh), then earlier ones kept for what they hold
SEARCH_RECORDS = ("two_way_search_flag.json", "two_way_search_even_v15.json",
                  "two_way_search_even_v12.json")  # fmt: skip


def _search_records() -> list[tuple[str, dict]]:
    return [(name, _load(name)) for name in SEARCH_RECORDS if (MEASURED / name).exists()]


def two_way_search() -> str:
    """The default study's two-way searches (benchmarks/two_way_search.py, one record a
    study folder), then the earlier searches on the even layer (with the wired design):
    per condition the one-way optimum, the searched two-way optimum, the energy balance's
    check on the runs it was not fitted to, the segments, the wired design and the robust
    design two-way, and the runs' cost."""
    lines = []
    for name, rec in _search_records():
        where = "" if name == SEARCH_RECORDS[0] else f"the even layer, `{name[:-5]}`; "
        lines += [_search_line(c, f"{where}at {rec['commit']}") for c in rec["conditions"]]
    return "\n".join(lines)


def designer() -> str:
    """README's lines for a designer: the load and power two-way, from the default
    study's searches (the first record there is)."""
    parts = []
    name, rec = _search_records()[0]
    for c in sorted(rec["conditions"], key=lambda c: -c["one_way_W"]):  # v15, then v12
        R1, R2, P1, P2 = (c[k] for k in ("one_way_R_Ohm", "two_way_R_Ohm", "one_way_W",
                                         "two_way_W"))  # fmt: skip
        seg = c.get("segmented_gain_over_single_percent")
        parts.append(
            f"{c['condition']}: {R2:.0f} Ohm ({100 * (R2 / R1 - 1):+.0f} % on the one-way "
            f"match), {P2:.1f} W ({100 * (P2 / P1 - 1):+.0f} % on one-way)"
            + (f", 3 segments {seg:+.0f} % on one range" if seg is not None else "")
        )
    return "Two-way, the load that harvests the most and its power: " + "; ".join(parts) + "."


def _design_text(c: dict, key: str, runs_key: str, what: str, loads: str,
                 short: str) -> str:  # fmt: skip
    """A designed electrode of a search record run two-way (``key``: segmented or wired),
    as a clause: its best two-way power against the one range's, or that its flutter
    died at every load, or '' when it was not run."""
    if c.get(f"{key}_two_way_W"):
        return (f"{what}, {c[f'{key}_one_way_W']:.1f} W one-way, gave "
                f"{c[f'{key}_two_way_W']:.2f} W two-way at {loads} "
                f"x{c[f'{key}_load_factor']:.2f}, {c[f'{key}_gain_over_single_percent']:+.1f} % "
                f"against the one range two-way ({c[runs_key]} runs)")  # fmt: skip
    if c.get(runs_key):
        return f"{short} stopped the flutter at every load tried ({c[runs_key]} runs)"
    return ""


def _search_line(c: dict, commit: str) -> str:
    """One searched condition of a two_way_search record, as a list item."""
    m = c["model_optimum"] or {}
    seg = (
        _design_text(
            c,
            "segmented",
            "segment_runs",
            "the one-way best 3 segments on their own loads",
            "their loads",
            "the one-way best 3 segments",
        )
        or "the segments were not run"
    )
    if c.get("wired_one_electrode"):
        wired = ("; the one-way best single-load wiring is one electrode (no split pays "
                 "one-way), which the search's runs cover")  # fmt: skip
    else:
        what = "the one-way best single-load wiring"
        wired = _design_text(
            c,
            "wired",
            "wired_runs",
            f"{what} ({c.get('wired_wiring')}, {c.get('wired_segments')} segments on one load)",
            "its load",
            what,
        )
        wired = f"; {wired}" if wired else ""
    model = (
        f"The energy balance fitted on the load step (Pc = {c['model_capacity_W']:.1f} W, sigma "
        f"= {c['model_stiffening']:.3f}) misses the other runs by at most "
        f"{c['model_max_abs_error_percent']:.1f} %; its own optimum [{m['x1_m']:.3f}, "
        f"{m['x2_m']:.3f}] m at {m['R_Ohm']:.0f} Ohm, {m['two_way_W']:.2f} W."
        if m else f"The energy balance does not fit: {c['model_not_fitted']}."
    )  # fmt: skip
    robust = (
        f" The study's robust power design [{c['robust_x1_m']:.3f}, {c['robust_x2_m']:.3f}] m at "
        f"{c['robust_R_Ohm']:.0f} Ohm gave {c['robust_two_way_W']:.2f} W two-way "
        f"({c['robust_one_way_W']:.2f} W one-way), {c['robust_loss_percent']:.1f} % below the "
        "condition's own two-way optimum."
        if c.get("robust_two_way_W") else ""
    )  # fmt: skip
    return (
        f"- {c['condition']} ({commit}): one-way optimum [{c['one_way_x1_m']:.3f}, "
        f"{c['one_way_x2_m']:.3f}] m at {c['one_way_R_Ohm']:.0f} Ohm, {c['one_way_W']:.2f} W; "
        f"two-way optimum [{c['two_way_x1_m']:.3f}, {c['two_way_x2_m']:.3f}] m at "
        f"{c['two_way_R_Ohm']:.0f} Ohm, {c['two_way_W']:.2f} W measured "
        f"({'settled' if c['two_way_settled'] else 'not settled'}; "
        f"{c['two_way_one_way_estimate_W']:.2f} W one-way, tip {c['two_way_tip_amplitude_m']:.4f} "
        f"m, {c['two_way_frequency_hz']:.2f} Hz), {c['runs']} runs ({c['stopped']}), "
        f"{c['run_seconds'] / 60:.0f} min of runs with the designs' runs. {model} "
        f"Then {seg}{wired}.{robust}"
    )


def motion_study() -> str:
    """The default study with the rbf motion against the Laplacian's, their cost side by
    side, and the accuracy study's levels with each (compare_studies.py, compare_runs.py,
    motion_levels.py)."""
    rows = [r for r in _load("study_flag_rbf.json")["rows"] if "steps_base" in r]
    wall = _load("study_flag_wall.json")
    pair = {r["run"]: r for r in _load("mesh_motion_cost_pair.json")}
    lap, rbf = pair["pair_lap"], pair["pair_rbf"]

    def to(values):
        return f"{min(values):+.1f} to {max(values):+.1f}"

    def change(key):
        return to([r[f"{key}_change_percent"] for r in rows])

    studies = [k[:-5] for r in rows[:1] for k in r if k.startswith("acc_") and k.endswith("_same")]
    rankings = [r[f"{k}_same"] for r in rows for k in studies]
    shifts = [
        1000 * max(abs(a - b) for a, b in zip(r[f"{k}_base"], r[f"{k}_other"], strict=True))
        for r in rows
        for k in studies
    ]
    unconverged = {tag: sum(r[f"unconverged_{tag}"] for r in rows) for tag in ("base", "other")}
    acc_v = [r[k] for r in rows for k in r
             if k.startswith("acc_") and k.endswith("_voltage_change_percent")]  # fmt: skip
    lines = [
        f"- The default study with `fluid.mesh_motion: rbf` (commit {wall['commit']}), against "
        f"the Laplacian's record, {len(rows)} conditions: frequency {change('frequency_hz')} %, "
        f"tip amplitude {change('tip_amplitude_m')} %, full-coverage voltage "
        f"{change('voltage_peak_V')} %; ACC-range voltage {to(acc_v)} %; the ACC "
        f"range the same in {sum(rankings)} of {len(rankings)} rankings (the others at most "
        f"{max(shifts):.0f} mm apart); ACC within {wall['acc_within_best_percent']:g} % of "
        f"the best range in all {wall['rankings']}; {unconverged['other']} unconverged steps "
        f"in all with rbf, {unconverged['base']} with the Laplacian.",
        f"- Side by side on one machine, each on its own v15p0 limit cycle for "
        f"{lap['steps']} steps: {rbf['fluid_cpu_per_step_s']:.4f} s of pimpleFoam CPU a step "
        f"with rbf against {lap['fluid_cpu_per_step_s']:.4f} s with the Laplacian "
        f"({rbf['fluid_cpu_change_percent']:+.1f} %), {rbf['correctors_per_step']:.2f} against "
        f"{lap['correctors_per_step']:.2f} outer correctors a step.",
    ]
    levels = MEASURED / "mesh_motion_levels.json"
    if levels.exists():
        names = {"frequency_hz": "frequency", "tip_amplitude_m": "tip amplitude",
                 "voltage_peak_V": "full-coverage voltage", "tip_acc_V": "tip-study ACC voltage",
                 "length_acc_V": "length-study ACC voltage"}  # fmt: skip
        for r in _load("mesh_motion_levels.json")["rows"]:
            if "reference" not in r:
                continue
            lines.append(
                f"- {r['run']} ({r['level']}), {names[r['quantity']]}: Laplacian "
                f"{r['recorded_error_percent']:+.1f} %, rbf {r['other_error_percent']:+.1f} % "
                f"from the reference ({r['reference_how']}); rbf against Laplacian "
                f"{r['difference_percent']:+.1f} %."
            )
    return "\n".join(lines)


BLOCKS = {
    "coupling_levers": coupling_levers,
    "wired_proof": wired_proof,
    "accuracy_two_level": accuracy_two_level,
    "accuracy_rbf_table": accuracy_rbf_table,
    "accuracy_ends_table": accuracy_ends_table,
    "motion_study": motion_study,
    "designs_two_way": designs_two_way,
    "two_way_loads": two_way_loads,
    "two_way_search": two_way_search,
    "designer": designer,
    "cost_estimate": cost_estimate,
    "designs_summary": designs_summary,
    "static_motion": static_motion,
    "accuracy_linear": accuracy_linear,
    "outcome_v6": outcome_v6,
    "outcomes_study": outcomes_study,
    "accuracy_two_way": accuracy_two_way,
    "accuracy_summary": accuracy_summary,
    "level_rule": level_rule,
    "accuracy_table": accuracy_table,
    "step_end": step_end,
    "study_rankings": study_rankings,
    "study_summary": study_summary,
    "study_table": study_table,
    "turek_hron": turek_hron,
}


#: the documents' line width: a generated paragraph or list item is wrapped to it
WIDTH = 100


def wrapped(body: str) -> str:
    """A block's text with its paragraphs and list items wrapped to ``WIDTH`` (a list
    item's lines after the first indented by two); tables and blank lines stay."""
    lines = []
    for line in body.split("\n"):
        if len(line) <= WIDTH or line.startswith("|"):
            lines.append(line)
        elif line.startswith("- "):
            lines += textwrap.wrap(line, WIDTH, subsequent_indent="  ", break_on_hyphens=False)
        else:
            lines += textwrap.wrap(line, WIDTH, break_on_hyphens=False)
    return "\n".join(lines)


def refreshed(text: str) -> tuple[str, list[str]]:
    """The text with every block rewritten, and the names of the blocks that changed."""
    stale = []

    def fill(m: re.Match) -> str:
        name = m.group("name")
        if name not in BLOCKS:
            raise KeyError(f"unknown measured block '{name}' (known: {', '.join(BLOCKS)})")
        body = wrapped(BLOCKS[name]()) + "\n"
        if body != m.group("body"):
            stale.append(name)
        return m.group(1) + body + m.group(4)

    return BLOCK.sub(fill, text), stale


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="only report stale blocks (exit 1)")
    args = ap.parse_args(argv)
    stale_all = []
    for doc in DOCUMENTS:
        path = ROOT / doc
        if not path.exists():
            continue
        new, stale = refreshed(path.read_text())
        stale_all += [f"{doc}: {name}" for name in stale]
        if stale and not args.check:
            path.write_text(new)
    if stale_all:
        verb = "stale (run python -m benchmarks.doc_numbers)" if args.check else "rewritten"
        print("\n".join(f"{s}: {verb}" for s in stale_all))
        return 1 if args.check else 0
    print("every measured block matches its record")
    return 0


if __name__ == "__main__":
    sys.exit(main())
