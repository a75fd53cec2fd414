"""Result files of the criterion as bytes (CSV, JSON, figures), written all or none by
``peh_io.write_files``."""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Mapping, Sequence

from peh_io import write_files

__all__ = ["write_files", "csv_bytes", "json_bytes", "figure_bytes"]


def _cell(value) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return "nan" if math.isnan(value) else repr(value)
    return str(value)


def csv_bytes(columns: Sequence[str], rows: Sequence[Mapping[str, object]]) -> bytes:
    """CSV text (header + one line per row) of the given columns."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(columns)
    for row in rows:
        writer.writerow([_cell(row.get(c)) for c in columns])
    return buf.getvalue().encode()


def json_bytes(obj) -> bytes:
    """Indented JSON; NaN is written as null (JSON has no NaN)."""

    def clean(v):
        if isinstance(v, float) and not math.isfinite(v):
            return None
        if isinstance(v, dict):
            return {k: clean(x) for k, x in v.items()}
        if isinstance(v, (list, tuple)):
            return [clean(x) for x in v]
        return v

    return (json.dumps(clean(obj), indent=2) + "\n").encode()


def figure_bytes(fig, fmt: str = "png", dpi: int = 150) -> bytes:
    """A matplotlib figure rendered to bytes."""
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, dpi=dpi, bbox_inches="tight")
    return buf.getvalue()
