"""Finding and running OpenFOAM executables: environment, logs, errors with the log tail,
and the time directories they write."""

from __future__ import annotations

import os
import shutil
import subprocess
from collections.abc import Sequence
from pathlib import Path

__all__ = [
    "FoamError",
    "FOAM_DIR",
    "foam_env",
    "have_openfoam",
    "log_tail",
    "run_utility",
    "time_directories",
]

#: Installation directory of the Debian OpenFOAM package (``WM_PROJECT_DIR``).
FOAM_DIR = Path("/usr/share/openfoam")


class FoamError(RuntimeError):
    """An OpenFOAM executable failed. ``log`` is the log file, ``tail`` its last lines."""

    def __init__(self, message: str, log: Path | None = None, tail: str = ""):
        self.log = log
        self.tail = tail
        text = message
        if log is not None:
            text += f"\n(log: {log})"
        if tail:
            text += "\n--- last lines of the log ---\n" + tail
        super().__init__(text)


def foam_env(extra: dict[str, str] | None = None) -> dict[str, str]:
    """Process environment for an OpenFOAM executable.

    Sets ``WM_PROJECT_DIR`` (the executables look up ``etc/controlDict`` there) unless
    the caller's environment already has it, and adds ``extra`` on top.
    """
    env = dict(os.environ)
    env.setdefault("WM_PROJECT_DIR", str(FOAM_DIR))
    env.setdefault("FOAM_SIGFPE", "true")
    if extra:
        env.update(extra)
    return env


def have_openfoam(executable: str = "pimpleFoam") -> bool:
    """True when ``executable`` is on PATH."""
    return shutil.which(executable) is not None


def log_tail(path: Path, lines: int = 30) -> str:
    """The last ``lines`` lines of a text file ("" when it does not exist)."""
    try:
        with open(path, "rb") as fh:
            fh.seek(0, os.SEEK_END)
            size = fh.tell()
            fh.seek(max(0, size - 64 * 1024))
            text = fh.read().decode(errors="replace")
    except OSError:
        return ""
    return "\n".join(text.splitlines()[-lines:])


def run_utility(
    name: str,
    case: Path,
    args: Sequence[str] = (),
    log: Path | None = None,
    check: bool = True,
) -> subprocess.CompletedProcess[bytes]:
    """Run an OpenFOAM utility on ``case``, its output going to ``log`` (``log.<name>``).

    Raises
    ------
    FoamError
        When the executable is missing, or ``check`` and it exits non-zero or prints
        ``FOAM FATAL``.
    """
    case = Path(case)
    exe = shutil.which(name)
    if exe is None:
        raise FoamError(f"{name}: not found on PATH (is the Debian 'openfoam' package installed?)")
    log = Path(log) if log is not None else case / f"log.{name}"
    with open(log, "wb") as out:
        proc = subprocess.run(
            [exe, "-case", str(case), *args],
            stdout=out,
            stderr=subprocess.STDOUT,
            env=foam_env(),
            check=False,
        )
    if check:
        text = log.read_text(errors="replace")
        if proc.returncode != 0 or "FOAM FATAL" in text:
            raise FoamError(
                f"{name} failed on {case} (exit code {proc.returncode})", log, log_tail(log)
            )
    return proc


def time_directories(path: str | Path) -> list[tuple[float, Path]]:
    """The subdirectories of ``path`` named by a time (a case's or a function object's
    output), with their times, earliest first."""
    out = []
    for d in Path(path).iterdir():
        try:
            t = float(d.name)
        except ValueError:
            continue
        if d.is_dir():
            out.append((t, d))
    return sorted(out, key=lambda item: item[0])
