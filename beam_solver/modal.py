"""Natural frequencies and mode shapes about the undeformed state.

Short circuit: K phi = omega^2 M phi. Open circuit (phi_el free, no current): the
circuit adds the rank-one stiffness theta^2 / C_p b b^T (from C_p phi = -theta b.d),
so the open-circuit modes solve (K + theta^2 / C_p b b^T) phi = omega^2 M phi.
"""

from __future__ import annotations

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
    shapes = np.zeros((n, model.n_dofs))
    shapes[:, free] = vec.T
    # sign convention: positive transverse tip displacement
    tip = shapes[:, -3:-1] @ model.normal
    shapes *= np.where(tip < 0.0, -1.0, 1.0)[:, None]
    return Modes(np.sqrt(np.maximum(w2, 0.0)) / (2.0 * np.pi), shapes)
