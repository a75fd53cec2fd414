"""The two-way runs of a study's ranges beside their one-way prediction (one CSV)."""

import csv
import json
from pathlib import Path

import numpy as np

sm = snakemake  # noqa: F821 (the snakemake object)
with open(sm.input.table, newline="") as f:
    one_way = list(csv.DictReader(f))


def one_way_peak(x1, x2):
    """Peak of the one-way row with these ends (the ranking evaluates every range)."""
    best = min(one_way, key=lambda r: abs(float(r["x1_m"]) - x1) + abs(float(r["x2_m"]) - x2))
    close = abs(float(best["x1_m"]) - x1) + abs(float(best["x2_m"]) - x2) < 1e-6
    return float(best["peak_voltage_V"]) if close else float("nan")


rows = []
for path in sm.input.ranges:
    s = json.loads(Path(path).read_text())
    r, lco = s["range"], s["lco"]
    rows.append(
        {
            "range": r["name"],
            "x1_m": r["x1_m"],
            "x2_m": r["x2_m"],
            "two_way_peak_V": lco.get("voltage_peak_V", float("nan")),
            "one_way_peak_V": one_way_peak(r["x1_m"], r["x2_m"]),
            "settled": s["stopped"] == "limit cycle",
            "periods_run": (s["end_time"] - s["warm_start"]["time"]) * lco.get("frequency_hz", 0),
            "wall_s": s["seconds"],
        }
    )
peaks = np.array([row["two_way_peak_V"] for row in rows], dtype=float)
order = np.argsort(-np.nan_to_num(peaks, nan=-np.inf))
for rank, k in enumerate(order, start=1):
    rows[k]["rank_two_way"] = rank
with open(sm.output[0], "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0]) if rows else ["range"])
    w.writeheader()
    w.writerows(rows)
