"""Finding and running OpenFOAM executables: environment, logs, errors with the log tail,
and the time directories they write."""

from __future__ import annotations

import contextlib
import io
import os
import shutil
import subprocess
from collections.abc import Iterator, Sequence
from pathlib import Path

from foamlib import FoamCase

__all__ = [
    "FoamError",
    "FOAM_DIR",
    "foam_env",
    "foamlib_runs",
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


@contextlib.contextmanager
def foamlib_runs() -> Iterator[None]:
    """Where foamlib starts an OpenFOAM executable: with the Debian installation's
    environment (foamlib passes this process's on, and Debian's executables need
    ``WM_PROJECT_DIR``), and its progress bar kept off stdout, where our CLIs print
    their JSON."""
    for key, value in foam_env().items():
        os.environ.setdefault(key, value)
    with contextlib.redirect_stdout(io.StringIO()):
        yield


def run_utility(
    name: str,
    case: Path,
    args: Sequence[str] = (),
    log: Path | None = None,
    check: bool = True,
) -> int:
    """Run an OpenFOAM utility on ``case`` through foamlib (``FoamCase.run``, serial), its
    output going to ``log`` (``log.<name>``, written anew). Returns the exit code. It runs
    in the case folder: a path among ``args`` must be absolute.

    Ours on top of foamlib's (besides :func:`foamlib_runs`): a missing executable named
    as such, and a failure that carries the log's tail, also when the utility printed
    ``FOAM FATAL`` and still exited 0 (some of them do).

    Raises
    ------
    FoamError
        When the executable is missing, or ``check`` and it exits non-zero or prints
        ``FOAM FATAL``.
    """
    case = Path(case)
    if shutil.which(name) is None:
        raise FoamError(f"{name}: not found on PATH (is the Debian 'openfoam' package installed?)")
    log = Path(log).absolute() if log is not None else case.absolute() / f"log.{name}"
    log.unlink(missing_ok=True)  # foamlib appends; a log holds one run
    try:
        with foamlib_runs():
            FoamCase(case).run([name, *args], cpus=1, check=True, log=log)
        code = 0
    except subprocess.CalledProcessError as err:
        code = err.returncode
    if check and (code != 0 or "FOAM FATAL" in log.read_text(errors="replace")):
        raise FoamError(f"{name} failed on {case} (exit code {code})", log, log_tail(log))
    return code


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
