"""The coupling interface seen from the beam: lumped points on beam nodes.

The fluid side reports a force (x, z) and a moment per lumped point and per metre
of width, and takes a position and a rotation per lumped point. Lumped points sit
on beam nodes, so loads go straight to nodal DOFs and the motion is read off
nodal DOFs. The interface unknown handed to the accelerator is the lumped-point
displacement with rotations scaled by the spacing of the points, so that
translations and rotations weigh alike in its norm.
"""

from __future__ import annotations

import numpy as np

from ..model import BeamModel

__all__ = ["InterfaceMap"]


class InterfaceMap:
    def __init__(self, model: BeamModel, s_points: np.ndarray):
        s_points = np.asarray(s_points, dtype=float)
        nodes = np.rint(s_points / model.length * (model.n_nodes - 1)).astype(int)
        off = np.abs(model.s_nodes[np.clip(nodes, 0, model.n_nodes - 1)] - s_points)
        if nodes.min() < 0 or nodes.max() >= model.n_nodes or off.max() > 1e-9 * model.length:
            raise ValueError(
                "lumped points must lie on beam nodes: got arc lengths "
                f"{s_points.tolist()} for {model.n_nodes - 1} elements of length "
                f"{model.length / (model.n_nodes - 1):g} m (choose beam.elements as a multiple "
                "of the lumped-point intervals)"
            )
        self.model = model
        self.nodes = nodes
        self.n = nodes.size
        self.scale = model.length / max(self.n - 1, 1)
        self.rest = model.elements.X[nodes]

    def loads(self, forces: np.ndarray, moments: np.ndarray) -> np.ndarray:
        """Nodal load vector (n_dofs,) from forces (n, 2) and moments (n,) per metre."""
        g = np.zeros(self.model.n_dofs)
        b = self.model.scene.beam.width
        g[3 * self.nodes] = b * forces[:, 0]
        g[3 * self.nodes + 1] = b * forces[:, 1]
        g[3 * self.nodes + 2] = b * moments
        return g

    def vector(self, d: np.ndarray) -> np.ndarray:
        """Interface unknown (3 n,) of the beam DOFs ``d``: (u, w, psi * spacing) per point."""
        nodal = d.reshape(-1, 3)[self.nodes]
        return np.concatenate([nodal[:, 0], nodal[:, 1], nodal[:, 2] * self.scale])

    def motion(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Positions (n, 2) and rotations (n,) of the lumped points for an interface vector."""
        n = self.n
        points = self.rest + np.stack([x[:n], x[n : 2 * n]], axis=1)
        return points, x[2 * n :] / self.scale
