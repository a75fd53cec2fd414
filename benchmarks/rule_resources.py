"""Runtime and memory of each rule of a study, from its jobs' ``benchmark:`` files.

    python -m benchmarks.rule_resources results/flag --out benchmarks/measured/rule_resources

Reads ``<study>/<condition>/benchmarks/*.tsv`` (Snakemake's benchmark files: wall seconds
``s`` and ``max_rss`` in MB per job) and writes, per rule, the jobs counted and the
largest and median runtime and resident memory: what a cluster profile's ``runtime`` and
``mem_mb`` are set from (with a margin, ``workflow/profiles/slurm``). A range job whose
range is the same as another's (the best range equal to the ACC range) copies that run
in a second: ``runtime_median_run_s`` is the median over the jobs that ran a coupled run
(what a cost estimate takes for a study where every range runs).

The record also lists each ``fsi`` and ``warm_range`` job (``runs``) with its condition,
range, start (from rest, or warm from another run), steps and step, and whether it
copied an equal range's run: a cost estimate counts a job of another study as steps
times this condition's seconds a step, a start from rest as the steps of this study's
starts from rest, and a range as copied as often as the same range was here.
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import statistics
import sys
from pathlib import Path

from beam_solver.coupling import RunFolder
from benchmarks.rows import OUT_HELP, rel, write_rows
from peh_io import read_benchmark

#: benchmark file stem -> rule (acc_tip.tsv is the acc_rank job of the tip study, ...)
RULES = {"fsi": "fsi", "beam": "beam", "acc": "acc_rank", "range": "warm_range"}


def rule_of(stem: str) -> str:
    return RULES.get(stem.split("_")[0], stem)


def run_dir(bench: Path) -> Path | None:
    """The run folder of a ``fsi`` or ``range_STUDY_NAME`` job's benchmark file (None for
    other rules)."""
    parts = bench.stem.split("_")
    cond = bench.parent.parent
    if parts[0] == "fsi":
        return cond / "fsi"
    if parts[0] == "range" and len(parts) >= 3:
        return cond / "ranges" / parts[1] / "_".join(parts[2:])
    return None


def _copied(summary: dict) -> bool:
    """A range job that copied the run of an equal range (``range.same_run_as``)."""
    return "same_run_as" in summary.get("range", {})


def ran_a_run(bench: Path) -> bool:
    """Whether a job ran a coupled run of its own: not a range job that copied the run of
    an equal range."""
    run = run_dir(bench)
    if run is None or run.name == "fsi":
        return True
    summary = RunFolder(run).read_summary()
    return summary is None or not _copied(summary)


def _step(run: Path) -> float | None:
    """The run's fluid step (its scene; a copied range has none of its own)."""
    scene = RunFolder(run).scene
    return json.loads(scene.read_text())["fluid"]["dt"] if scene.exists() else None


def search_job(bench: Path) -> dict | None:
    """A ``two_way_search`` job: its wall seconds and the coupled runs it spent (its
    ``run*``, ``seg*`` and ``wire*`` folders with a summary), one after another; None
    for a job that spent none."""
    search = bench.parent.parent / "two_way_search"
    done = [(d, s) for pattern in ("run*", "seg*", "wire*") for d in sorted(search.glob(pattern))
            if (s := RunFolder(d).read_summary()) is not None]  # fmt: skip
    if not done:
        return None
    folders = [d for d, _ in done]
    steps = [s.get("fluid_timings", {}).get("steps") for _, s in done]
    return {
        "rule": "two_way_search", "condition": bench.parent.parent.name, "range": None,
        "start": "warm", "seconds": round(read_benchmark(bench)["s"], 1),
        "steps": sum(n or 0 for n in steps), "runs": len(folders),
        "dt_s": _step(folders[0]), "copied": False,
    }  # fmt: skip


def coupled_runs(study: Path) -> list[dict]:
    """Every ``fsi`` and ``warm_range`` job: rule, condition, range (``study/name``),
    start, wall seconds, steps, step, and whether it copied an equal range's run; and
    every ``two_way_search`` job with the coupled runs it spent (``runs``)."""
    runs = []
    for bench in sorted(study.glob("*/benchmarks/*.tsv")):
        rule, run = rule_of(bench.stem), run_dir(bench)
        if rule == "two_way_search" and (job := search_job(bench)):
            runs.append(job)
            continue
        if rule not in ("fsi", "warm_range") or run is None:
            continue
        summary = json.loads(RunFolder(run).summary.read_text())
        steps = summary.get("fluid_timings", {}).get("steps")
        if not steps or (rule == "fsi" and summary.get("resumed_from")):
            continue  # a resumed run: its file is the last job's, not its steps' (read_benchmark)
        seconds = read_benchmark(bench)["s"]
        runs.append({
            "rule": rule, "condition": bench.parent.parent.name,
            "range": f"{run.parent.name}/{run.name}" if rule == "warm_range" else None,
            "start": "warm" if summary.get("warm_start") else "rest",
            "seconds": round(seconds, 1), "steps": steps,
            "dt_s": _step(run),
            "copied": _copied(summary),
        })  # fmt: skip
    return runs


def collect(study: Path) -> dict[str, list[tuple[float, float, bool]]]:
    jobs: dict[str, list[tuple[float, float, bool]]] = {}
    for path in sorted(study.glob("*/benchmarks/*.tsv")):
        b = read_benchmark(path)  # a job a file, resumed or not: a job's runtime
        jobs.setdefault(rule_of(path.stem), []).append((b["s"], b["max_rss"], ran_a_run(path)))
    return jobs


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study", type=Path, help="a study's results folder (results/<name>)")
    ap.add_argument("--out", type=Path, required=True, help=OUT_HELP)
    args = ap.parse_args(argv)
    jobs = collect(args.study)
    if not jobs:
        print(f"{args.study}: no */benchmarks/*.tsv (has the study run?)", file=sys.stderr)
        return 2
    rows = []
    for rule, values in sorted(jobs.items()):
        s = [v[0] for v in values]
        m = [v[1] for v in values if not math.isnan(v[1])]
        run = [v[0] for v in values if v[2]]
        rows.append({
            "rule": rule, "jobs": len(values), "jobs_that_ran": len(run),
            "runtime_max_s": round(max(s), 1), "runtime_median_s": round(statistics.median(s), 1),
            "runtime_median_run_s": round(statistics.median(run), 1) if run else None,
            "max_rss_max_mb": round(max(m), 1) if m else None,
            "max_rss_median_mb": round(statistics.median(m), 1) if m else None,
        })  # fmt: skip
    write_rows(args.out, rows, study=rel(args.study), machine=platform.node(),
               runs=coupled_runs(args.study))  # fmt: skip
    for r in rows:
        print(r)
    return 0


if __name__ == "__main__":
    sys.exit(main())
