"""External loads of a structure-only scene as functions of time."""

from __future__ import annotations

import numpy as np

from peh_scene import Scene

from .model import BeamModel

__all__ = ["SceneLoads"]


class SceneLoads:
    """g(t) (n_dofs,): tip dead loads, gravity, a half-sine tip pulse and base-excitation
    inertia.

    Base excitation a_b(t) = A sin(2 pi f t) transverse to the undeformed axis is
    applied in the frame of the clamp: the load is -M r a_b(t), with r the rigid
    transverse translation. Positions are then relative to the moving clamp; psi is
    the same in both frames.
    """

    def __init__(self, model: BeamModel, scene: Scene):
        loads = scene.loads
        self.model = model
        self.static = np.zeros(model.n_dofs)
        self.pulse = None
        self.base = None
        if loads is not None:
            self.static = model.tip_load(loads.tip_force, loads.tip_moment)
            if any(loads.gravity):
                self.static = self.static + model.translation_load(loads.gravity)
            self.pulse = loads.pulse
            self.base = loads.base_acceleration
        self._tip_normal = np.zeros(model.n_dofs)
        self._tip_normal[-3:-1] = model.normal

    def base_acceleration(self, t: float) -> float:
        if self.base is None:
            return 0.0
        return self.base.amplitude * np.sin(2.0 * np.pi * self.base.frequency * t)

    def __call__(self, t: float) -> np.ndarray:
        g = self.static.copy()
        if self.pulse is not None:
            p = self.pulse
            tau = (t - p.start) / p.duration
            if 0.0 < tau < 1.0:
                g += p.force * np.sin(np.pi * tau) * self._tip_normal
        if self.base is not None:
            g -= self.base_acceleration(t) * self.model.M_transverse
        return g
