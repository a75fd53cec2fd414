"""Health of a running pimpleFoam from its log: fatal errors, Courant number, continuity.

Read incrementally (only what was written since the last look), so it can run at every
exchange.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

__all__ = ["LogHealth", "fatal_message"]

_NUMBER = rb"([-+]?(?:\d+\.?\d*(?:[eE][-+]?\d+)?|nan|inf))"
_COURANT = re.compile(rb"Courant Number mean: \S+ max: " + _NUMBER)
_CONTINUITY = re.compile(rb"time step continuity errors : sum local = " + _NUMBER)
# OpenFOAM's words for a mesh the motion has folded (negative cell volumes, inverted faces)
_MESH_FAULT = re.compile(rb"negative|inverted|wrongly oriented", re.I)


def _float(b: bytes) -> float:
    try:
        return float(b)
    except ValueError:
        return math.nan


class LogHealth:
    """Scans a log for trouble; ``scan()`` returns (kind, message) of the first problem
    found, kind "fatal" or "diverged" (a blown-up solution or a folded mesh), or None.
    The largest Courant number and continuity error seen are kept."""

    def __init__(self, log_path: Path, max_courant: float, max_continuity: float, start: int = 0):
        """``start``: the byte offset where the scan begins (a log's tail)."""
        self.log_path = Path(log_path)
        self.max_courant = max_courant
        self.max_continuity = max_continuity
        self.max_courant_seen = 0.0
        self.max_continuity_seen = 0.0
        self._pos = int(start)

    def scan(self) -> tuple[str, str] | None:
        try:
            with open(self.log_path, "rb") as fh:
                fh.seek(self._pos)
                chunk = fh.read()
        except OSError:
            return None
        cut = chunk.rfind(b"\n") + 1
        chunk = chunk[:cut]
        self._pos += cut
        if b"FOAM FATAL" in chunk:
            at = chunk.rfind(b"FOAM FATAL")
            if _MESH_FAULT.search(chunk[at : at + 2000]):  # cells folded by the motion
                return "diverged", "pimpleFoam stopped on an invalid mesh"
            return "fatal", "pimpleFoam reported a fatal error"
        for m in _COURANT.finditer(chunk):
            co = _float(m.group(1))
            self.max_courant_seen = max(self.max_courant_seen, co)
            if not co <= self.max_courant:
                return "diverged", f"Courant number {co:g} exceeds {self.max_courant:g}"
        for m in _CONTINUITY.finditer(chunk):
            err = _float(m.group(1))
            self.max_continuity_seen = max(self.max_continuity_seen, err)
            if not err <= self.max_continuity:
                return "diverged", f"continuity error {err:g} exceeds {self.max_continuity:g}"
        return None


def fatal_message(log: Path, lines: int = 4) -> str:
    """The first lines of the last FOAM FATAL ERROR block of a log ("" when none)."""
    try:
        text = Path(log).read_text(errors="replace")
    except OSError:
        return ""
    at = text.rfind("FOAM FATAL")
    if at < 0:
        return ""
    body = [ln.strip() for ln in text[at:].splitlines()[1:] if ln.strip()]
    return " ".join(body[:lines])
