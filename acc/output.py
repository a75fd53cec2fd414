"""Writing result files atomically: all of them or none.

Each file is first written in full to a hidden temporary name in the target
directory, flushed to disk, and only then renamed onto its final name (``os.replace``
is atomic on one file system). A failure before the renames removes the temporary
files, so a reader never sees a half-written result.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path

__all__ = ["write_files", "csv_bytes", "json_bytes", "figure_bytes"]


def write_files(directory, files: Mapping[str, bytes]) -> list[Path]:
    """Write ``{name: content}`` into ``directory`` (created if needed), atomically.

    Returns
    -------
    list of Path
        The final paths, in the order given.
    """
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    temps: list[tuple[str, Path]] = []
    try:
        for name, content in files.items():
            fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp", dir=directory)
            temps.append((name, Path(tmp)))
            with os.fdopen(fd, "wb") as fh:
                fh.write(content)
                fh.flush()
                os.fsync(fh.fileno())
        finals = []
        for name, tmp in temps:
            final = directory / name
            os.replace(tmp, final)
            finals.append(final)
        return finals
    finally:
        for _, tmp in temps:
            if tmp.exists():
                tmp.unlink()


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
