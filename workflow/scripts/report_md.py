"""The study's readable report, results/report.md: tables and figures, no JSON.

Written from whatever the study has produced, so that a run with --keep-going that
lost some conditions still reports the others and says why each missing one failed.

Usage (the report rule; the workflow's onerror handler adds --incomplete and writes
results/report.incomplete.md instead, so that a rerun still builds the real one):
    python report_md.py --results R --name N --studies tip length --conditions A B ...
"""

import argparse
import json
from pathlib import Path

from accuracy_text import (  # beside this script: its folder is on the path
    level_rules_text,
    level_voltage_errors,
    nearest_branch,
    with_error,
)

from acc.designs import best_wired, pick_design
from peh_io import RunFolder, read_benchmark, read_csv, write_bytes, write_text


def fmt(v, spec=".4g"):
    if v in (None, ""):
        return "-"
    try:
        return format(float(v), spec)
    except ValueError:
        return str(v)


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return lines + [""]


def rng(a, b):
    return f"[{fmt(a, '.3f')}, {fmt(b, '.3f')}]"


def failure(logs, study_dir, cond):
    """Why a condition is missing: a run its cap ended before its limit cycle (with links
    to the history it kept), its failed job's own words, or where it stopped."""
    run = RunFolder(study_dir / cond / "fsi")
    u = run.read_unsettled()
    if u is not None:
        rel = f"{study_dir.name}/{cond}/fsi"
        return (
            f"{u['reason'][:240]}; tip and voltage history: [figure]({rel}/{u['figure']}), "
            f"[record]({rel}/{u['npz']})"
        )
    for name in ("fsi.log", "beam.log", "check_scene.log"):
        log = logs / cond / name
        lines = [ln for ln in log.read_text().splitlines() if ln.strip()] if log.exists() else []
        said = [ln for ln in lines if "rror" in ln or "diverge" in ln or "limit cycle" in ln]
        if said or lines:
            return (said or lines)[-1][:300]
    latest = run.latest_checkpoint()
    if latest is not None:
        return f"stopped at t = {latest[0]:g} s (interrupted); the same command resumes there"
    return "not run"


def level_error(accuracy, level):
    """One line per branch: the accuracy study's errors of this level's runs."""
    lines = []
    for r in accuracy:
        if r.get("kind") == "level" and r.get("level") == level:
            errs = [r.get(f"{q}_error_percent") for q in ("frequency_hz", "tip_amplitude_m",
                                                          "voltage_peak_V")]  # fmt: skip
            if all(e is not None for e in errs):
                lines.append(
                    f"{r['condition']}: frequency {errs[0]:+.1f} %, tip amplitude "
                    f"{errs[1]:+.1f} %, full-coverage voltage {errs[2]:+.1f} %"
                )
    return lines


#: the report's accuracy section when the config names no accuracy record
NO_ACCURACY_RECORD = (
    "Expected error of this study's level{level}: unknown. The study measures no "
    "convergence of its own and its config names no accuracy study's record "
    "(`accuracy_record:`, an `accuracy_runs.json` of `config/accuracy.yaml`'s study) "
    "to quote."
)


#: the voltages whose reference :func:`reference_text` names
VOLTAGES = ("voltage_peak_V", "tip_acc_V", "length_acc_V")


def reference_text(record) -> str:
    """What the accuracy record's errors are measured against (its
    ``<name>_references.json``, beside ``<name>_runs.json``), per branch, for the
    voltages; '' without that file. A finest level is not itself converged: an error
    against it is smaller than the error against the converged value."""
    if record is None:
        return ""
    path = Path(record).with_name(Path(record).name.removesuffix("_runs.json")
                                  + "_references.json")  # fmt: skip
    if not path.exists():
        return ""
    refs = json.loads(path.read_text())
    by_branch = {}
    for key, ref in refs.items():
        branch, _, quantity = key.partition(":")
        if quantity in VOLTAGES:
            by_branch.setdefault(branch, []).append(ref)
    said = []
    for branch, got in sorted(by_branch.items()):
        orders = [r["order"] for r in got if "order" in r]
        finest = sorted({r["how"] for r in got if "order" not in r})
        parts = [f"a Richardson value (observed order {min(orders):.2f}-{max(orders):.2f})"
                 ] if orders else []  # fmt: skip
        said.append(f"{branch}: against " + " or ".join(parts + [f"the {h}" for h in finest]))
    text = f"The voltages' errors are measured by branch ({'; '.join(said)})."
    if any("order" not in r for got in by_branch.values() for r in got):
        text += (" A finest level is itself not converged: on levels that converge "
                 "monotonically an error against it understates the error.")  # fmt: skip
    return text


def expected_error_note(errors, study, level, reference=""):
    """The sentence under a summary table: where its one-way voltages' bracketed errors
    come from (and, ``reference``, against what: :func:`reference_text`), or why there
    are none."""
    if not level:
        return "The study names no accuracy level: its voltages' expected error is unknown."
    have = {b: e for b, e in errors.items() if e.get(study) is not None}
    if not have:
        return (f"Expected error of these voltages at the `{level}` level: unknown (no "
                "accuracy record of this study names it; see Accuracy).")  # fmt: skip
    runs = ", ".join(f"{e['run']} at {e['frequency_hz']:.1f} Hz ({e[study]:+.1f} %)"
                     for e in have.values())  # fmt: skip
    return (
        f"In brackets, each one-way voltage's expected error at the `{level}` level: "
        "the accuracy study's error of its ACC-range voltage in this study, on the "
        f"branch nearest the condition's frequency ({runs}); negative: the value is "
        "low. The two-way voltages' own mesh error is not measured (they run on the "
        "same mesh)." + (f" {reference}" if reference else "")
    )


def accuracy_section(accuracy, record, results, level, reference=""):
    """The accuracy study's figure and table, from the record the config names (glue:
    the numbers are that record's); ``reference``: :func:`reference_text` of it."""
    # the record's own figure: <name>_runs.json beside <name>_pareto.png
    figure = record.with_name(record.name.removesuffix("_runs.json") + "_pareto.png")
    L = ["## Accuracy", ""]
    if level:
        errs = level_error(accuracy, level)
        L += [f"Expected error of this study's level (`{level}`), from the accuracy study "
              "(`config/accuracy.yaml`) against its reference level: "
              + ("; ".join(errs) if errs else "not measured yet") + "."
              + (f" {reference}" if reference else ""), ""]  # fmt: skip
        # the default level's rule, and the precise level's: what 1 % costs
        for text in level_rules_text(accuracy):
            L += [text, ""]
    if figure.exists():
        write_bytes(results / figure.name, figure.read_bytes())
        L += [f"![accuracy against cost]({figure.name})", "",
              "*Each point one run of the accuracy study: its error (mesh levels, against "
              "the finest level or a Richardson value) or its change (a step or lever, "
              "against the same warm start with nothing changed) against its cost in "
              "core-seconds per simulated period; the line is the Pareto front of the "
              "mesh levels, red the default level; circles the fast branch, squares the "
              "slow one.*", ""]  # fmt: skip
    body = []
    for r in accuracy:
        key = "error" if r.get("kind") == "level" else "change"
        cells = [fmt(r.get(f"{q}_{key}_percent"), "+.2f") for q in
                 ("frequency_hz", "tip_amplitude_m", "voltage_peak_V", "tip_acc_V")]  # fmt: skip
        body.append([r["condition"], r.get("kind", ""), fmt(r.get("frequency_hz"), ".3f"),
                     fmt(r.get("tip_amplitude_m"), ".4f"), fmt(r.get("voltage_peak_V"), ".2f"),
                     *cells, fmt(r.get("core_s_per_period"), ".0f")])  # fmt: skip
    L += table(["run", "kind", "f (Hz)", "tip amp. (m)", "V full", "f %", "tip %", "V full %",
                "V ACC %", "core-s / period"], body)  # fmt: skip
    return L


def cost_rows(study_dir, conditions, kinds):
    rows = []
    for cond in conditions:
        d = study_dir / cond
        s = RunFolder(d / kinds[cond]).read_summary()
        if s is None:
            continue
        bench = sorted((d / "benchmarks").glob("*.tsv")) if (d / "benchmarks").is_dir() else []
        jobs = {b.stem: read_benchmark(b)["s"] for b in bench}  # each rule's last job
        c = s.get("coupling", {})
        parts = [c.get(k, 0.0) for k in ("seconds_fluid", "seconds_beam", "seconds_exchange")]
        total = sum(parts) or 1.0
        rows.append(
            [
                cond,
                # every step of the record, over all attempts of a resumed run (the job's
                # own time is its last attempt's)
                fmt(total + c.get("seconds_accelerator", 0.0), ".0f") if c else "-",
                fmt(jobs.get("fsi", jobs.get("beam")), ".0f"),
                fmt(sum(v for k, v in jobs.items() if k.startswith("range_")), ".0f"),
                fmt(s.get("end_time"), ".3f"),
                fmt(s.get("lco", {}).get("steady_periods"), "d")
                if s.get("lco", {}).get("reached")
                else "-",
                fmt(c.get("iterations_mean"), ".2f"),
                fmt(c.get("outer_correctors_mean"), ".2f"),
                " / ".join(f"{100 * p / total:.0f}" for p in parts) if c else "-",
            ]
        )
    return rows


def robust_section(rr):
    L = [
        "### One design for every condition (one-way, from the same psi fields)",
        "",
        "Exact over every pair of the 581 stations; for power the load is continuous, for "
        "voltage it is the study's. Power and load are for the scene's `beam.width` (the "
        "paper's plane model: 1 m): the power scales with the width, the optimal R with "
        "its inverse.",
        "",
    ]
    for objective, unit in (("power", "W"), ("voltage", "V")):
        for goal in ("worst_case", "mean"):
            g = [r for r in rr if r["goal"] == goal and r.get("objective", "power") == objective]
            if not g:
                continue
            L += [
                f"Best {goal.replace('_', '-')} {objective}: electrode "
                f"{rng(g[0]['x1_m'], g[0]['x2_m'])} m with R = {fmt(g[0]['R_Ohm'], '.3g')} Ohm.",
                "",
            ]
            L += table(
                ["condition", f"{objective} ({unit})", f"own best ({unit})", "loss (%)"],
                [[r["condition"], fmt(r["value"], ".3g"), fmt(r["own_best"], ".3g"),
                  fmt(r["loss_percent"], ".1f")] for r in g],
            )  # fmt: skip
    return L


def design_section(study_dir, name, conditions):
    """The design map: per condition the voltage and power optima, the power criterion,
    segmented electrodes and what the study's ACC choice leaves."""
    found = {c: json.loads((study_dir / c / "designs.json").read_text())
             for c in conditions if (study_dir / c / "designs.json").exists()}  # fmt: skip
    if not found:
        return []
    robust = study_dir / "robust.csv"
    loss = {}
    if robust.exists():
        loss = {r["condition"]: float(r["loss_percent"]) for r in read_csv(robust)
                if r.get("objective") == "power" and r["goal"] == "worst_case"}  # fmt: skip
    L = [
        "## Design map (one-way: upper estimates of the power, beyond the paper's question)",
        "",
        f"![design map]({name}/design_map.png)",
        "",
        "Left: each condition at its (v, rho), circles for the fast flutter branch "
        "(22-25 Hz), squares for the slow one (13-17 Hz), coloured by the power of its "
        "power-optimal range and load. Right: along the flag, per condition, the voltage "
        "optimum at the study's load, the power optimum and the best three segments on "
        "their own loads; dashed and dotted: the robust range (worst case, mean).",
        "",
        "Per condition (power in W, for the scene's width): the voltage optimum at the "
        "study's load over every station pair; the power optimum over every "
        "station pair and a continuous load; the power criterion (max A^2 / (x2 - x1) "
        "from psi alone; A the rotation difference's amplitude); what the study's ACC "
        "choice (tip study) harvests at the study's load and at its own best load; the "
        "best 3 segments on their own loads (exact on the stations), and in parallel and "
        "in series on one load (the best found, and how far below its proven bound: the "
        "phase search's, or with `designs.prove` the proof's, within its tolerance, "
        "minutes a condition); what the robust worst-case power design loses here.",
        "",
    ]
    body = []
    for c, d in found.items():
        rows = d["designs"]
        if not rows:  # a flag that does not flutter harvests nothing, whatever the design
            said = d.get("outcome") or "no design"
            body.append([c, "-", said, said, "0" if said == "no flutter" else "-"] + ["-"] * 6)
            continue
        po = pick_design(rows, "power optimum")
        vo = pick_design(rows, "voltage optimum")
        pc = pick_design(rows, "power criterion")
        tip = pick_design(rows, "ACC tip study")
        sep = pick_design(rows, "segmented", "separate", 3)
        best_w = best_wired(rows, 3)
        gap = (100.0 * (1 - best_w["power_W"] / best_w["upper_bound_W"])) if best_w else None
        same = pc and pc["x1_m"] == po["x1_m"] and pc["x2_m"] == po["x2_m"]
        tip_own = 100 * tip["power_at_own_best_load_W"] / po["power_W"] if tip else None
        pc_text = "same" if same else "-"
        if pc and not same:
            pc_text = f"{rng(pc['x1_m'][0], pc['x2_m'][0])}: {pc['of_power_optimum_percent']:.1f} %"
        sep_text = (
            f"{sep['power_W']:.3g} (+{sep['gain_over_single_percent']:.0f} %)" if sep else "-"
        )
        body.append([
            c, f"{1.0 / d['period_s']:.1f}",
            f"{rng(vo['x1_m'][0], vo['x2_m'][0])}, {fmt(vo['peak_voltage_V'], '.3g')} V",
            f"{rng(po['x1_m'][0], po['x2_m'][0])}, {fmt(po['R_Ohm'][0], '.3g')} Ohm",
            fmt(po["power_W"], ".3g"),
            pc_text,
            f"{tip['of_power_optimum_percent']:.2g} / {tip_own:.0f} %" if tip else "-",
            sep_text,
            (f"{best_w['wiring']}, {best_w['segments']} seg.: "
             f"+{fmt(best_w['gain_over_single_percent'], '.1f')} %" if best_w else "-"),
            fmt(gap, ".1f"),
            fmt(loss.get(c), ".1f"),
        ])  # fmt: skip
    L += table(
        ["condition", "f (Hz)", "voltage optimum", "power optimum", "power (W)",
         "power criterion",
         "ACC tip choice: at study load / own load", "3 segments, own loads (W)",
         "best on one load", "its bound gap (%)", "robust design's loss (%)"],
        body,
    )  # fmt: skip
    return L


def two_way_section(study_dir, conditions):
    """The two-way power optimum of each searched condition beside its one-way estimate,
    every run of the search, and the energy balance fitted on its load step."""
    found = {c: json.loads(p.read_text()) for c in conditions
             if (p := study_dir / c / "two_way_search/search.json").exists()}  # fmt: skip
    # (each searched condition's robust.json beside it: the study's robust design two-way)
    if not found:
        return []
    L = [
        "## Power designs two-way (measured)",
        "",
        "One-way, the circuit does not act back on the flag: its power is an upper "
        "estimate, and at the loads a power design chooses the circuit damps the flutter. "
        "Per searched condition: the one-way power optimum (range, load, power), the "
        "best design of the two-way search (coupled runs, each warm-started from the "
        "nearest finished one: the load by Brent's method in log R on the one-way "
        "optimum's range, the short list's other ranges, then the range and load moved "
        "while a move gains) with its measured power and its one-way estimate, and the "
        "energy balance P2 = P1 (1 - P1 / Pc - sigma g) fitted on the load step's runs: "
        "its largest error on the runs it was not fitted to, and its own optimum.",
        "",
    ]
    body = []
    for c, d in found.items():
        best, one, model = d.get("best"), d.get("one_way_optimum"), d.get("model")
        if best is None:
            body.append([c, "-", "-", d.get("outcome") or "the flutter died in every run"]
                        + ["-"] * 6)  # fmt: skip
            continue
        body.append([
            c,
            f"{rng(one['x1_m'], one['x2_m'])}, {fmt(one['R_Ohm'], '.3g')} Ohm",
            fmt(one["one_way_W"], ".3g"),
            f"{rng(best['x1_m'], best['x2_m'])}, {fmt(best['R_Ohm'], '.3g')} Ohm",
            f"{fmt(best['two_way_power_W'], '.3g')} "
            + ("(settled)" if best["steady"] else "(not settled)"),
            fmt(best["one_way_W"], ".3g"),
            f"{fmt(best['tip_amplitude_m'], '.3f')} m, {fmt(best['frequency_hz'], '.3g')} Hz",
            f"{len(d['runs'])}, {d['stopped']}, {d['run_seconds'] / 60:.0f} min",
            fmt(model and model.get("max_abs_error_percent"), ".1f"),
            (f"{rng(model['optimum']['x1_m'], model['optimum']['x2_m'])}, "
             f"{fmt(model['optimum']['R_Ohm'], '.3g')} Ohm, "
             f"{fmt(model['optimum']['two_way_W'], '.3g')} W" if model and "optimum" in model
             else (f"not fitted: {model['not_fitted']}" if model else "-")),
        ])  # fmt: skip
    L += table(
        ["condition", "one-way optimum", "one-way (W)", "two-way optimum",
         "two-way (W, measured)", "its one-way estimate (W)", "tip, f", "runs",
         "model error (%)", "model's optimum"],
        body,
    )  # fmt: skip
    for c in found:
        path = study_dir / c / "two_way_search/robust.json"
        rob = json.loads(path.read_text()) if path.exists() else {}
        if "power_W" in rob:
            L += [f"`{c}`: the study's robust power design {rng(rob['x1_m'], rob['x2_m'])} at "
                  f"{fmt(rob['R_Ohm'], '.3g')} Ohm, two-way: {fmt(rob['power_W'], '.3g')} W "
                  f"({'settled' if rob['steady'] else 'not settled'}; "
                  f"{fmt(rob['one_way_W'], '.3g')} W one-way), {rob['loss_percent']:.1f} % "
                  f"below the condition's own two-way optimum "
                  f"({fmt(rob['own_two_way_optimum_W'], '.3g')} W).", ""]  # fmt: skip
    for c, d in found.items():
        for key in ("segmented", "wired"):
            seg = d.get(key)
            if not seg:
                continue
            if seg.get("one_electrode"):
                L += [f"`{c}`: the one-way best single-load wiring is one electrode "
                      f"({rng(seg['design']['x1_m'][0], seg['design']['x2_m'][0])}): no split "
                      f"of it pays one-way, so the search's own runs cover it.", ""]  # fmt: skip
                continue
            ends = ", ".join(rng(a, b) for a, b in zip(seg["design"]["x1_m"], seg["design"]["x2_m"],
                                                       strict=True))  # fmt: skip
            top = seg["best"]
            said = ("the flutter died at every load tried" if top is None else
                    f"{fmt(top['two_way_power_W'], '.3g')} W two-way at its loads "
                    f"x{top['load_factor']:.3g} ({fmt(top['one_way_W'], '.3g')} W one-way), "
                    f"{seg['gain_over_single_percent']:+.0f} % against the one range's "
                    f"{fmt(seg['single_two_way_W'], '.3g')} W two-way")  # fmt: skip
            what = (f"{seg['design']['segments']} segments on their own loads"
                    if key == "segmented" else
                    f"single-load wiring ({seg['design']['wiring']}, "
                    f"{seg['design']['segments']} segments on one load)")  # fmt: skip
            L += [f"`{c}`: the one-way best {what} ({ends}, "
                  f"{fmt(seg['design']['power_W'], '.3g')} W one-way, "
                  f"{seg['design']['gain_over_single_percent']:+.0f} % one-way): {said}; "
                  f"{len(seg['runs'])} runs, {seg['stopped']}.", ""]  # fmt: skip
    for c, d in found.items():
        if not d["runs"]:
            continue
        L += [f"Every run of `{c}` (two-way power measured, one-way power estimated):", ""]
        L += table(
            ["run", "step", "range (m)", "R (Ohm)", "two-way (W)", "one-way (W)",
             "settled", "tip (m)", "f (Hz)", "from"],
            [[r["name"], r["stage"], rng(r["x1_m"], r["x2_m"]), fmt(r["R_Ohm"], ".4g"),
              fmt(r["two_way_power_W"], ".4g"), fmt(r["one_way_W"], ".4g"),
              "yes" if r["steady"] else "no", fmt(r["tip_amplitude_m"], ".3f"),
              fmt(r["frequency_hz"], ".4g"), r["warm_from"] or "limit cycle"]
             for r in d["runs"]],
        )  # fmt: skip
    return L


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", required=True)
    ap.add_argument("--name", required=True)
    ap.add_argument("--studies", nargs="+", required=True)
    ap.add_argument("--conditions", nargs="+", required=True)
    ap.add_argument(
        "--kinds", nargs="+", required=True, help="each condition's run folder: fsi or beam"
    )
    ap.add_argument("--logs", default="logs")
    ap.add_argument("--out", default=None, help="the report (default RESULTS/report.md)")
    ap.add_argument("--level", default=None, help="the study's accuracy level")
    ap.add_argument(
        "--accuracy",
        default=None,
        help="an accuracy study's record (accuracy_runs.json) the config names "
        "(accuracy_record:); without it the study's expected error is unknown",
    )
    ap.add_argument(
        "--incomplete",
        action="store_true",
        help="the study stopped with failures: write results/report.incomplete.md",
    )
    args = ap.parse_args()
    results = Path(args.results)
    study_dir = results / args.name
    logs = Path(args.logs) / args.name
    out = Path(args.out) if args.out else results / "report.md"
    incomplete = out.with_name(out.stem + ".incomplete.md")
    accuracy = json.loads(Path(args.accuracy).read_text()) if args.accuracy else None
    done = [
        c
        for c in args.conditions
        if all((study_dir / c / f"acc/{s}/choice_{s}.json").exists() for s in args.studies)
    ]
    failed = [c for c in args.conditions if c not in done]
    L = [f"# peh-acc: study `{args.name}`", ""]
    L += [
        f"{len(done)} of {len(args.conditions)} conditions complete."
        + (f" Failed or missing: {', '.join(failed)}." if failed else ""),
        "",
    ]
    # each branch's expected voltage errors at the study's level, for every study's table
    errors = level_voltage_errors(accuracy or [], args.level) if args.level else {}
    reference = reference_text(args.accuracy)
    for study in args.studies:
        path = study_dir / f"summary_{study}.csv"
        rows = read_csv(path) if path.exists() else None
        L += [f"## Study `{study}`", ""]
        if rows is None and done:
            # the gather did not run (a condition failed): the same rows, of the
            # conditions that finished, from their own records
            from gather import summary_rows

            rows = summary_rows(done, dict(zip(args.conditions, args.kinds, strict=True)),
                                study, study_dir)  # fmt: skip
            L += ["The study's gather did not run (see the failed conditions below); the "
                  "conditions that finished, from their own records:", ""]  # fmt: skip
        if rows is None:
            L += ["(no summary: no condition finished; see the failures below)", ""]
        else:
            two = any(r.get("acc_two_way_V") for r in rows)
            head = [
                "condition",
                "f (Hz)",
                "tip amp. (m)",
                "ACC range (m)",
                "ACC V",
                "best range (m)",
                "best V",
                "exact optimum (m)",
                "exact V",
                "ACC / best",
                "ACC optimal R (Ohm)",
            ] + (["ACC two-way V", "best two-way V"] if two else [])
            body = []
            for r in rows:
                g = r.get
                still = (g("note") or "").startswith("no flutter")
                branch = None if still else nearest_branch(errors, g("frequency_Hz"))
                err = branch.get(study) if branch else None
                line = [
                    r["condition"],
                    fmt(g("frequency_Hz"), ".2f"),
                    fmt(g("tip_amplitude_m"), ".3f"),
                    g("note") if still else rng(g("acc_x1_m"), g("acc_x2_m")),
                    with_error(fmt(g("acc_peak_V"), ".3g"), err),
                    "-" if still else rng(g("best_x1_m"), g("best_x2_m")),
                    with_error(fmt(g("best_peak_V"), ".3g"), err),
                    "-" if still else rng(g("exact_x1_m"), g("exact_x2_m")),
                    with_error(fmt(g("exact_peak_V"), ".3g"), err),
                    fmt(g("acc_over_best"), ".3f"),
                    fmt(g("acc_optimal_R_Ohm"), ".3g"),
                ]
                if two:
                    line += [
                        fmt(r.get("acc_two_way_V"), ".3g"),
                        fmt(r.get("best_two_way_V"), ".3g"),
                    ]
                body.append(line)
            L += table(head, body)
            # a load the table leaves out says why (the record's note, e.g. a motion
            # steady in displacement but not in rate, which small loads follow)
            L += [f"- {r['condition']}: no ACC optimal R: {r['note']}" for r in rows
                  if r.get("note") and r.get("acc_optimal_R_Ohm") in (None, "")
                  and not r["note"].startswith("no flutter")]  # fmt: skip
            L += [expected_error_note(errors, study, args.level, reference), ""]
        robust = study_dir / "robust.csv"
        if study == args.studies[0] and robust.exists():
            L += robust_section(read_csv(robust))
    L += design_section(study_dir, args.name, done)
    L += two_way_section(study_dir, done)
    L += ["## Conditions", ""]
    for c in done:
        d = study_dir / c
        L += [f"### {c}", ""]
        for study in args.studies:
            L += [f"![ranking {study}]({args.name}/{c}/acc/{study}/ranking_{study}.png)", ""]
        for pic in ("voltage", "psi", "snapshots", "flow"):
            if (d / f"figures/{pic}.png").exists():
                L += [f"![{pic}]({args.name}/{c}/figures/{pic}.png)", ""]
    L += ["## Cost", ""]
    L += table(
        [
            "condition",
            "full run: its steps (s)",
            "full run: last job (s)",
            "range runs (s)",
            "simulated to (s)",
            "steady periods",
            "iterations / step",
            "correctors / step",
            "fluid / beam / exchange (%)",
        ],
        cost_rows(study_dir, args.conditions, dict(zip(args.conditions, args.kinds, strict=True))),
    )
    if failed:
        L += ["## Failed conditions", ""]
        L += table(
            ["condition", "reason (end of its log)"],
            [[c, failure(logs, study_dir, c).replace("|", "/")] for c in failed],
        )
    if accuracy is not None:
        L += accuracy_section(accuracy, Path(args.accuracy), results, args.level, reference)
    else:
        L += [
            "## Accuracy",
            "",
            NO_ACCURACY_RECORD.format(level=f" (`{args.level}`)" if args.level else ""),
            "",
        ]
    if args.incomplete:
        # not the workflow's target: a rerun must still see the report as missing
        out = incomplete
    else:
        incomplete.unlink(missing_ok=True)
    write_text(out, "\n".join(L) + "\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
