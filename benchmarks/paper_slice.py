"""A slice of the paper study through a real SLURM, against the cost estimate.

    python benchmarks/paper_slice.py --out benchmarks/measured/paper_slice

The slice is ``config/paper.yaml`` cut to one condition and a few ranges of each study
(every range two-way, as in the paper study). The script
1. estimates the slice's cost with ``estimate_cost.py`` (the same numbers that plan the
   full paper study: 1 node of this machine's cores);
2. starts a one-node SLURM on this machine (``tests/cluster/start_slurm.sh``);
3. runs the slice through ``workflow/profiles/slurm``, one sbatch job a rule job;
4. reads every job's elapsed time and CPUs from SLURM's completion log (``sacct
   --completion``) and the rule of each job from Snakemake's log;
5. stops SLURM, and writes the measured cost beside the estimate (JSON and CSV): core-hours
   and seconds a job, per rule and in all, and the wall time of the workflow.

Nothing else should run on the machine meanwhile: the estimate counts one core a job.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from datetime import datetime
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
START = ROOT / "tests/cluster/start_slurm.sh"
PARTITION = "pehslice"


def slice_config(condition: str, coverages: list[float], x_mid: list[float]) -> dict:
    """The paper study's config, cut to one condition and the given ranges."""
    config = yaml.safe_load((ROOT / "config/paper.yaml").read_text())
    if condition not in config["conditions"]:
        raise SystemExit(
            f"--condition {condition}: not a condition of config/paper.yaml "
            f"({', '.join(config['conditions'])})"
        )
    config["conditions"] = {condition: config["conditions"][condition]}
    config["scene"] = str(ROOT / config["scene"])
    config.update(name="paper_slice", coverages=coverages, x_mid=x_mid)
    return config


def _seconds(elapsed: str) -> float:
    """SLURM's [D-]HH:MM:SS (or MM:SS) as seconds."""
    days, _, clock = elapsed.rpartition("-")
    parts = [float(p) for p in clock.split(":")]
    while len(parts) < 3:
        parts.insert(0, 0.0)
    h, m, s = parts
    return ((float(days) if days else 0.0) * 24 + h) * 3600 + m * 60 + s


def completed_jobs(env: dict) -> dict[str, dict]:
    """SLURM's finished jobs: job id -> state, CPUs and elapsed seconds."""
    out = subprocess.run(
        ["sacct", "--completion", "--parsable2", "--format=JobID,State,AllocCPUS,Elapsed"],
        capture_output=True, text=True, env=env, check=True,
    ).stdout.splitlines()  # fmt: skip
    head = out[0].split("|")
    rows = [dict(zip(head, line.split("|"), strict=False)) for line in out[1:] if line]
    return {
        r["JobID"]: {"state": r["State"], "cpus": int(r["AllocCPUS"]),
                     "seconds": _seconds(r["Elapsed"])}
        for r in rows
    }  # fmt: skip


def submitted_rules(log: str) -> dict[str, str]:
    """SLURM job id -> rule, from Snakemake's log ("rule NAME:" ... "SLURM jobid N")."""
    jobs, rule = {}, None
    for line in log.splitlines():
        if m := re.match(r"\s*(?:local)?rule (\w+):", line):
            rule = m.group(1)
        elif (m := re.search(r"submitted with SLURM jobid (\d+)", line)) and rule:
            jobs[m.group(1)] = rule
    return jobs


def measured_cost(rules: dict[str, str], jobs: dict[str, dict]) -> dict[str, dict]:
    """Per rule: jobs, mean seconds a job, core-hours (elapsed x CPUs), the states seen."""
    per = defaultdict(lambda: {"jobs": 0, "seconds": 0.0, "core_s": 0.0, "states": set()})
    for jid, rule in rules.items():
        job = jobs.get(jid)
        if job is None:
            raise SystemExit(f"SLURM job {jid} ({rule}) is not in the completion log")
        row = per[rule]
        row["jobs"] += 1
        row["seconds"] += job["seconds"]
        row["core_s"] += job["seconds"] * job["cpus"]
        row["states"].add(job["state"])
    return {
        rule: {"jobs": r["jobs"], "seconds_per_job": r["seconds"] / r["jobs"],
               "core_hours": r["core_s"] / 3600, "states": sorted(r["states"])}
        for rule, r in per.items()
    }  # fmt: skip


def run(args) -> dict:
    work = Path(tempfile.mkdtemp(prefix="paper_slice_", dir=args.work))
    config = slice_config(args.condition, args.coverages, args.x_mid)
    configfile = work / "paper_slice.yaml"
    configfile.write_text(yaml.safe_dump(config, sort_keys=False))
    cores = os.cpu_count() or 1
    estimate_json = work / "estimate.json"
    subprocess.run(
        [sys.executable, str(ROOT / "benchmarks/estimate_cost.py"), "--configfile",
         str(configfile), "--nodes", "1", "--cores", str(cores), "--out", str(estimate_json)],
        check=True,
    )  # fmt: skip
    estimate = json.loads(estimate_json.read_text())
    state = work / "slurm"
    up = subprocess.run([str(START), str(state), PARTITION], capture_output=True, text=True)
    if up.returncode != 0:
        subprocess.run([str(START), "--stop", str(state)], check=False)
        raise SystemExit(f"SLURM did not start:\n{up.stdout}\n{up.stderr}")
    env = {**os.environ, "SLURM_CONF": str(state / "slurm.conf"),
           "PEH_SLURM_PARTITION": PARTITION}  # fmt: skip
    log_path = work / "snakemake.log"
    try:
        print(f"paper slice in {work}: snakemake log {log_path}", flush=True)
        t0 = time.monotonic()
        with open(log_path, "w") as log:
            proc = subprocess.run(
                [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"),
                 "--profile", str(ROOT / "workflow/profiles/slurm"),
                 "--configfile", str(configfile), "--jobs", str(cores)],
                cwd=work, stdout=log, stderr=subprocess.STDOUT, env=env,
            )  # fmt: skip
        wall = time.monotonic() - t0
        text = log_path.read_text()
        if proc.returncode != 0:
            raise SystemExit(f"the slice failed (exit {proc.returncode}):\n{text[-3000:]}")
        per_rule = measured_cost(submitted_rules(text), completed_jobs(env))
    finally:
        subprocess.run([str(START), "--stop", str(state)], check=False)
    core_h = sum(r["core_hours"] for r in per_rule.values())
    return {
        "when": datetime.now().isoformat(timespec="seconds"),
        "commit": subprocess.run(
            ["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True, text=True
        ).stdout.strip(),  # fmt: skip
        "machine": f"{cores} cores, one-node SLURM on this machine",
        "slice": {
            "condition": args.condition,
            "coverages": args.coverages,
            "x_mid": args.x_mid,
            "config": config,
        },  # fmt: skip
        "estimate": estimate,
        "measured": {"core_hours": core_h, "wall_h": wall / 3600, "per_rule": per_rule},
        "ratio_measured_to_estimate": {
            "core_hours": core_h / estimate["core_hours"],
            "wall": wall / 3600 / estimate["wall_h"],
        },
    }


def write(record: dict, out: Path) -> None:
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(json.dumps(record, indent=1) + "\n")
    est = record["estimate"]
    with open(out.with_suffix(".csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["rule", "jobs", "measured_s_per_job", "estimated_s_per_job",
                    "measured_core_h", "estimated_core_h"])  # fmt: skip
        for rule, r in sorted(record["measured"]["per_rule"].items()):
            e = est["seconds_per_job"].get(rule, 0.0)
            w.writerow([rule, r["jobs"], f"{r['seconds_per_job']:.1f}", f"{e:.1f}",
                        f"{r['core_hours']:.4f}", f"{r['jobs'] * e / 3600:.4f}"])  # fmt: skip


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        description=__doc__.splitlines()[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=__doc__,
    )
    ap.add_argument("--condition", default="v15p0_r20p0", help="one condition of paper.yaml")
    ap.add_argument("--coverages", type=float, nargs="+", default=[30.0, 50.0],
                    help="tip study coverages, percent (default: 30 50)")  # fmt: skip
    ap.add_argument("--x-mid", type=float, nargs="+", default=[0.5, 0.6],
                    help="length study centres, m (default: 0.5 0.6)")  # fmt: skip
    ap.add_argument("--work", type=Path, default=None, help="where the slice runs (a temp dir)")
    ap.add_argument("--out", type=Path, required=True, help="record path, without suffix")
    args = ap.parse_args(argv)
    record = run(args)
    write(record, args.out)
    m, e = record["measured"], record["estimate"]
    print(f"core-hours: measured {m['core_hours']:.3f}, estimated {e['core_hours']:.3f} "
          f"({record['ratio_measured_to_estimate']['core_hours']:.2f}x)")  # fmt: skip
    print(f"wall: measured {m['wall_h']:.3f} h, estimated {e['wall_h']:.3f} h "
          f"({record['ratio_measured_to_estimate']['wall']:.2f}x)")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
