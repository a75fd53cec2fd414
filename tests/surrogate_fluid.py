"""A fluid stand-in with the hand-over semantics of pimpleFoam's lumpedPoint coupling.

Transverse force -m_a a on every lumped point, with a the backward-difference
acceleration of the motion it was given: a pure added mass, the hardest part of
the real flag's coupling (added-mass ratio ~5, where explicit coupling diverges).
It keeps time like pimpleFoam does: the first hand-over of a step carries the
forces of the state that ended the step before; the outer loop of a step ends
when the motion it is given stops changing, or after ``max_outer`` correctors.
"""

from __future__ import annotations

import numpy as np

from openfoam_cases.run import Exchange


class AddedMassFluid:
    def __init__(self, rest, normal, added_mass, dt, steps, max_outer=30, motion_tol=1e-9):
        self.rest = np.asarray(rest, dtype=float)
        self.normal = np.asarray(normal, dtype=float)
        self.m = np.asarray(added_mass, dtype=float)  # kg per metre of width, per point
        self.dt, self.steps, self.max_outer, self.tol = dt, steps, max_outer, motion_tol
        n = self.rest.shape[0]
        self.w_prev = np.zeros(n)  # transverse displacement at step n-1
        self.w_now = np.zeros(n)  # at step n
        self.w_iter: np.ndarray | None = None
        self.w_last: np.ndarray | None = None
        self.index = 0
        self.corrector = 0
        self.outer_counts: list[int] = []

    def _force(self, w):
        a = (w - 2.0 * self.w_now + self.w_prev) / self.dt**2
        return -(self.m * a)[:, None] * self.normal[None, :]

    def wait_forces(self):
        n = self.rest.shape[0]
        if self.index == 0:  # start-up: forces of the initial field
            self.index = 1
            return Exchange(self.dt, 1, 0, True, np.zeros((n, 2)), np.zeros(n))
        w = self.w_iter
        forces = self._force(w)
        self.corrector += 1
        still = self.w_last is not None and np.linalg.norm(w - self.w_last) <= self.tol * max(
            np.linalg.norm(w), 1e-30
        )
        self.w_last = w
        if still or self.corrector >= self.max_outer:
            self.outer_counts.append(self.corrector)
            self.w_prev, self.w_now = self.w_now, w
            self.index += 1
            self.corrector = 0
            self.w_last = None
            if self.index > self.steps:
                return None
            return Exchange(self.index * self.dt, self.index, 0, True, forces, np.zeros(n))
        t = self.index * self.dt
        return Exchange(t, self.index, self.corrector, False, forces, np.zeros(n))

    def send_motion(self, points, angles):
        self.w_iter = (np.asarray(points) - self.rest) @ self.normal
