"""Acceleration of the fixed-point iteration of a partitioned, strongly coupled step.

The unknown is the structure's interface displacement x (any array shape; it is
treated as one flat vector). One coupling iteration k of a time step evaluates

    x~_k = H(x_k)        (fluid with the interface at x_k, then structure)
    r_k  = x~_k - x_k    (interface residual)

and an accelerator proposes x_{k+1}. Methods:

- :class:`ConstantRelaxation`  x_{k+1} = x_k + omega r_k (for tests: unstable with
  strong added mass).
- :class:`Aitken`              dynamic relaxation, Irons-Tuck form.
- :class:`IQNILS`              interface quasi-Newton with an inverse Jacobian from
  least squares (Degroote et al. 2009), reusing past time steps, QR filtered.

Use from a coupling driver (one time step)::

    acc.start_step()
    x = predictor
    done = False
    for _ in range(max_iterations):
        x_tilde = H(x)
        done = acc.converged(x, x_tilde)
        if done:
            break
        x = acc.update(x, x_tilde)
    acc.end_step(converged=done)

``converged`` and ``update`` may both be given the same pair in one iteration: a
pair identical to the latest one is the same iteration and is counted once.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike

from .secant_columns import FilterName, QRMode, SecantColumns

__all__ = [
    "Accelerator",
    "AcceleratorStats",
    "ConstantRelaxation",
    "Aitken",
    "IQNILS",
    "ACCELERATORS",
]

State = dict[str, np.ndarray]


@dataclass(frozen=True)
class AcceleratorStats:
    """What happened in the current time step (or the last one, once ended).

    Attributes
    ----------
    step : int
        Index of the time step, counted from 0 (-1 before the first step).
    iterations : int
        Coupling iterations seen in this step (distinct (x, x_tilde) pairs).
    residual_norms : tuple of float
        ||r_k||_2 for each iteration, same unit as x.
    relative_residuals : tuple of float
        ||r_k||_2 / ||x_tilde_k||_2 for each iteration (inf when x_tilde = 0, r != 0).
    converged : bool or None
        As passed to ``end_step``; None while the step is open.
    columns_used : int
        Columns in the last least-squares solve; 0 when the last update relaxed.
    columns_filtered : int
        Columns removed in this step: zero columns and those taken out by the filter.
    columns_stored : int
        Columns held now, this step's and those reused from past steps.
    omega : float or None
        Relaxation factor of the last update of this step; None when it was a
        quasi-Newton one or there was none yet.
    """

    step: int
    iterations: int
    residual_norms: tuple[float, ...]
    relative_residuals: tuple[float, ...]
    converged: bool | None
    columns_used: int
    columns_filtered: int
    columns_stored: int
    omega: float | None


class Accelerator(ABC):
    """Common life cycle, checks and bookkeeping of all accelerators.

    Parameters
    ----------
    tol : float
        Relative tolerance: converged when ||r|| <= tol ||x_tilde||.
    atol : float
        Absolute floor, same unit as x: also converged when ||r|| <= atol, so that
        a step with x_tilde close to 0 (structure at rest) can converge.
    """

    kind: ClassVar[str]

    def __init__(self, *, tol: float = 1.0e-5, atol: float = 1.0e-12) -> None:
        problems = []
        if not tol > 0.0:
            problems.append(f"tol must be > 0, got {tol!r}")
        if not atol >= 0.0:
            problems.append(f"atol must be >= 0, got {atol!r}")
        self._raise_if(problems)
        self.tol = float(tol)
        self.atol = float(atol)
        self._shape: tuple[int, ...] | None = None
        self._step = -1
        self._open = False
        self._step_converged: bool | None = None
        self._norms: list[float] = []  # ||r_k||, this step
        self._x_tilde_norms: list[float] = []  # ||x_tilde_k||, this step
        self._last_x: np.ndarray | None = None  # latest pair, flat
        self._last_x_tilde: np.ndarray | None = None
        self._proposal: np.ndarray | None = None  # update() answer for the latest pair
        self._columns_used = 0
        self._columns_filtered = 0
        self._omega: float | None = None

    # --------------------------------------------------------------- interface
    def start_step(self) -> None:
        """A new time step begins."""
        if self._open:
            raise RuntimeError(f"start_step: time step {self._step} was not ended (end_step)")
        self._step += 1
        self._open = True
        self._step_converged = None
        self._norms, self._x_tilde_norms = [], []
        self._last_x = self._last_x_tilde = self._proposal = None
        self._columns_used = self._columns_filtered = 0
        self._omega = None
        self._start_step()

    def update(self, x: ArrayLike, x_tilde: ArrayLike) -> np.ndarray:
        """One coupling iteration: the next interface displacement.

        Parameters
        ----------
        x : array
            Displacement the iteration started from (sent to the fluid).
        x_tilde : array, same shape
            Structure's answer H(x).

        Returns
        -------
        array, same shape as x
            x_{k+1}, a new array.
        """
        xf, xtf = self._observe(x, x_tilde, "update")
        if self._proposal is None:
            self._proposal = self._propose(xf, xtf, xtf - xf)
        assert self._shape is not None
        return self._proposal.reshape(self._shape).copy()

    def converged(self, x: ArrayLike, x_tilde: ArrayLike) -> bool:
        """Whether ||x_tilde - x|| <= max(tol ||x_tilde||, atol).

        The pair counts as an iteration (its information is used by the next
        update and kept when the step ends).
        """
        self._observe(x, x_tilde, "converged")
        return self._norms[-1] <= max(self.tol * self._x_tilde_norms[-1], self.atol)

    def end_step(self, converged: bool) -> None:
        """The time step ends; a converged step's information is kept for reuse."""
        if not self._open:
            raise RuntimeError("end_step: no time step is open (start_step)")
        self._open = False
        self._step_converged = bool(converged)
        self._end_step(bool(converged))

    @property
    def stats(self) -> AcceleratorStats:
        """Read-only statistics of the current or last time step."""
        norms = np.array(self._norms)
        scale = np.array(self._x_tilde_norms)
        with np.errstate(divide="ignore", invalid="ignore"):
            relative = np.where(scale > 0.0, norms / scale, np.where(norms > 0.0, np.inf, 0.0))
        return AcceleratorStats(
            step=self._step,
            iterations=len(self._norms),
            residual_norms=tuple(self._norms),
            relative_residuals=tuple(float(v) for v in relative),
            converged=self._step_converged,
            columns_used=self._columns_used,
            columns_filtered=self._columns_filtered,
            columns_stored=self._columns_stored(),
            omega=self._omega,
        )

    @property
    @abstractmethod
    def settings(self) -> dict[str, float | int | str]:
        """Constructor arguments, as given."""

    # ------------------------------------------------------------- checkpoints
    def state(self) -> State:
        """Everything needed to continue bit-identically, as plain numpy arrays.

        The flat ``{name: array}`` mapping can be written with ``numpy.savez``
        and read back with ``numpy.load`` (no pickling).
        """
        s: State = {"kind": np.array(self.kind)}
        for name, value in self.settings.items():
            s[f"settings.{name}"] = np.array(value)
        s["step"] = np.array(self._step)
        s["open"] = np.array(self._open)
        s["step_converged"] = np.array(
            -1 if self._step_converged is None else int(self._step_converged)
        )
        s["residual_norms"] = np.array(self._norms, dtype=float)
        s["x_tilde_norms"] = np.array(self._x_tilde_norms, dtype=float)
        s["columns_used"] = np.array(self._columns_used)
        s["columns_filtered"] = np.array(self._columns_filtered)
        optional = {
            "shape": None if self._shape is None else np.array(self._shape, dtype=np.int64),
            "last_x": self._last_x,
            "last_x_tilde": self._last_x_tilde,
            "proposal": self._proposal,
            "omega": None if self._omega is None else np.array(self._omega),
        }
        s.update({k: v.copy() for k, v in optional.items() if v is not None})
        s.update({f"method.{k}": np.array(v, copy=True) for k, v in self._state().items()})
        return s

    #: settings that decide when a step is done, not what the secant history holds: a
    #: warm start may change them (the accuracy study's coupling tolerance)
    _STOPPING = ("tol", "atol")

    def restore(self, state: Mapping[str, ArrayLike], *, new_tolerance: bool = False) -> None:
        """Continue from ``state()`` of an accelerator of the same kind and settings (but
        for its tolerances, with ``new_tolerance``)."""
        s = {k: np.asarray(v) for k, v in state.items()}
        kind = str(s.get("kind", ""))
        if kind != self.kind:
            raise ValueError(f"restore: the state is of a {kind!r} accelerator, not {self.kind!r}")
        problems = []
        for name, value in self.settings.items():
            if new_tolerance and name in self._STOPPING:
                continue
            stored = s.get(f"settings.{name}")
            if stored is None or stored.item() != value:
                shown = None if stored is None else stored.item()
                problems.append(f"{name}: stored {shown!r}, this accelerator has {value!r}")
        self._raise_if(problems, "restore: settings differ")
        self._step = int(s["step"])
        self._open = bool(s["open"])
        flag = int(s["step_converged"])
        self._step_converged = None if flag < 0 else bool(flag)
        self._norms = [float(v) for v in s["residual_norms"]]
        self._x_tilde_norms = [float(v) for v in s["x_tilde_norms"]]
        self._columns_used = int(s["columns_used"])
        self._columns_filtered = int(s["columns_filtered"])
        self._shape = tuple(int(v) for v in s["shape"]) if "shape" in s else None
        self._last_x = s["last_x"].astype(float) if "last_x" in s else None
        self._last_x_tilde = s["last_x_tilde"].astype(float) if "last_x_tilde" in s else None
        self._proposal = s["proposal"].astype(float) if "proposal" in s else None
        self._omega = float(s["omega"]) if "omega" in s else None
        prefix = "method."
        self._restore({k[len(prefix) :]: v for k, v in s.items() if k.startswith(prefix)})

    @classmethod
    def from_state(cls, state: Mapping[str, ArrayLike]) -> Accelerator:
        """A new accelerator of the stored kind and settings, restored to ``state``."""
        kind = str(np.asarray(state["kind"]))
        if kind not in ACCELERATORS:
            raise ValueError(f"from_state: unknown kind {kind!r}; known: {sorted(ACCELERATORS)}")
        prefix = "settings."
        settings = {
            k[len(prefix) :]: np.asarray(v).item() for k, v in state.items() if k.startswith(prefix)
        }
        acc = ACCELERATORS[kind](**settings)
        acc.restore(state)
        return acc

    # ------------------------------------------------------ method-specific part
    def _start_step(self) -> None:  # noqa: B027 (optional hook)
        """Hook: a step begins."""

    @abstractmethod
    def _add_pair(self, x: np.ndarray, x_tilde: np.ndarray, r: np.ndarray) -> None:
        """Hook: a new pair (flat arrays, not to be modified) was seen."""

    @abstractmethod
    def _propose(self, x: np.ndarray, x_tilde: np.ndarray, r: np.ndarray) -> np.ndarray:
        """Hook: x_{k+1} for the latest pair (flat, new array)."""

    def _end_step(self, converged: bool) -> None:  # noqa: B027 (optional hook)
        """Hook: a step ends."""

    def _columns_stored(self) -> int:
        return 0

    def _state(self) -> dict[str, Any]:
        return {}

    def _restore(self, state: dict[str, np.ndarray]) -> None:  # noqa: B027 (optional hook)
        """Hook: inverse of ``_state``."""

    # ----------------------------------------------------------------- helpers
    def _observe(
        self, x: ArrayLike, x_tilde: ArrayLike, where: str
    ) -> tuple[np.ndarray, np.ndarray]:
        """Check a pair and, when it is new, record it as the next iteration."""
        if not self._open:
            raise RuntimeError(f"{where}: no time step is open (start_step)")
        x = np.asarray(x, dtype=float)
        x_tilde = np.asarray(x_tilde, dtype=float)
        if x.shape != x_tilde.shape:
            raise ValueError(
                f"{where}: x has shape {x.shape} but x_tilde has shape {x_tilde.shape}"
            )
        if self._shape is None:
            if x.size == 0:
                raise ValueError(f"{where}: the interface vector is empty")
            self._shape = x.shape
        elif x.shape != self._shape:
            raise ValueError(
                f"{where}: interface shape changed from {self._shape} to {x.shape} "
                f"in coupling iteration {len(self._norms)} of time step {self._step}"
            )
        xf, xtf = x.reshape(-1), x_tilde.reshape(-1)
        for name, a in (("x", xf), ("x_tilde", xtf)):
            bad = ~np.isfinite(a)
            if bad.any():
                raise ValueError(
                    f"{where}: {name} has {int(bad.sum())} non-finite entries (first at flat "
                    f"index {int(np.argmax(bad))}) in coupling iteration {len(self._norms)} of "
                    f"time step {self._step} (both counted from 0)"
                )
        if (
            self._last_x is not None
            and self._last_x_tilde is not None
            and np.array_equal(xf, self._last_x)
            and np.array_equal(xtf, self._last_x_tilde)
        ):
            return self._last_x, self._last_x_tilde
        self._last_x, self._last_x_tilde = xf.copy(), xtf.copy()
        self._proposal = None
        r = self._last_x_tilde - self._last_x
        self._norms.append(float(np.linalg.norm(r)))
        self._x_tilde_norms.append(float(np.linalg.norm(self._last_x_tilde)))
        self._add_pair(self._last_x, self._last_x_tilde, r)
        return self._last_x, self._last_x_tilde

    @staticmethod
    def _raise_if(problems: list[str], head: str = "invalid settings") -> None:
        if problems:
            raise ValueError(f"{head}: " + "; ".join(problems))


class ConstantRelaxation(Accelerator):
    """x_{k+1} = x_k + omega r_k. Diverges with strong added mass: for tests only.

    Parameters
    ----------
    omega : float
        Relaxation factor, > 0.
    tol, atol : float
        See :class:`Accelerator`.
    """

    kind = "constant"

    def __init__(self, omega: float = 0.5, *, tol: float = 1.0e-5, atol: float = 1.0e-12) -> None:
        super().__init__(tol=tol, atol=atol)
        self._raise_if([] if omega > 0.0 else [f"omega must be > 0, got {omega!r}"])
        self.omega = float(omega)

    @property
    def settings(self) -> dict[str, float | int | str]:
        return {"omega": self.omega, "tol": self.tol, "atol": self.atol}

    def _add_pair(self, x: np.ndarray, x_tilde: np.ndarray, r: np.ndarray) -> None:
        pass

    def _propose(self, x: np.ndarray, x_tilde: np.ndarray, r: np.ndarray) -> np.ndarray:
        self._omega = self.omega
        return x + self.omega * r


class Aitken(Accelerator):
    """Dynamic relaxation, Irons-Tuck form of Aitken's delta-squared method.

    Within a time step (Kuettler and Wall 2008, Comput. Mech. 43, Eq. 44)

        omega_k = -omega_{k-1} r_{k-1}^T (r_k - r_{k-1}) / ||r_k - r_{k-1}||^2,
        x_{k+1} = x_k + omega_k r_k,

    clipped to |omega_k| <= omega_max. Each step starts, as in preCICE, from
    sign(omega_last) * min(omega0, |omega_last|), the first step from omega0.

    Parameters
    ----------
    omega0 : float
        Initial relaxation factor, 0 < omega0 <= omega_max.
    omega_max : float
        Bound on |omega|.
    tol, atol : float
        See :class:`Accelerator`.
    """

    kind = "Aitken"

    def __init__(
        self,
        omega0: float = 0.1,
        omega_max: float = 1.0,
        *,
        tol: float = 1.0e-5,
        atol: float = 1.0e-12,
    ) -> None:
        super().__init__(tol=tol, atol=atol)
        problems = []
        if not omega0 > 0.0:
            problems.append(f"omega0 must be > 0, got {omega0!r}")
        if not omega_max >= omega0:
            problems.append(f"omega_max must be >= omega0 = {omega0!r}, got {omega_max!r}")
        self._raise_if(problems)
        self.omega0 = float(omega0)
        self.omega_max = float(omega_max)
        self._r_previous: np.ndarray | None = None  # residual of the pair before the latest
        self._r_latest: np.ndarray | None = None
        self._omega_step = self.omega0  # factor of the previous update (or the step's start)

    @property
    def settings(self) -> dict[str, float | int | str]:
        return {
            "omega0": self.omega0,
            "omega_max": self.omega_max,
            "tol": self.tol,
            "atol": self.atol,
        }

    def _start_step(self) -> None:
        self._r_previous = self._r_latest = None
        w = self._omega_step
        self._omega_step = float(np.copysign(min(self.omega0, abs(w)), w))

    def _add_pair(self, x: np.ndarray, x_tilde: np.ndarray, r: np.ndarray) -> None:
        self._r_previous, self._r_latest = self._r_latest, r

    def _propose(self, x: np.ndarray, x_tilde: np.ndarray, r: np.ndarray) -> np.ndarray:
        omega = self._omega_step
        if self._r_previous is not None:
            dr = r - self._r_previous
            dr2 = float(dr @ dr)
            if dr2 > 0.0:
                candidate = -omega * float(self._r_previous @ dr) / dr2
                if np.isfinite(candidate):
                    omega = float(np.clip(candidate, -self.omega_max, self.omega_max))
        self._omega_step = self._omega = omega
        return x + omega * r

    def _state(self) -> dict[str, Any]:
        s: dict[str, Any] = {"omega_step": self._omega_step}
        if self._r_previous is not None:
            s["r_previous"] = self._r_previous
        if self._r_latest is not None:
            s["r_latest"] = self._r_latest
        return s

    def _restore(self, state: dict[str, np.ndarray]) -> None:
        self._omega_step = float(state["omega_step"])
        self._r_previous = state["r_previous"].astype(float) if "r_previous" in state else None
        self._r_latest = state["r_latest"].astype(float) if "r_latest" in state else None


class IQNILS(Accelerator):
    """Interface quasi-Newton, inverse Jacobian from least squares (IQN-ILS).

    Degroote, Bathe, Vierendeels (2009), Comput. Struct. 87, 793-801; with reuse
    of past time steps and QR filtering as in preCICE (Haelterman et al. 2016,
    Comput. Struct. 171). With V (residual differences) and W (differences of
    x_tilde) built from this step's iterations and those of the last ``reuse``
    converged steps, newest column first,

        c       = argmin ||V c + r_k||_2    (economic QR of V, filtered)
        x_{k+1} = x_tilde_k + W c.

    With fewer than ``min_columns`` columns (the first iteration of the first
    step; of every step when reuse = 0) it relaxes: x_{k+1} = x_k + omega0 r_k.

    Parameters
    ----------
    omega0 : float
        Relaxation factor when there are too few columns, > 0.
    reuse : int
        Number of past converged time steps whose columns are kept, >= 0.
    filter : {"QR2", "QR1"}
        QR2: drop column i if |R_ii| < eps ||v_i||; QR1: if |R_ii| < eps ||R||_F.
        The newest column is always kept.
    eps : float
        Filter limit, 0 < eps < 1.
    min_columns : int
        Fewest columns for a quasi-Newton update, >= 1.
    qr : {"update", "recompute"}
        Update Q, R when a column is added (qr_insert, default) or recompute them.
    tol, atol : float
        See :class:`Accelerator`.

    Notes
    -----
    A time step that ends unconverged contributes no columns (its secant
    information is the least trustworthy). A step counts towards ``reuse``
    even when it added no column.

    QR1's limit is relative to the largest (oldest) columns, while residual
    differences shrink as a step converges, so it removes the newer information
    first: it needs an eps of about 1e-6 and, with reuse and tight tolerances,
    can still stall (measured, nonlinear added-mass problem, n = 30, reuse 4,
    tol 1e-8: 5-64 iterations a step against 4-24 with QR2, eps 1e-2). Prefer QR2.
    """

    kind = "IQN-ILS"

    def __init__(
        self,
        omega0: float = 0.1,
        reuse: int = 8,
        filter: FilterName = "QR2",
        eps: float = 1.0e-2,
        min_columns: int = 1,
        qr: QRMode = "update",
        *,
        tol: float = 1.0e-5,
        atol: float = 1.0e-12,
    ) -> None:
        super().__init__(tol=tol, atol=atol)
        problems = []
        if not omega0 > 0.0:
            problems.append(f"omega0 must be > 0, got {omega0!r}")
        if not (isinstance(reuse, (int, np.integer)) and reuse >= 0):
            problems.append(f"reuse must be an integer >= 0, got {reuse!r}")
        if filter not in ("QR1", "QR2"):
            problems.append(f"filter must be 'QR1' or 'QR2', got {filter!r}")
        if not 0.0 < eps < 1.0:
            problems.append(f"eps must lie in (0, 1), got {eps!r}")
        if not (isinstance(min_columns, (int, np.integer)) and min_columns >= 1):
            problems.append(f"min_columns must be an integer >= 1, got {min_columns!r}")
        if qr not in ("update", "recompute"):
            problems.append(f"qr must be 'update' or 'recompute', got {qr!r}")
        self._raise_if(problems)
        self.omega0 = float(omega0)
        self.reuse = int(reuse)
        self.filter: FilterName = filter
        self.eps = float(eps)
        self.min_columns = int(min_columns)
        self.qr: QRMode = qr
        self._columns: SecantColumns | None = None  # created with the first pair
        self._r_ref: np.ndarray | None = None  # previous pair of this step
        self._x_tilde_ref: np.ndarray | None = None

    @property
    def settings(self) -> dict[str, float | int | str]:
        return {
            "omega0": self.omega0,
            "reuse": self.reuse,
            "filter": self.filter,
            "eps": self.eps,
            "min_columns": self.min_columns,
            "qr": self.qr,
            "tol": self.tol,
            "atol": self.atol,
        }

    def _start_step(self) -> None:
        self._r_ref = self._x_tilde_ref = None

    def _add_pair(self, x: np.ndarray, x_tilde: np.ndarray, r: np.ndarray) -> None:
        if self._columns is None:
            self._columns = SecantColumns(r.size, self.filter, self.eps, self.qr)
        if self._r_ref is not None and self._x_tilde_ref is not None:
            scale = max(float(np.linalg.norm(r)), float(np.linalg.norm(self._r_ref)))
            added = self._columns.insert_newest(r - self._r_ref, x_tilde - self._x_tilde_ref, scale)
            self._columns_filtered += self._columns.apply_filter() if added else 1
        self._r_ref, self._x_tilde_ref = r, x_tilde

    def _propose(self, x: np.ndarray, x_tilde: np.ndarray, r: np.ndarray) -> np.ndarray:
        columns = self._columns
        assert columns is not None
        self._columns_filtered += columns.apply_filter()
        if columns.m < self.min_columns:
            self._columns_used, self._omega = 0, self.omega0
            return x + self.omega0 * r
        self._columns_used, self._omega = columns.m, None
        return x_tilde + columns.W @ columns.solve(r)

    def _end_step(self, converged: bool) -> None:
        if self._columns is not None:
            self._columns.commit_step(keep=converged, reuse=self.reuse)

    def _columns_stored(self) -> int:
        return 0 if self._columns is None else self._columns.m

    def _state(self) -> dict[str, Any]:
        s: dict[str, Any] = {}
        if self._columns is not None:
            s.update({f"columns.{k}": v for k, v in self._columns.state().items()})
        if self._r_ref is not None and self._x_tilde_ref is not None:
            s["r_ref"], s["x_tilde_ref"] = self._r_ref, self._x_tilde_ref
        return s

    def _restore(self, state: dict[str, np.ndarray]) -> None:
        prefix = "columns."
        columns = {k[len(prefix) :]: v for k, v in state.items() if k.startswith(prefix)}
        self._columns = None
        if columns:
            n = int(np.asarray(columns["V"]).shape[0])
            self._columns = SecantColumns(n, self.filter, self.eps, self.qr)
            self._columns.restore(columns)
        self._r_ref = state["r_ref"].astype(float) if "r_ref" in state else None
        self._x_tilde_ref = state["x_tilde_ref"].astype(float) if "x_tilde_ref" in state else None


ACCELERATORS: dict[str, type[Accelerator]] = {
    cls.kind: cls for cls in (ConstantRelaxation, Aitken, IQNILS)
}
