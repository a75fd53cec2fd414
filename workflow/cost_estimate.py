"""What a study will cost before it runs: core-hours, the critical path, and the wall time
on K nodes of C cores, from the study's job graph and the measured cost of each rule.

    python -m workflow.cost_estimate --configfile config/paper.yaml --nodes 4 --cores 32 \
        --job-start dag --job-latency 40

The job graph is Snakemake's own (``--dag`` of a dry run in an empty folder: every job
the study needs, with its condition). Each job's cost comes from a record, never a guess
written here:

- ``fsi`` and ``warm_range``: steps times seconds a step, from the default study's
  coupled runs (``benchmarks/measured/rule_resources.json``, or ``--resources``; coarse
  level). The seconds a step are the condition's own (its ``fsi`` job; its range jobs for
  ``warm_range``). The steps are the condition's own where the record started it the same
  way (from rest, or warm from a neighbour's limit cycle); otherwise the median steps of
  the record's starts of that kind at the same step size (a slice of one condition runs
  from rest what the default study warm-starts). A condition the record lacks takes the
  median job of its kind. Another level is scaled by the accuracy study's core-seconds
  per simulated period (``benchmarks/measured/accuracy_runs.json``, or
  ``--accuracy-runs``: each level's run from rest at its own step) and by that step over
  the study's step;
- ``two_way_search``: its budgets' runs (``runs``, ``segment_runs``, ``wired_runs``), one
  after another, each at the seconds a run of the record's search jobs (the condition's
  own, else all), or without one at the seconds of the condition's range runs;
- ``acc_rank``, ``designs``, ``robust``: their measured times (the same record, or the
  figures below with their source; ``robust``, one job over all conditions, its share);
- every other rule (scene checks, figures, tables, the report): seconds; the estimate
  counts them at ``--small`` seconds each and says how many there are;
- on a scheduler (``--job-start``), every job also starts Snakemake itself before its
  rule runs: ``--job-start dag`` counts the time that this machine takes to build the
  study's job graph, measured by the estimate's own dry run; ``--job-latency`` is the
  wait from a job's end to the start of the jobs that need it (the executor's status
  poll: 40 s at first for Snakemake's SLURM executor).

The wall time is a list schedule of the graph on ``K * C`` one-core slots, longest
remaining path first (``two_way_ranges`` and ``gather`` wait for their inputs as in the
real run); it is bounded below by the critical path and by core-hours / slots.
"""

from __future__ import annotations

import argparse
import heapq
import json
import re
import statistics
import subprocess
import sys
import tempfile
import time
from collections import Counter, defaultdict
from pathlib import Path

from acc.two_way_search import SearchBudget
from peh_io import write_text
from peh_io.records import OUT_HELP, record_file, rel
from peh_scene.study_config import load_study_config, record_level

ROOT = Path(__file__).resolve().parents[1]
MEASURED = ROOT / "benchmarks/measured"
#: designs (a job a condition) and robust (one job over all 12 conditions), measured with
#: /usr/bin/time on the default study's records (1e4c4ed+, a 2-core machine shared with a
#: 2-rank fluid run; see the SLURM profile): robust counts a study's conditions
MEASURED_BY_HAND_S = {"designs": 26.0, "robust": 117.0}
ROBUST_CONDITIONS = 12


Jobs = dict[int, tuple[str, dict]]  # job id -> (rule, wildcards)


def job_graph(configfile: Path, extra: list[str]) -> tuple[Jobs, list, float]:
    """Jobs (id -> rule, wildcards), edges (needed, needing), and the dry run's seconds.

    The wildcards are those that tell a rule's jobs apart (Snakemake's ``--dag`` labels);
    a study of one condition names none."""
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        proc = subprocess.run(
            [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "--configfile",
             str(configfile.resolve()), "--dag", *extra],
            cwd=tmp, capture_output=True, text=True,
        )  # fmt: skip
        seconds = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(f"snakemake --dag failed:\n{proc.stderr[-2000:]}")
    jobs = {}
    for m in re.finditer(r'^\s*(\d+)\[label = "([^"]*)"', proc.stdout, re.M):
        rule, *pairs = m.group(2).split("\\n")
        jobs[int(m.group(1))] = (rule, dict(p.split(": ", 1) for p in pairs))
    edges = [(int(u), int(v)) for u, v in re.findall(r"^\s*(\d+) -> (\d+)", proc.stdout, re.M)]
    return jobs, edges, seconds


def level_factor(
    config: dict, accuracy_runs: Path = MEASURED / "accuracy_runs.json"
) -> tuple[float, str]:
    """How much dearer a coupled job of the study's level is than the default study's
    (from ``accuracy_runs``, the accuracy study's record)."""
    dt = float(config["accuracy_levels"][config["accuracy"]].get("fluid.dt", 4.0e-4))
    level = record_level(config)  # measured as the accuracy study's level of its mesh
    runs = json.loads(accuracy_runs.read_text())
    rows = runs["rows"] if isinstance(runs, dict) else runs
    cost = {r["condition"]: r.get("core_s_per_period") for r in rows}
    acc_dt = {r["condition"]: r["dt_s"] for r in rows}
    ref = f"f_{level}"
    if cost.get(ref) is None or cost.get("f_coarse") is None:
        raise SystemExit(
            f"{accuracy_runs.name} has no core-s per period of level '{level}' ({ref})"
        )
    factor = cost[ref] / cost["f_coarse"] * acc_dt[ref] / dt
    how = (f"level {level}: {cost[ref]:.0f} against {cost['f_coarse']:.0f} core-s a period "
           f"(accuracy study, {ref} at {acc_dt[ref]:g} s), at {dt:g} s: x{factor:.2f}")  # fmt: skip
    return factor, how


def unmeasured_settings(config: dict) -> list[str]:
    """The study level's settings (other than the step, which the factor scales) that
    differ from those of the measured level of the same name (the default study's, whose
    jobs the record holds): what the per-step cost of the record does not cover."""
    level = config["accuracy"]
    measured = load_study_config(ROOT / "config/config.yaml", ROOT)["accuracy_levels"]
    ours = {k: v for k, v in config["accuracy_levels"][level].items() if k != "fluid.dt"}
    theirs = {k: v for k, v in measured.get(level, {}).items() if k != "fluid.dt"}
    default = "the scene default"
    return [f"{k}: {ours.get(k, default)} (measured with {theirs.get(k, default)})"
            for k in sorted(set(ours) | set(theirs)) if ours.get(k) != theirs.get(k)]  # fmt: skip


def coupled_seconds(rule: str, condition: str | None, start: str, runs: list[dict]) -> float | None:
    """One coupled job at the record's level: steps times the condition's seconds a step
    (the module's docstring says which steps); None where the record has no run of it."""
    runs = [r for r in runs if not r.get("copied")]
    own = [r for r in runs if r["rule"] == rule and r["condition"] == condition]
    if not own:
        return None
    per_step = statistics.median(r["seconds"] / r["steps"] for r in own)
    steps = [r["steps"] for r in own if r["start"] == start]
    if not steps:  # started the other way in the record: its kind's steps at this step
        steps = [r["steps"] for r in runs if r["rule"] == rule and r["start"] == start
                 and r["dt_s"] == own[0]["dt_s"]] or [r["steps"] for r in own]  # fmt: skip
    return statistics.median(steps) * per_step


def copied_share(range_name: str | None, runs: list[dict]) -> tuple[float, float]:
    """How often the record's range jobs of this name (``acc``, ``best``, ...) copied an
    equal range's run instead of running one, and the seconds of a copy: ``(share,
    seconds)``; ``(0, 0)`` for a name the record has no job of."""
    same = [r for r in runs if r["rule"] == "warm_range" and r.get("range")
            and r["range"].split("/")[-1] == range_name]  # fmt: skip
    copies = [r["seconds"] for r in same if r.get("copied")]
    if not same:
        return 0.0, 0.0
    return len(copies) / len(same), (statistics.median(copies) if copies else 0.0)


def search_runs(config: dict) -> int:
    """The coupled runs a two-way search job spends at most: the search's, then the
    segmented and the wired design's (each budget the config's, else
    :class:`acc.two_way_search.SearchBudget`'s default)."""
    given, default = config.get("two_way_search") or {}, SearchBudget()
    return sum(int(given.get(k, getattr(default, k)))
               for k in ("runs", "segment_runs", "wired_runs"))  # fmt: skip


def search_run_seconds(condition: str | None, runs: list[dict], median: dict) -> float:
    """Seconds of one of a two-way search's coupled runs: the record's search jobs' seconds
    a run (the condition's own, else all of them; each run is warm from a neighbour's
    limit cycle, shorter than a range job's warm start), else a range job's."""
    jobs = [r for r in runs if r["rule"] == "two_way_search" and r.get("runs")]
    own = [r for r in jobs if r["condition"] == condition] or jobs
    if own:
        return statistics.median(r["seconds"] / r["runs"] for r in own)
    warm = coupled_seconds("warm_range", condition, "warm", runs)
    return warm if warm is not None else median["warm_range"]


def job_costs(
    jobs: Jobs,
    config: dict,
    factor: float,
    small: float,
    resources: Path = MEASURED / "rule_resources.json",
    job_start: float = 0.0,
) -> tuple[dict[int, float], dict[str, float]]:
    """Seconds of each job, and the mean seconds a job of each rule."""
    rec = json.loads(resources.read_text())
    # a range job that copied an equal range's run took a second: the jobs that ran one
    median = {
        r["rule"]: r.get("runtime_median_run_s") or r["runtime_median_s"] for r in rec["rows"]
    }
    runs = rec.get("runs", [])
    conditions = list(config["conditions"])
    warm_from = config.get("warm_start_from", {})
    costs = {}
    for j, (rule, wildcards) in jobs.items():
        # a study of one condition names none in its job labels
        cond = wildcards.get("condition", conditions[0] if len(conditions) == 1 else None)
        if rule in ("fsi", "warm_range"):
            warm = rule == "warm_range" or warm_from.get(cond) in conditions
            own = coupled_seconds(rule, cond, "warm" if warm else "rest", runs)
            seconds = (own if own is not None else median[rule]) * factor
            if rule == "warm_range":  # the best range is mostly the ACC range: a copy
                share, copy_s = copied_share(wildcards.get("range"), runs)
                seconds = share * copy_s + (1.0 - share) * seconds
        elif rule == "two_way_search":  # its runs one after another
            per_run = search_run_seconds(cond, runs, median) * factor
            seconds = search_runs(config) * per_run
        elif rule in median:
            seconds = median[rule]
        elif rule == "robust":
            seconds = MEASURED_BY_HAND_S[rule] * len(conditions) / ROBUST_CONDITIONS
        elif rule in MEASURED_BY_HAND_S:
            seconds = MEASURED_BY_HAND_S[rule]
        else:
            seconds = small
        costs[j] = 0.0 if rule == "all" else seconds + job_start  # `all` runs in Snakemake
    by_rule = defaultdict(list)
    for j, (rule, _) in jobs.items():
        by_rule[rule].append(costs[j])
    return costs, {rule: statistics.fmean(c) for rule, c in by_rule.items()}


def schedule(
    costs: dict[int, float], edges, slots: int, latency: float = 0.0
) -> tuple[float, float]:
    """(critical path, list-schedule makespan) in seconds; a job may start ``latency``
    seconds after the last job it needs has ended (a scheduler's status poll)."""
    needs, needed_by = defaultdict(set), defaultdict(set)
    for u, v in edges:
        needs[v].add(u)
        needed_by[u].add(v)
    order, indeg = [], {j: len(needs[j]) for j in costs}
    ready = [j for j, n in indeg.items() if n == 0]
    while ready:  # topological order
        j = ready.pop()
        order.append(j)
        for k in needed_by[j]:
            indeg[k] -= 1
            if indeg[k] == 0:
                ready.append(k)
    tail = {}  # longest path from a job to the end, itself included
    for j in reversed(order):
        later = max((latency + tail[k] for k in needed_by[j]), default=0.0)
        tail[j] = costs[j] + later
    critical = max(tail.values())
    waiting = {j: len(needs[j]) for j in costs}
    queue = [(-tail[j], j) for j in costs if waiting[j] == 0]
    heapq.heapify(queue)
    released: list = []  # (time a job may start, job): its inputs done, the poll not yet
    running, now, free = [], 0.0, slots
    while queue or running or released:
        while released and released[0][0] <= now:
            _, k = heapq.heappop(released)
            heapq.heappush(queue, (-tail[k], k))
        while queue and free > 0:
            _, j = heapq.heappop(queue)
            heapq.heappush(running, (now + costs[j], j))
            free -= 1
        if not (running or released):
            break
        now = min(h[0][0] for h in (running, released) if h)  # the next end or release
        while running and running[0][0] <= now:
            _, j = heapq.heappop(running)
            free += 1
            for k in needed_by[j]:
                waiting[k] -= 1
                if waiting[k] == 0:
                    heapq.heappush(released, (now + latency, k))
    return critical, now


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--configfile", type=Path, default=ROOT / "config/config.yaml")
    ap.add_argument("--nodes", type=int, default=1, help="K nodes")
    ap.add_argument("--cores", type=int, default=2, help="C cores a node (one a job)")
    ap.add_argument("--small", type=float, default=5.0,
                    help="seconds counted for each job of an unmeasured small rule")  # fmt: skip
    ap.add_argument("--resources", type=Path, default=MEASURED / "rule_resources.json",
                    help="the rule costs: a record of benchmarks/rule_resources.py "
                         "(default: benchmarks/measured/rule_resources.json)")  # fmt: skip
    ap.add_argument("--accuracy-runs", type=Path, default=MEASURED / "accuracy_runs.json",
                    help="each level's core-seconds a simulated period, which scale the "
                         "rule costs to the study's level and step: the <out>_runs.json "
                         "record of benchmarks/accuracy.py (default: "
                         "benchmarks/measured/accuracy_runs.json)")  # fmt: skip
    ap.add_argument("--job-start", default="0", metavar="SECONDS|dag",
                    help="seconds a job spends starting on a scheduler before its rule runs "
                         "(each cluster job starts Snakemake); 'dag': this machine's time "
                         "to build the study's job graph, measured here (default: 0, a "
                         "local run)")  # fmt: skip
    ap.add_argument("--job-latency", type=float, default=0.0, metavar="SECONDS",
                    help="seconds from a job's end to the start of a job that needs it: "
                         "the scheduler's status poll (Snakemake's SLURM executor polls "
                         "every 40 s at first; default: 0, a local run)")  # fmt: skip
    ap.add_argument("--out", type=Path, help=OUT_HELP + " (default: print only)")
    args = ap.parse_args(argv)
    if args.nodes < 1 or args.cores < 1:
        ap.error("--nodes and --cores: at least 1")
    try:
        config = load_study_config(args.configfile, ROOT)
    except (OSError, ValueError) as exc:
        ap.error(f"--configfile: {exc}")
    if not args.resources.is_file():
        ap.error(f"--resources: {args.resources}: no such file")
    if not args.accuracy_runs.is_file():
        ap.error(f"--accuracy-runs: {args.accuracy_runs}: no such file")
    if args.job_start != "dag":
        try:
            job_start = float(args.job_start)
        except ValueError:
            ap.error(f"--job-start: {args.job_start!r}: seconds, or 'dag'")
    jobs, edges, dag_s = job_graph(args.configfile, [])
    if args.job_start == "dag":
        job_start = dag_s
    factor, how = level_factor(config, args.accuracy_runs)
    unmeasured = unmeasured_settings(config)
    costs, per_rule = job_costs(jobs, config, factor, args.small, args.resources, job_start)
    slots = args.nodes * args.cores
    if args.job_latency < 0:
        ap.error(f"--job-latency: {args.job_latency}: at least 0 s")
    critical, makespan = schedule(costs, edges, slots, args.job_latency)
    counts = Counter(rule for rule, _ in jobs.values())
    total = sum(costs.values())
    print(f"{args.configfile}: {len(jobs) - counts.get('all', 0)} jobs; {how}")
    if job_start or args.job_latency:
        print(f"each job also {job_start:.1f} s to start on the scheduler, and "
              f"{args.job_latency:g} s from the end of the jobs it needs")  # fmt: skip
    for rule, n in sorted(counts.items(), key=lambda kv: -kv[1] * per_rule[kv[0]]):
        if rule != "all":
            hours = n * per_rule[rule] / 3600
            print(f"  {rule:15s} {n:4d} jobs x {per_rule[rule]:8.1f} s = {hours:8.2f} core-h")
    if unmeasured:
        print(f"WARNING: level {config['accuracy']} differs from the measured level in "
              f"{'; '.join(unmeasured)}: its cost a step is not measured, so the estimate "
              "takes the measured level's (it is low where these are tighter)")  # fmt: skip
    print(f"core-hours: {total / 3600:.1f}")
    print(f"critical path: {critical / 3600:.2f} h")
    print(f"wall on {args.nodes} node(s) of {args.cores} cores: {makespan / 3600:.2f} h "
          f"(bounds: critical path {critical / 3600:.2f} h, core-hours / slots "
          f"{total / 3600 / slots:.2f} h)")  # fmt: skip
    if args.out:
        write_text(record_file(args.out, ".json"), json.dumps({
            "configfile": rel(args.configfile), "nodes": args.nodes, "cores": args.cores,
            "resources": rel(args.resources), "unmeasured_settings": unmeasured,
            "job_start_s": job_start, "job_latency_s": args.job_latency,
            "level_factor": factor, "level": how, "jobs": dict(counts),
            "seconds_per_job": per_rule, "core_hours": total / 3600,
            "critical_path_h": critical / 3600, "wall_h": makespan / 3600,
        }, indent=1) + "\n")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
