"""A benchmark's table as <out>.csv and <out>.json: one row a case, columns the union of
the rows' keys in first-seen order."""

from __future__ import annotations

import csv
import json
from pathlib import Path


def write_rows(out: str | Path, rows: list[dict]) -> None:
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    keys: list[str] = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    with open(out.with_suffix(".csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    out.with_suffix(".json").write_text(json.dumps(rows, indent=2) + "\n")
