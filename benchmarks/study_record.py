"""The default study's whole-run record: its wall time, jobs and rankings, for README.

    python -m benchmarks.study_record results/flag --commit REV --start "$(date)" \
        --end "$(date)" --jobs 71 --out benchmarks/measured/study_flag

Writes <out>_wall.json (wall time of the whole command, jobs, core-minutes of the jobs
and how many the two cores left idle, the ACC choice against the best range over all
rankings, the two-way confirmations, the two-way searches' job seconds) and
<out>_rankings.json (each condition's ACC and best range and voltage in both studies),
from the study's summaries, two-way tables and the jobs' benchmark files.
"""

from __future__ import annotations

import argparse
import json
from datetime import datetime
from pathlib import Path

from benchmarks.rows import OUT_HELP
from peh_io import read_benchmark, read_csv


def _when(text: str) -> datetime:
    return datetime.strptime(text.strip(), "%a %b %d %H:%M:%S %Z %Y")


def rankings(study: Path) -> list[dict]:
    by_study = {s: {r["condition"]: r for r in read_csv(study / f"summary_{s}.csv")}
                for s in ("tip", "length")}  # fmt: skip
    rows = []
    for cond in sorted(by_study["tip"]):
        row = {"condition": cond}
        for s, table in by_study.items():
            r = table[cond]
            row[s] = {"acc_m": [float(r["acc_x1_m"]), float(r["acc_x2_m"])],
                      "acc_V": float(r["acc_peak_V"]),
                      "best_m": [float(r["best_x1_m"]), float(r["best_x2_m"])],
                      "best_V": float(r["best_peak_V"])}  # fmt: skip
        rows.append(row)
    return rows


def confirmations(study: Path) -> dict:
    out = {}
    for table in sorted(study.glob("*/acc/*/two_way_*.csv")):
        cond, s = table.parts[-4], table.parts[-2]
        acc = next(r for r in read_csv(table) if r["range"] == "acc")
        wall = json.loads((study / cond / f"ranges/{s}/acc/summary.json").read_text())["seconds"]
        out.setdefault("condition", cond)
        out[s] = {"range_m": [float(acc["x1_m"]), float(acc["x2_m"])],
                  "two_way_V": round(float(acc["two_way_peak_V"]), 1),
                  "one_way_V": round(float(acc["one_way_peak_V"]), 1),
                  "wall_min": round(wall / 60, 1)}  # fmt: skip
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("study_dir", type=Path, help="results/flag")
    ap.add_argument("--commit", required=True)
    ap.add_argument("--start", required=True, help="`date` at the command's start")
    ap.add_argument("--end", required=True, help="`date` at its end")
    ap.add_argument("--jobs", type=int, required=True)
    ap.add_argument("--machine", default="the 2-core machine, nothing else running")
    ap.add_argument("--paused-s", type=float, default=0.0,
                    help="seconds between --start and --end when the study did not run "
                         "(stopped, then resumed): taken off its wall")  # fmt: skip
    ap.add_argument("--out", required=True, help=OUT_HELP)
    args = ap.parse_args(argv)
    study = args.study_dir
    wall = (_when(args.end) - _when(args.start)).total_seconds() - args.paused_s
    # the command's jobs: each benchmark file is its rule's last job (read_benchmark)
    job_s = sum(read_benchmark(b)["s"] for b in study.glob("*/benchmarks/*.tsv"))
    ranked = rankings(study)
    ratio = min(r[s]["acc_V"] / r[s]["best_V"] for r in ranked for s in ("tip", "length"))
    record = {
        "what": "the default study (config/config.yaml) in "
        + ("two sittings of" if args.paused_s else "one uninterrupted")
        + f" `bash .ci/setup && snakemake --cores 2` in a fresh clone, {args.machine}",
        "commit": args.commit,
        "start": args.start,
        "end": args.end,
        "wall_s": round(wall),
        "paused_s": round(args.paused_s),
        "jobs": args.jobs,
        "exit_status": 0,
        "job_core_minutes": round(job_s / 60),
        "idle_core_minutes": round(max(2 * wall - job_s, 0.0) / 60, 1),
        "acc_within_best_percent": round(100 * (1 - ratio), 2),
        "rankings": 2 * len(ranked),
        "confirm": confirmations(study),
        # the two-way searches' own jobs (rule two_way_search and two_way_robust), seconds
        "search_job_s": {b.parent.parent.name: round(read_benchmark(b)["s"])
                         for b in sorted(study.glob("*/benchmarks/two_way_search.tsv"))},
        "robust_job_s": {b.parent.parent.name: round(read_benchmark(b)["s"])
                         for b in sorted(study.glob("*/benchmarks/two_way_robust.tsv"))},
    }  # fmt: skip
    Path(f"{args.out}_wall.json").write_text(json.dumps(record, indent=2) + "\n")
    rec = {"what": f"the ACC choice and the best one-way range of each condition and study in "
           f"the default study of commit {args.commit} (results/flag/summary_tip.csv and "
           "summary_length.csv)", "commit": args.commit, "rows": ranked}  # fmt: skip
    Path(f"{args.out}_rankings.json").write_text(json.dumps(rec, indent=1) + "\n")
    print(json.dumps(record, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
