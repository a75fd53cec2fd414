"""The two-way searches of a finished study as a record: every coupled run of each
searched condition (design, two-way and one-way power, settled, tip, frequency, seconds,
where it started), and one summary row a condition: its one-way optimum, its two-way
optimum, the energy balance's error on the runs it was not fitted to, the segmented
design, the best single-load wired design and the study's robust design two-way, and
the runs' cost.

    python -m benchmarks.two_way_search results/flag --out benchmarks/measured/two_way_search_flag
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from benchmarks.rows import OUT_HELP, commit, rel, write_rows


def summary_row(d: dict, rob: dict | None = None) -> dict:
    """One searched condition's numbers (its search.json, and its robust.json: the study's
    robust design run two-way there)."""
    best, one, model = d.get("best"), d.get("one_way_optimum") or {}, d.get("model") or {}
    rob = rob or {}
    seg = d.get("segmented") or {}
    seg_best = seg.get("best") or {}
    wired = d.get("wired") or {}
    wired_best = wired.get("best") or {}
    return {
        "condition": d["condition"], "runs": len(d["runs"]), "stopped": d.get("stopped"),
        "one_way_x1_m": one.get("x1_m"), "one_way_x2_m": one.get("x2_m"),
        "one_way_R_Ohm": one.get("R_Ohm"), "one_way_W": one.get("one_way_W"),
        "two_way_x1_m": best and best["x1_m"], "two_way_x2_m": best and best["x2_m"],
        "two_way_R_Ohm": best and best["R_Ohm"], "two_way_W": best and best["two_way_power_W"],
        "two_way_one_way_estimate_W": best and best["one_way_W"],
        "two_way_settled": best and best["steady"],
        "two_way_tip_amplitude_m": best and best["tip_amplitude_m"],
        "two_way_frequency_hz": best and best["frequency_hz"],
        "model_capacity_W": model.get("capacity_W"), "model_stiffening": model.get("stiffening"),
        "model_max_abs_error_percent": model.get("max_abs_error_percent"),
        "model_optimum": model.get("optimum"), "model_not_fitted": model.get("not_fitted"),
        "segmented_one_way_W": (seg.get("design") or {}).get("power_W"),
        "segmented_two_way_W": seg_best.get("two_way_power_W"),
        "segmented_load_factor": seg_best.get("load_factor"),
        "segmented_gain_over_single_percent": seg.get("gain_over_single_percent"),
        "segment_runs": len(seg.get("runs", [])),
        "wired_wiring": (wired.get("design") or {}).get("wiring"),
        "wired_segments": (wired.get("design") or {}).get("segments"),
        "wired_one_electrode": bool(wired.get("one_electrode")),
        "wired_one_way_W": (wired.get("design") or {}).get("power_W"),
        "wired_two_way_W": wired_best.get("two_way_power_W"),
        "wired_load_factor": wired_best.get("load_factor"),
        "wired_gain_over_single_percent": wired.get("gain_over_single_percent"),
        "wired_runs": len(wired.get("runs", [])),
        "robust_x1_m": rob.get("x1_m"), "robust_x2_m": rob.get("x2_m"),
        "robust_R_Ohm": rob.get("R_Ohm"), "robust_two_way_W": rob.get("power_W"),
        "robust_one_way_W": rob.get("one_way_W"), "robust_settled": rob.get("steady"),
        "robust_loss_percent": rob.get("loss_percent"),
        "run_seconds": d.get("run_seconds"), "wall_s": d.get("wall_s"),
    }  # fmt: skip


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study", type=Path, help="a finished study's folder (results/<name>)")
    ap.add_argument("--out", required=True, help=OUT_HELP)
    args = ap.parse_args(argv)
    found = sorted(args.study.glob("*/two_way_search/search.json"))
    if not found:
        ap.error(f"{args.study}: no */two_way_search/search.json (no searched condition)")
    searches = [json.loads(p.read_text()) for p in found]
    robusts = [json.loads(q.read_text()) if (q := p.with_name("robust.json")).exists() else None
               for p in found]  # fmt: skip
    rows = [{"condition": d["condition"], **r} for d in searches for r in d["runs"]]
    rows += [{"condition": d["condition"], "name": s["name"], "stage": "segmented", **s}
             for d in searches for s in (d.get("segmented") or {}).get("runs", [])]  # fmt: skip
    rows += [{"condition": d["condition"], "name": s["name"], "stage": "wired", **s}
             for d in searches for s in (d.get("wired") or {}).get("runs", [])]  # fmt: skip
    summaries = [summary_row(d, r) for d, r in zip(searches, robusts, strict=True)]
    # what made it: the study's snakemake (its searches are its two_way_search jobs), then
    # this command
    made_by = [
        f"snakemake --cores 2 on the study's config (its two_way_search jobs write "
        f"{rel(args.study)}/*/two_way_search)",
        f"python -m benchmarks.two_way_search {rel(args.study)} --out {args.out}",
    ]
    write_rows(args.out, rows, study=rel(args.study), commit=commit(args.study),
               commands=made_by, conditions=summaries)  # fmt: skip
    for r in summaries:
        print(f"{r['condition']}: {r['runs']} runs ({r['stopped']}); two-way "
              f"{r['two_way_W']} W against {r['one_way_W']} W one-way")  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
