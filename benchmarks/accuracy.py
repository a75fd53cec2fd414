"""The accuracy study's table and figure: how far each run's answers are from the best
available, and what each run cost.

    python benchmarks/accuracy.py results/accuracy --out benchmarks/measured/accuracy [--mesh]

Runs are the conditions of ``config/accuracy.yaml``: ``<branch>_<level>`` (mesh levels at
their own step), ``<branch>_<level>_dt2`` / ``_dth`` (the level's step doubled / halved),
``<branch>_<level>_cont`` (the level's limit cycle warm-started with nothing changed:
the control) and ``<branch>_<lever>`` (one parameter changed on the coarse limit cycle).
For every
run: frequency, tip amplitude, the full-coverage peak voltage, the ACC range and its
voltage in both studies, steps, wall time and core-seconds per simulated period, and
with ``--mesh`` the worst mesh quality of every written time (checkMesh).

Errors, per branch: a mesh level against the finest level run, or against a Richardson
extrapolation when three consecutive levels converge monotonically with an observed
order between 0.5 and 4 (the record says which and the order); a step or lever against
the control of its source (what the continuation alone moves), else the run it was
changed from. Writes
<out>_runs.{json,csv}, <out>_runs.md (the table) and <out>_pareto.png.
"""

from __future__ import annotations

import argparse
import json
import math
import re
from pathlib import Path

from rows import write_rows
from study_cost import condition_row

#: mesh levels in order; each has twice the cells of the one before (sqrt 2 a direction)
LEVELS = ("coarse", "medium", "fine", "finer", "finest")
RATIO = math.sqrt(2.0)
QUANTITIES = ("frequency_hz", "tip_amplitude_m", "voltage_peak_V", "tip_acc_V", "length_acc_V")
LABELS = {
    "frequency_hz": "frequency",
    "tip_amplitude_m": "tip amplitude",
    "voltage_peak_V": "full-coverage voltage",
    "tip_acc_V": "ACC-range voltage (tip study)",
    "length_acc_V": "ACC-range voltage (length study)",
}
NAME = re.compile(r"^(?P<branch>[a-z])_(?P<rest>.+)$")


def _kind(rest: str) -> tuple[str, str | None]:
    """("level", level) for a mesh level, ("step", level) for its step halved or doubled,
    ("warm", level) for the level warm-started from a coarser one's limit cycle (its bias
    against the level from rest), ("lever", None) for anything else."""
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


def run_rows(study_dir: Path, mesh: bool) -> list[dict]:
    rows = []
    for cond in sorted(p for p in study_dir.iterdir() if p.is_dir()):
        m = NAME.match(cond.name)
        row = condition_row(cond, mesh) if m else None
        if row is None or "frequency_hz" not in row:
            continue
        kind, level = _kind(m["rest"])
        row.update(branch=m["branch"], kind=kind, level=level or "coarse")
        for study in ("tip", "length"):
            path = cond / f"acc/{study}/choice_{study}.json"
            if path.exists():
                ch = json.loads(path.read_text())["chosen"]
                row.update({f"{study}_acc_x1_m": ch["x1_m"], f"{study}_acc_x2_m": ch["x2_m"],
                            f"{study}_acc_V": ch["peak_voltage_V"]})  # fmt: skip
        periods = row.get("periods_simulated") or 0.0
        if periods > 0:
            row["wall_per_period_s"] = row["wall_of_steps_s"] / periods
            if "job_cpu_s" in row:
                row["core_s_per_period"] = row["job_cpu_s"] / periods
        summary = cond / "fsi/summary.json"
        row["cells"] = json.loads(summary.read_text()).get("cells") if summary.exists() else None
        scene = json.loads((cond / "scene.json").read_text())
        row.update(cells_along_beam=scene["fluid"].get("cells_along_beam"),
                   mesh=scene["fluid"]["mesh"], dt_s=scene["fluid"]["dt"])  # fmt: skip
        rows.append(row)
    return rows


def two_way_rows(study_dir: Path) -> list[dict]:
    """Each two-way range run of the study beside the one-way voltage of the same range
    (the ranking's row): what one-way evaluation leaves out."""
    import csv

    rows = []
    for summary in sorted(study_dir.glob("*/ranges/*/*/summary.json")):
        cond, study, name = summary.parts[-5], summary.parts[-3], summary.parts[-2]
        s = json.loads(summary.read_text())
        rng, lco = s.get("range") or {}, s.get("lco") or {}
        if "same_run_as" in rng or lco.get("voltage_peak_V") is None:
            continue
        x1, x2 = json.loads((summary.parent / "scene.json").read_text())["circuit"]["electrode"]
        rng = {"x1_m": x1, "x2_m": x2}
        ranking = study_dir / cond / f"acc/{study}/ranking_{study}.csv"
        if not ranking.exists():
            continue
        with open(ranking, newline="") as f:
            table = list(csv.DictReader(f))
        one = min(table, key=lambda r: abs(float(r["x1_m"]) - rng["x1_m"])
                  + abs(float(r["x2_m"]) - rng["x2_m"]))  # fmt: skip
        one_v = float(one["peak_voltage_V"])
        rows.append({
            "condition": cond, "study": study, "range": name, "x1_m": rng["x1_m"],
            "x2_m": rng["x2_m"], "two_way_V": lco["voltage_peak_V"], "one_way_V": one_v,
            "two_way_over_one_way_percent": 100.0 * (lco["voltage_peak_V"] / one_v - 1.0),
            "settled": s.get("stopped") == "limit cycle", "wall_s": s.get("seconds"),
        })  # fmt: skip
    return rows


def richardson(values: list[float]) -> tuple[float, float] | None:
    """(extrapolated value, observed order) of three levels refined by RATIO, when they
    converge monotonically with an order in [1, 4]; else None. Below first order the
    levels are not in the asymptotic range of a second-order discretisation, and the
    extrapolation (a correction of 1 / (RATIO**p - 1), 4.4 times the last difference at
    p = 0.5) says more about the order than about the limit."""
    q1, q2, q3 = values
    if q2 == q3 or q1 == q2:
        return None
    ratio = (q1 - q2) / (q2 - q3)
    if ratio <= 1.0:
        return None
    order = math.log(ratio) / math.log(RATIO)
    if not 1.0 <= order <= 4.0:
        return None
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
            out[(branch, q)] = ref
    return out


def with_errors(rows: list[dict]) -> tuple[list[dict], dict]:
    refs = references(rows)
    by_name = {r["condition"]: r for r in rows}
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
        finest = [x for x in rows if x["branch"] == r["branch"] and x["kind"] == "level"]
        finest = max(finest, key=lambda x: LEVELS.index(x["level"])) if finest else None
        if finest is not None and finest is not r:  # beside the reference: the finest run
            for q in QUANTITIES:
                if r.get(q) is not None and finest.get(q):
                    r[f"{q}_vs_finest_percent"] = 100.0 * (r[q] / finest[q] - 1.0)
        for study in ("tip", "length"):
            if finest is not None and f"{study}_acc_x1_m" in r and f"{study}_acc_x1_m" in finest:
                shift = max(abs(r[f"{study}_acc_x1_m"] - finest[f"{study}_acc_x1_m"]),
                            abs(r[f"{study}_acc_x2_m"] - finest[f"{study}_acc_x2_m"]))  # fmt: skip
                r[f"{study}_acc_shift_mm"] = 1000.0 * shift
    return rows, {f"{b}:{q}": v for (b, q), v in refs.items()}


def table(rows: list[dict]) -> str:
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


def pareto_figure(rows: list[dict], path: Path, default: str = "coarse") -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    qs = ("frequency_hz", "tip_amplitude_m", "voltage_peak_V", "tip_acc_V")
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.5))
    for ax, q in zip(axes.flat, qs, strict=True):
        for branch, marker in (("f", "o"), ("s", "s")):
            pts = []
            for r in rows:
                key = f"{q}_error_percent" if r["kind"] == "level" else f"{q}_change_percent"
                if r["branch"] != branch or not r.get("core_s_per_period"):
                    continue
                if r.get(key) is None and not (r["kind"] == "level" and r.get(q) is not None):
                    continue
                # a reference level (no error of its own) sits on the floor of the axis
                err = max(abs(r[key]), 1e-3) if r.get(key) is not None else 1e-3
                pts.append((r["core_s_per_period"], err, r))
                ax.scatter(r["core_s_per_period"], err, marker=marker,
                           color="C3" if r["kind"] == "level" and r["level"] == default
                           else ("C0" if r["kind"] == "level" else "C7"), zorder=3)  # fmt: skip
                ax.annotate(r["condition"], (r["core_s_per_period"], err), fontsize=6,
                            xytext=(3, 2), textcoords="offset points")  # fmt: skip
            levels = sorted((p for p in pts if p[2]["kind"] == "level"), key=lambda p: p[0])
            front, best = [], math.inf
            for c, e, _ in levels:  # the cheapest run at each error level
                if e < best:
                    front.append((c, e))
                    best = e
            if len(front) > 1:
                ax.plot(*zip(*front, strict=True), "-", color="C0", lw=1)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("core-seconds per simulated period")
        ax.set_ylabel("|error| or |change| (%)")
        ax.set_title(LABELS[q], fontsize=10)
        ax.grid(alpha=0.3, which="both")
    fig.suptitle("Accuracy against cost: mesh levels (blue; the default level red, the "
                 "reference level on the axis floor, the Pareto front a line),\nsteps and "
                 "levers against their control (grey); circles the fast branch, squares "
                 "the slow one", fontsize=9)  # fmt: skip
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("study_dir", type=Path, help="results/accuracy")
    ap.add_argument("--out", required=True, help="output path without extension")
    ap.add_argument("--mesh", action="store_true", help="checkMesh every written time")
    args = ap.parse_args(argv)
    rows, refs = with_errors(run_rows(args.study_dir, args.mesh))
    if not rows:
        ap.exit(1, f"{args.study_dir}: no finished accuracy run (no <branch>_<run>/fsi)\n")
    write_rows(f"{args.out}_runs", rows)
    write_rows(f"{args.out}_two_way", two_way_rows(args.study_dir))
    Path(f"{args.out}_references.json").write_text(json.dumps(refs, indent=1) + "\n")
    Path(f"{args.out}_runs.md").write_text(table(rows) + "\n")
    pareto_figure(rows, Path(f"{args.out}_pareto.png"))
    print(table(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
