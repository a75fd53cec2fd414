"""Initial states for free vibration from a mode shape."""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from peh_scene import Initial

from .modal import modes
from .model import BeamModel
from .static import solve_static

__all__ = ["initial_displacement"]


def initial_displacement(
    model: BeamModel, initial: Initial, tolerance: float = 1e-10, steps: int = 10
) -> np.ndarray:
    """DOFs (n_dofs,) of the scene's initial mode shape with the requested tip displacement.

    ``shape: static`` (the default) is the equilibrium under the mode's own inertia
    load c omega^2 M phi, with c chosen so that the transverse tip displacement is
    ``tip_displacement``. Released from rest, its acceleration is the smooth
    -c omega^2 phi: the stiff axial and shear-rotation modes (kHz to MHz here)
    stay quiet, which a scaled nodal mode shape on the geometrically exact beam
    does not achieve. ``shape: linear`` scales the nodal values of the mode.
    """
    md = modes(model, initial.mode)
    shape = md.shapes[initial.mode - 1]
    target = initial.tip_displacement
    tip_linear = float(shape[-3:-1] @ model.normal)
    if initial.shape == "linear" or target == 0.0 or not model.geometrically_exact:
        return shape * (target / tip_linear)
    load = md.omega[initial.mode - 1] ** 2 * (model.M @ shape) / tip_linear
    cache: dict[float, np.ndarray] = {}

    def tip(c: float) -> float:
        path = solve_static(model, c * load, steps, tolerance=tolerance)[1]
        cache[c] = path[-1]
        return float(path[-1][-3:-1] @ model.normal) - target

    lo, hi = 0.5 * target, 2.0 * target
    while tip(hi) * np.sign(target) < 0.0:
        lo, hi = hi, 2.0 * hi
        if abs(hi) > 1e3 * abs(target):
            raise ValueError(
                f"initial.tip_displacement={target}: no static modal shape of mode "
                f"{initial.mode} reaches it"
            )
    if tip(lo) * np.sign(target) > 0.0:
        lo = 0.0
    c = brentq(tip, lo, hi, xtol=1e-12 * abs(target), rtol=1e-12)
    if c not in cache:
        tip(c)
    return cache[c]
