"""Natural frequencies and mode shapes about the undeformed state.

Short circuit: K phi = omega^2 M phi. Open circuit (phi_el free, no current): the
circuit adds the rank-one stiffness theta^2 / C_p b b^T (from C_p phi = -theta b.d),
so the open-circuit modes solve (K + theta^2 / C_p b b^T) phi = omega^2 M phi.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from .model import BeamModel

__all__ = ["Modes", "modes"]


@dataclass(frozen=True)
class Modes:
    frequencies_hz: np.ndarray  # (n,)
    shapes: np.ndarray  # (n, n_dofs), mass-normalised (phi^T M phi = 1), clamp DOFs zero

    @property
    def omega(self) -> np.ndarray:
        return 2.0 * np.pi * self.frequencies_hz


def modes(model: BeamModel, n: int, open_circuit: bool = False) -> Modes:
    """The ``n`` lowest modes of the beam (dense solve on the free DOFs)."""
    free = model.free
    if n < 1 or n > free.size:
        raise ValueError(f"number of modes must be in 1..{free.size}, got {n}")
    K = model.K0[free][:, free].toarray()
    M = model.M[free][:, free].toarray()
    if open_circuit:
        el = model.electrode
        if el is None:
            raise ValueError("open-circuit modes need a circuit in the scene")
        b = el.b[free]
        K = K + (el.theta**2 / el.C_p) * np.outer(b, b)
    w2, vec = sla.eigh(K, M, subset_by_index=[0, n - 1])
    w2, vec = _refine(K, M, w2, vec)
    shapes = np.zeros((n, model.n_dofs))
    shapes[:, free] = vec.T
    # sign convention: positive transverse tip displacement
    tip = shapes[:, -3:-1] @ model.normal
    shapes *= np.where(tip < 0.0, -1.0, 1.0)[:, None]
    return Modes(np.sqrt(np.maximum(w2, 0.0)) / (2.0 * np.pi), shapes)


def _refine(K: np.ndarray, M: np.ndarray, w2: np.ndarray, vec: np.ndarray, steps: int = 2):
    """Rayleigh-quotient iteration on each pair of the dense solve.

    The dense generalized solve factorises M, whose rotary inertia (7e-8 kg m against
    rhoA h) makes it ill-conditioned: the lowest frequency came out 1e-4 to 3e-4 off. A
    shifted solve with K - w2 M per step brings each pair to round-off.
    """
    w2, vec = w2.copy(), vec.copy()
    for k in range(w2.size):
        x = vec[:, k]
        for _ in range(steps):
            try:
                with warnings.catch_warnings():
                    # nearly singular by design: the error lies along the eigenvector
                    warnings.simplefilter("ignore", sla.LinAlgWarning)
                    y = sla.solve(K - w2[k] * M, M @ x, assume_a="sym")
            except (sla.LinAlgError, ValueError):
                break
            if not np.all(np.isfinite(y)):
                break
            x = y / np.sqrt(y @ (M @ y))
            w2[k] = (x @ (K @ x)) / (x @ (M @ x))
        vec[:, k] = x
    return w2, vec
