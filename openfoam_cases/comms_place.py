"""Where a run's exchange files live: the case's ``comms/`` or a fresh folder in memory.

A rename on ext4 costs about a millisecond, on tmpfs (/dev/shm) a tenth of that, and the
exchange renames twice a coupling iteration. A memory folder is copied back into
``<case>/comms`` and removed when the run ends, and the case points at ``<case>/comms``
again.
"""

from __future__ import annotations

import math
import os
import shutil
import tempfile
from pathlib import Path

from foamlib import FoamFile

__all__ = ["comms_mode", "place_comms", "release_comms"]

SHM = "/dev/shm"


def comms_mode(requested: str) -> str:
    """ "case" or "memory" for a request of "auto", "case" or "memory"."""
    if requested not in ("auto", "case", "memory"):
        raise ValueError(f"comms must be 'auto', 'case' or 'memory', got {requested!r}")
    if requested == "auto":
        return "memory" if os.access(SHM, os.W_OK) else "case"
    return requested


def place_comms(case: Path, mode: str, timeout: float, shim: bool) -> Path:
    """Make the exchange folder and point the case's coupler at it; returns it."""
    case = Path(case)
    if mode == "memory":
        comms = Path(tempfile.mkdtemp(prefix="peh-acc-comms-", dir=SHM))
    else:
        comms = case / "comms"
    with FoamFile(case / "system/lumpedPointMovement") as f:
        f["communication"]["commsDir"] = f'"{comms}"'
        # OpenFOAM counts its waiting in sleep() calls of waitInterval "seconds"; with the
        # shim each is a millisecond.
        f["communication"]["waitInterval"] = 1
        f["communication"]["timeOut"] = int(math.ceil(timeout * (1000 if shim else 1)))
    return comms


def release_comms(case: Path, comms: Path, mode: str) -> None:
    """Copy a memory folder's files into ``<case>/comms`` and remove it."""
    case, comms = Path(case), Path(comms)
    if mode != "memory" or not comms.is_dir():
        return
    (case / "comms").mkdir(exist_ok=True)
    for item in comms.iterdir():
        if item.is_file() and not item.name.startswith("."):
            shutil.copy2(item, case / "comms" / item.name)
    shutil.rmtree(comms, ignore_errors=True)
    with FoamFile(case / "system/lumpedPointMovement") as f:
        f["communication"]["commsDir"] = '"<case>/comms"'
