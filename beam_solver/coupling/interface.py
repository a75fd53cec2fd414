"""The coupling interface seen from the beam: lumped points along the beam axis.

The fluid side reports a force (x, z) and a moment per lumped point and per metre
of width, and takes a position and a rotation per lumped point. A lumped point
at arc length s moves with the beam interpolated linearly between the nodes
around it (S, a sparse sampler), and its load goes to those nodes by the
transpose, g = S^T f: the two maps are work-conjugate, so the exchange neither
creates nor loses energy. On a node the maps are the identity.

A lumped point's zone moves as one rigid piece in the fluid. Its rotation is by
default the mean beam rotation over the zone (``rotation="zone"``; the zones end
half-way between points, as OpenFOAM shares the faces), and the zone's moment
returns spread over the zone by the transpose. The beam rotation at the point
itself (``"node"``) hands the fluid every kink of the beam there and puts the
whole moment on one node: a jump of M / EI in curvature that the fluid then sees
again through the point's rotation.

The interface unknown handed to the accelerator is the lumped-point
displacement with rotations scaled by the spacing of the points, so that
translations and rotations weigh alike in its norm.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ..model import BeamModel

__all__ = ["InterfaceMap"]


def _zone_means(model: BeamModel, s_points: np.ndarray) -> sp.csr_matrix:
    """(n, n_dofs) map of the beam DOFs to the mean rotation over each lumped point's zone.

    psi is linear between nodes, so the trapezoid rule over the nodes inside a zone and
    its two ends is exact.
    """
    ends = np.concatenate([[0.0], 0.5 * (s_points[1:] + s_points[:-1]), [model.length]])
    rows = []
    for a, b in zip(ends[:-1], ends[1:], strict=True):
        inner = model.s_nodes[(model.s_nodes > a) & (model.s_nodes < b)]
        knots = np.concatenate([[a], inner, [b]])
        w = np.zeros(knots.size)
        h = np.diff(knots)
        w[:-1] += 0.5 * h
        w[1:] += 0.5 * h
        _, _, S = model.sampler(knots)
        rows.append(sp.csr_matrix(w / (b - a)) @ S)
    return sp.vstack(rows, format="csr")


class InterfaceMap:
    def __init__(self, model: BeamModel, s_points: np.ndarray, rotation: str = "zone"):
        s_points = np.asarray(s_points, dtype=float)
        if s_points.ndim != 1 or s_points.size < 2:
            raise ValueError(f"lumped points: need at least 2 arc lengths, got {s_points!r}")
        tol = 1e-9 * model.length
        if s_points.min() < -tol or s_points.max() > model.length + tol:
            raise ValueError(
                f"lumped points: arc lengths {s_points.min():g} .. {s_points.max():g} m leave "
                f"the beam [0, {model.length:g}] m"
            )
        self.model = model
        self.s = s_points
        self.n = s_points.size
        if rotation not in ("zone", "node"):
            raise ValueError(f"rotation: expected 'zone' or 'node', got {rotation!r}")
        self.Su, self.Sw, at_points = model.sampler(s_points)
        self.Spsi = _zone_means(model, s_points) if rotation == "zone" else at_points
        self.scale = model.length / (self.n - 1)
        self.rest = model.elements.X[0] + s_points[:, None] * model.axis[None, :]

    def loads(self, forces: np.ndarray, moments: np.ndarray) -> np.ndarray:
        """Nodal load vector (n_dofs,) from forces (n, 2) and moments (n,) per metre."""
        b = self.model.scene.beam.width
        return b * (self.Su.T @ forces[:, 0] + self.Sw.T @ forces[:, 1] + self.Spsi.T @ moments)

    def vector(self, d: np.ndarray) -> np.ndarray:
        """Interface unknown (3 n,) of the beam DOFs ``d``: (u, w, psi * spacing) per point."""
        return np.concatenate([self.Su @ d, self.Sw @ d, (self.Spsi @ d) * self.scale])

    def motion(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Positions (n, 2) and rotations (n,) of the lumped points for an interface vector."""
        n = self.n
        points = self.rest + np.stack([x[:n], x[n : 2 * n]], axis=1)
        return points, x[2 * n :] / self.scale
