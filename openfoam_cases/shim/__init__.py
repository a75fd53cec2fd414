"""Building and finding the poll shim (``fastsleep.c``, see its comment for why)."""

from __future__ import annotations

import os
import shutil
import subprocess
import warnings
from pathlib import Path

from peh_io import atomic_path

__all__ = ["ShimError", "shim_path", "build_shim", "find_shim", "warn_no_shim"]

SOURCE = "fastsleep.c"


class ShimError(RuntimeError):
    """The shim could not be compiled."""


def shim_path() -> Path:
    """Where the compiled shim lives: ``$PEH_ACC_CACHE`` or ``~/.cache/peh-acc``."""
    root = os.environ.get("PEH_ACC_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "peh-acc"
    )
    return Path(root) / "libfastsleep.so"


def build_shim(target: Path | None = None, compiler: str | None = None) -> Path:
    """Compile ``fastsleep.c`` into a shared object with the system C compiler.

    Returns
    -------
    Path of the shared object (written atomically).

    Raises
    ------
    ShimError
        When no compiler is found or compilation fails (the message has its output).
    """
    target = Path(target) if target is not None else shim_path()
    cc = compiler or os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        raise ShimError("no C compiler found (set CC, or install gcc)")
    src = Path(__file__).parent / SOURCE
    with atomic_path(target) as tmp:
        proc = subprocess.run(
            [cc, "-shared", "-fPIC", "-O2", "-o", str(tmp), str(src)],
            capture_output=True,
            text=True,
            check=False,
        )
        if proc.returncode != 0:
            raise ShimError(f"{cc} failed on {SOURCE} (exit {proc.returncode}):\n{proc.stderr}")
    return target


def find_shim() -> Path | None:
    """The compiled shim when it exists (``None`` otherwise)."""
    path = shim_path()
    return path if path.is_file() else None


_warned = False


def warn_no_shim() -> None:
    """Warn, once per process, that exchanges will take about a second each."""
    global _warned
    if not _warned:
        _warned = True
        warnings.warn(
            f"poll shim not found at {shim_path()}: every fluid exchange waits about 1 s. "
            "Build it with 'python -m openfoam_cases build-shim'.",
            RuntimeWarning,
            stacklevel=3,
        )
