"""Reading a rotation record (the beam solver's ``beam.npz``) into the paper's layout.

Keys read (SI units):

``t`` (nt,) s; ``s`` (ns,) arc length from the clamp, m; ``axial`` (ns,) axial
coordinate of each station on the undeformed axis, m (optional; used as x when
present, else ``x = clamp_x + s`` with ``clamp_x`` given); ``psi`` (nt, ns) rad,
time first; and optionally ``voltage`` (nt,) V and the scalars ``theta`` (N m/V),
``capacitance_per_length`` (F/m), ``resistance`` (Ohm).

Every problem is reported as one line naming the file, the key and what is wrong.
"""

from __future__ import annotations

import math
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["RecordError", "PsiRecord", "load_record"]


class RecordError(ValueError):
    """A record file that cannot be used; the message is one line."""


@dataclass(frozen=True)
class PsiRecord:
    """A rotation field with its stations and circuit constants.

    Attributes
    ----------
    path : str
    t : (nt,) array, s
    x : (nx,) array, m
        Axial station coordinates.
    Q : (nx, nt) array, rad
        Rotation field in the paper's layout (the npz ``psi`` transposed).
    x_source : str
        ``"axial"`` or ``"clamp_x + s"``.
    theta, c, R : float or None
        Circuit constants stored in the file (None when absent).
    voltage : (nt,) array or None, V
        The solver's own voltage, when it had a circuit.
    outcome : str or None
        ``"no flutter"`` when the run that wrote it ended on a decaying motion.
    keys : tuple of str
        All keys of the file.
    """

    path: str
    t: np.ndarray
    x: np.ndarray
    Q: np.ndarray
    x_source: str
    theta: float | None = None
    c: float | None = None
    R: float | None = None
    voltage: np.ndarray | None = None
    keys: tuple[str, ...] = field(default_factory=tuple)
    outcome: str | None = None


def _fail(path, msg: str):
    raise RecordError(f"{path}: {msg}")


def _vector(path, data, key: str, n: int | None = None, increasing: bool = False) -> np.ndarray:
    arr = np.asarray(data[key])
    if arr.dtype.kind not in "fiu":
        _fail(path, f"key '{key}' has dtype {arr.dtype}, expected numbers")
    arr = arr.astype(float)
    if arr.ndim != 1 or (n is not None and arr.size != n):
        want = f"({n},)" if n is not None else "a 1-D array"
        _fail(path, f"key '{key}' has shape {arr.shape}, expected {want}")
    if arr.size < 2:
        _fail(path, f"key '{key}' has {arr.size} values, at least 2 are needed")
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        _fail(path, f"key '{key}' holds {arr[bad[0]]} at index {bad[0]}")
    if increasing:
        steps = np.flatnonzero(np.diff(arr) <= 0.0)
        if steps.size:
            k = int(steps[0])
            _fail(
                path,
                f"key '{key}' must increase strictly, but [{k}]={arr[k]!r} "
                f">= [{k + 1}]={arr[k + 1]!r}",
            )
    return arr


def _scalar(path, data, key: str, positive: bool) -> float | None:
    if key not in data:
        return None
    arr = np.asarray(data[key])
    if arr.size != 1 or arr.dtype.kind not in "fiu":
        _fail(path, f"key '{key}' must be one number, got shape {arr.shape} of dtype {arr.dtype}")
    v = float(arr.reshape(()))
    if not math.isfinite(v) or (positive and v <= 0.0) or v == 0.0:
        rule = "positive and finite" if positive else "finite and non-zero"
        _fail(path, f"key '{key}' must be {rule}, got {v!r}")
    return v


def load_record(path, clamp_x: float | None = None) -> PsiRecord:
    """Read and check a rotation record.

    Parameters
    ----------
    path : str or Path
        An ``.npz`` file with the keys described in the module docstring.
    clamp_x : float or None, m
        Axial coordinate of the clamp, used as ``x = clamp_x + s`` when the file
        has no ``axial`` key (such a file without ``clamp_x`` is refused).

    Returns
    -------
    PsiRecord

    Raises
    ------
    RecordError
        One line naming the file and the first problem found.
    """
    path = Path(path)
    try:
        npz = np.load(path, allow_pickle=False)
        if not isinstance(npz, np.lib.npyio.NpzFile):
            _fail(path, "holds a single array, expected an .npz archive with keys t, s, psi")
        with npz:
            data = {k: npz[k] for k in npz.files}
    except FileNotFoundError:
        _fail(path, "no such file")
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as exc:
        if isinstance(exc, RecordError):
            raise
        first = str(exc).splitlines()[0] if str(exc) else ""
        _fail(path, f"cannot read as .npz ({type(exc).__name__}: {first})")
    missing = [k for k in ("t", "psi") if k not in data]
    if "s" not in data and "axial" not in data:
        missing.append("s")
    if missing:
        _fail(
            path,
            f"missing key(s) {', '.join(missing)} (found: {', '.join(sorted(data)) or 'none'})",
        )
    t = _vector(path, data, "t", increasing=True)
    if "axial" in data:
        x = _vector(path, data, "axial", increasing=True)
        x_source = "axial"
    else:
        if clamp_x is None:
            _fail(
                path,
                "has no key 'axial': give the clamp's axial coordinate (--clamp-x) to "
                "place the stations at clamp_x + s",
            )
        if not math.isfinite(float(clamp_x)):
            _fail(path, f"clamp_x must be finite, got {clamp_x!r}")
        x = float(clamp_x) + _vector(path, data, "s", increasing=True)
        x_source = "clamp_x + s"
    if "s" in data and "axial" in data:
        _vector(path, data, "s", n=x.size, increasing=True)
    psi = np.asarray(data["psi"])
    if psi.dtype.kind not in "fiu":
        _fail(path, f"key 'psi' has dtype {psi.dtype}, expected numbers")
    if psi.shape != (t.size, x.size):
        _fail(
            path,
            f"key 'psi' has shape {psi.shape}, expected (nt, ns) = ({t.size}, {x.size}) "
            "(time first)",
        )
    psi = psi.astype(float)
    bad = np.argwhere(~np.isfinite(psi))
    if bad.size:
        k, i = bad[0]
        _fail(
            path,
            f"key 'psi' holds {psi[k, i]} at time sample {k}, station {i} "
            f"({int(bad.shape[0])} such values)",
        )
    voltage = _vector(path, data, "voltage", n=t.size) if "voltage" in data else None
    return PsiRecord(
        path=str(path),
        t=t,
        x=x,
        Q=np.ascontiguousarray(psi.T),
        x_source=x_source,
        theta=_scalar(path, data, "theta", positive=False),
        c=_scalar(path, data, "capacitance_per_length", positive=True),
        R=_scalar(path, data, "resistance", positive=True),
        voltage=voltage,
        keys=tuple(sorted(data)),
        outcome=str(data["outcome"]) if "outcome" in data else None,
    )
