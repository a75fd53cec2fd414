"""One study over all conditions: the summary table (one row a condition) and the robust
design (one range and load that serve every condition), as CSV.

Glue: the numbers come from the conditions' runs, rankings and the acc package.
"""

import json
from pathlib import Path

from acc import CircuitConstants, load_record
from acc.optimum import optimal_resistance
from acc.robust import robust_design
from peh_io import RunFolder, read_csv, write_csv
from peh_signals import NotLimitCycleError


def _row(kind, table):
    rows = [r for r in table if r["kind"] == kind]
    return max(rows, key=lambda r: float(r["peak_voltage_V"])) if rows else None


def summary_rows(conditions, kinds, study, study_dir):
    out = []
    for cond in conditions:
        d = Path(study_dir) / cond
        run = RunFolder(d / kinds[cond])
        s = json.loads(run.summary.read_text())
        ch = json.loads((d / f"acc/{study}/choice_{study}.json").read_text())
        table = read_csv(d / f"acc/{study}/ranking_{study}.csv")
        exact = _row("exact-voltage", table)
        lco = s.get("lco", {})
        if ch.get("no_flutter"):  # every range harvests nothing
            rate = (s.get("outcome") or {}).get("rate_per_s")
            out.append(
                {
                    "condition": cond,
                    "frequency_Hz": None,
                    "tip_amplitude_m": 0.0,
                    "acc_peak_V": 0.0,
                    "best_peak_V": 0.0,
                    "exact_peak_V": 0.0,
                    "note": "no flutter" + (f" (decay {rate:.3g} 1/s)" if rate else ""),
                }
            )
            continue
        acc_, best = ch["chosen"], ch["best_by_voltage"]
        row = {
            "condition": cond,
            "frequency_Hz": lco.get("frequency_hz"),
            "tip_amplitude_m": lco.get("tip_amplitude_m"),
            "acc_x1_m": acc_["x1_m"],
            "acc_x2_m": acc_["x2_m"],
            "acc_peak_V": acc_["peak_voltage_V"],
            "best_x1_m": best["x1_m"],
            "best_x2_m": best["x2_m"],
            "best_peak_V": best["peak_voltage_V"],
            "exact_x1_m": exact["x1_m"] if exact else None,
            "exact_x2_m": exact["x2_m"] if exact else None,
            "exact_peak_V": exact["peak_voltage_V"] if exact else None,
            "acc_over_best": ch["acc_over_best_voltage"],
        }
        two_way = d / f"acc/{study}/two_way_{study}.csv"
        if two_way.exists():
            tw = {r["range"]: r for r in read_csv(two_way)}
            for name in ("acc", "best"):
                if name in tw:
                    row[f"{name}_two_way_V"] = float(tw[name]["two_way_peak_V"])
        try:
            rec = load_record(run.beam, 0.0)
            circuit = CircuitConstants(rec.theta, rec.c, rec.R)
            row["acc_optimal_R_Ohm"] = optimal_resistance(
                rec.t, rec.x, rec.Q, acc_["x1_m"], acc_["x2_m"], circuit
            )
        except (ValueError, NotLimitCycleError) as exc:
            row["acc_optimal_R_Ohm"] = None
            row["note"] = str(exc)
        out.append(row)
    return out


def robust_rows(conditions, kinds, study_dir):
    """The conditions' records (those whose flag flutters) to acc.robust_design."""
    records = {}
    for cond in conditions:
        rec = load_record(RunFolder(Path(study_dir) / cond / kinds[cond]).beam, 0.0)
        if rec.outcome is None:  # a flag that does not flutter is no condition to serve
            records[cond] = rec
    return robust_design(records)


if __name__ == "__main__":
    sm = snakemake  # noqa: F821 (the snakemake object)
    conds = list(sm.params.conditions)
    if "robust" in sm.output.keys():
        write_csv(sm.output.robust, robust_rows(conds, sm.params.kinds, sm.params.study_dir))
    else:
        write_csv(
            sm.output.summary,
            summary_rows(conds, sm.params.kinds, sm.wildcards.study, sm.params.study_dir),
        )
