"""A benchmark's table as <out>.csv and <out>.json: one row a case, columns the union of
the rows' keys in first-seen order. With ``about`` (machine, test bed, ...) the JSON is
those entries and the rows under ``rows``; without it, the list of rows."""

from __future__ import annotations

import csv
import json
from pathlib import Path


def write_rows(out: str | Path, rows: list[dict], **about) -> None:
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    keys: list[str] = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    with open(out.with_suffix(".csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    record = {**about, "rows": rows} if about else rows
    out.with_suffix(".json").write_text(json.dumps(record, indent=2) + "\n")
