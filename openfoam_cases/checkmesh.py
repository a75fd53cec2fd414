"""Running checkMesh and reading its verdict."""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from .foam import run_utility

__all__ = ["MeshReport", "check_mesh", "parse_check_mesh"]


@dataclass
class MeshReport:
    """What checkMesh said about a mesh.

    Attributes
    ----------
    ok : checkMesh ended with "Mesh OK"
    cells : number of cells
    max_non_orthogonality : degrees
    max_skewness : -
    max_aspect_ratio : -
    min_volume : smallest cell volume, m^3
    bounds : bounding box ((x, y, z) min, (x, y, z) max), m
    directions : geometric (non-empty) directions, e.g. (1, 1, 0) for a 2D case in x-y
    failures : the lines of failed checks (``***``)
    log : the checkMesh log file
    """

    ok: bool
    cells: int
    max_non_orthogonality: float
    max_skewness: float
    max_aspect_ratio: float
    min_volume: float
    failures: list[str] = field(default_factory=list)
    log: Path | None = None
    bounds: tuple[tuple[float, float, float], tuple[float, float, float]] | None = None
    directions: tuple[int, int, int] | None = None

    def summary(self) -> str:
        verdict = "OK" if self.ok else f"{len(self.failures)} failed check(s)"
        text = (
            f"checkMesh: {verdict}; {self.cells} cells, max non-orthogonality "
            f"{self.max_non_orthogonality:.1f} deg, max skewness {self.max_skewness:.3g}, "
            f"max aspect ratio {self.max_aspect_ratio:.3g}, min volume {self.min_volume:.3g} m^3"
        )
        return "\n".join([text, *("  " + f for f in self.failures)])


def _number(pattern: str, text: str) -> float:
    m = re.findall(pattern, text)
    return float(m[-1]) if m else float("nan")


def parse_check_mesh(text: str, log: Path | None = None) -> MeshReport:
    """Read the checkMesh output ``text`` (the last time checked when there are several)."""
    last = text.rfind("Checking geometry...")
    tail = text[last:] if last >= 0 else text
    failures = [ln.strip() for ln in tail.splitlines() if ln.strip().startswith("***")]
    box = re.search(r"Overall domain bounding box \(([^)]*)\) \(([^)]*)\)", tail)
    bounds = None
    if box:
        lo, hi = (tuple(float(v) for v in g.split()) for g in box.groups())
        bounds = (lo, hi)
    dirs = re.search(r"geometric \(non-empty/wedge\) directions \((\d) (\d) (\d)\)", tail)
    return MeshReport(
        bounds=bounds,
        directions=tuple(int(v) for v in dirs.groups()) if dirs else None,
        ok="Mesh OK." in tail and not failures,
        cells=int(_number(r"\n\s*cells:\s+(\d+)", text)),
        max_non_orthogonality=_number(
            r"Mesh non-orthogonality Max:\s*([-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?)", tail
        ),
        max_skewness=_number(r"Max skewness = ([-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?)", tail),
        max_aspect_ratio=_number(r"Max aspect ratio = ([-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?)", tail),
        min_volume=_number(r"Min volume = ([-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?)", tail),
        failures=failures,
        log=log,
    )


def check_mesh(case: Path, time: str | None = None, log: Path | None = None) -> MeshReport:
    """Run checkMesh on ``case`` (at ``time``: a time name, "latestTime", or the mesh in
    constant) and parse its report. Failed checks are reported, not raised."""
    case = Path(case)
    args = (
        ["-constant"]
        if time is None
        else (["-latestTime"] if time == "latestTime" else ["-time", time])
    )
    log = log or case / ("log.checkMesh" if time is None else f"log.checkMesh.{time}")
    run_utility("checkMesh", case, args, log=log, check=False)
    return parse_check_mesh(Path(log).read_text(errors="replace"), Path(log))
