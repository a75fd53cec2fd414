"""Planar geometrically exact beam with a bimorph piezoelectric circuit.

The core (``model``, ``element``, ``dynamics``, ``static``, ``modal``) knows no fluid:
a coupling driver hands it nodal loads per step and reads positions and rotations.
"""

from .dynamics import BeamState, DynamicBeam, NewtonError
from .modal import Modes, modes
from .model import BeamModel, Electrode
from .section import SectionProperties, laminate
from .static import solve_static

__all__ = [
    "BeamModel",
    "BeamState",
    "DynamicBeam",
    "Electrode",
    "Modes",
    "NewtonError",
    "SectionProperties",
    "laminate",
    "modes",
    "solve_static",
]
