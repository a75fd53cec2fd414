"""Scatter of element vectors and matrices into global arrays, without loops over elements.

Node i carries DOFs 3i, 3i+1, 3i+2 = (u, w, psi); element e couples DOFs 3e .. 3e+5,
so every global matrix is banded with 5 sub- and 5 super-diagonals. Matrices are
assembled straight into LAPACK banded storage (``ab[u + i - j, j] = A[i, j]``) for
``scipy.linalg.solve_banded``, and into CSR for products.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.linalg.lapack import dgbsv

__all__ = ["Assembler", "BANDS", "solve_banded", "increment_ratio"]

BANDS = 5  # sub- and super-diagonals of every global matrix


class Assembler:
    def __init__(self, n_nodes: int):
        self.n_nodes = n_nodes
        self.n_dofs = 3 * n_nodes
        ne = n_nodes - 1
        local = np.arange(6)
        self.dofs = 3 * np.arange(ne)[:, None] + local[None, :]  # (ne, 6)
        a = local[:, None]
        b = local[None, :]
        # flat index of A[3e+a, 3e+b] in banded storage of shape (2*BANDS+1, n_dofs)
        self._band_index = ((BANDS + a - b)[None] * self.n_dofs + self.dofs[:, None, :]).ravel()
        self._rows = np.broadcast_to(self.dofs[:, :, None], (ne, 6, 6)).ravel()
        self._cols = np.broadcast_to(self.dofs[:, None, :], (ne, 6, 6)).ravel()

    def vector(self, fe: np.ndarray) -> np.ndarray:
        """Global vector (n_dofs,) from element vectors (ne, 6)."""
        return np.bincount(self.dofs.ravel(), weights=fe.ravel(), minlength=self.n_dofs)

    def gather(self, y: np.ndarray) -> np.ndarray:
        """Element vectors (ne, 6) of a global vector (n_dofs,)."""
        return y[self.dofs]

    def banded(self, ke: np.ndarray) -> np.ndarray:
        """Banded storage (2*BANDS+1, n_dofs) of the global matrix from element matrices."""
        size = (2 * BANDS + 1) * self.n_dofs
        ab = np.bincount(self._band_index, weights=ke.ravel(), minlength=size)
        return ab.reshape(2 * BANDS + 1, self.n_dofs)

    def sparse(self, ke: np.ndarray) -> sp.csr_matrix:
        """CSR global matrix from element matrices (ne, 6, 6)."""
        shape = (self.n_dofs, self.n_dofs)
        return sp.coo_matrix((ke.ravel(), (self._rows, self._cols)), shape=shape).tocsr()


def increment_ratio(dd: np.ndarray, d: np.ndarray, length: float) -> float:
    """Size of a Newton increment relative to the solution, translations and rotations apart.

    ``dd`` and ``d`` hold the free DOFs (u, w, psi per node, clamp excluded). The
    residual alone is a poor stopping test here: EA / EI ~ 1e8 makes its round-off
    floor far above any useful tolerance, while the increment reaches machine level.
    """
    dd = dd.reshape(-1, 3)
    d = d.reshape(-1, 3)
    trans = np.max(np.abs(dd[:, :2])) / max(np.max(np.abs(d[:, :2])), 1e-12 * length)
    rot = np.max(np.abs(dd[:, 2])) / max(np.max(np.abs(d[:, 2])), 1e-12)
    return float(max(trans, rot))


def solve_banded(ab: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Solve A x = rhs for A in banded storage (2*BANDS+1, n), rhs (n,) or (n, k).

    LAPACK gbsv called directly: scipy.linalg.solve_banded adds checks and copies
    that cost as much as the factorisation at the sizes of a beam (n < 2000).
    """
    n = ab.shape[1]
    work = np.empty((3 * BANDS + 1, n), order="F")
    work[BANDS:] = ab
    _, _, x, info = dgbsv(BANDS, BANDS, work, rhs, overwrite_ab=1, overwrite_b=0)
    if info > 0:
        raise np.linalg.LinAlgError(f"singular tangent matrix (zero pivot at DOF {info})")
    return x
