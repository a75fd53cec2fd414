"""What a built case and a case one brings share: the files that couple it to the beam.

:mod:`.builder` writes whole cases, :mod:`.existing` adapts a copied one; both give the
case the same motion solver, lumped-point coupler, point displacement, ``forces``
function object and comms directory, and install it the same way.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from foamlib import FoamFieldFile, FoamFile

from peh_scene.fluid import Fluid

from .case import FluidCase
from .lumped_point import LumpedAxis, movement_dict

#: PIMPLE's outer loop may end only after a corrector whose mesh motion solve had nothing
#: to do: pimpleControl checks every solved field listed in residualControl, the motion
#: solver's cellDisplacement included, and its initial residual is about 1e-16 once the
#: coupling holds the interface still against 1e-5 and more while the interface moves
#: (the 15 m/s flag). So the coupling, not the fluid's own residuals, ends a step: in a
#: slow flow U and p meet outer_tolerance while the interface still moves.
HELD_STILL = {"tolerance": 1e-10, "relTol": 0.0}

__all__ = [
    "BuildError",
    "CONSTRAINT_TYPES",
    "MOTION_SOLVERS",
    "hold_while_interface_moves",
    "forces_function",
    "opened_case",
    "patch_types",
    "write_coupling",
    "write_dict",
    "write_point_displacement",
]


class BuildError(RuntimeError):
    """A case that cannot be built; the message names the field, file or value."""


def write_dict(path: Path, entries: dict[str, Any]) -> None:
    """Write (or update) the dictionary file ``path`` with ``entries`` through foamlib."""
    with FoamFile(path) as f:
        for key, value in entries.items():
            f[key] = value


#: Constraint patch types whose pointDisplacement must be of the same type.
CONSTRAINT_TYPES = ("empty", "symmetry", "symmetryPlane", "wedge", "cyclic", "cyclicAMI")


def patch_types(case: Path) -> dict[str, str]:
    """Patch name -> type, from ``constant/polyMesh/boundary``."""
    entries = FoamFile(case / "constant/polyMesh/boundary")[None]
    return {name: str(d["type"]) for name, d in entries}


def write_point_displacement(case: Path, beam_patches: list[str] | tuple[str, ...]) -> None:
    """``0/pointDisplacement``: lumped-point motion on the beam, zero elsewhere.

    Walls, inlets and outlets get fixed zero displacement (``slip`` let the wall points
    drift off a straight wall in a sawtooth); constraint patches their own type.
    """
    boundary: dict[str, Any] = {}
    for name, kind in patch_types(case).items():
        if name in beam_patches:
            boundary[name] = {"type": "lumpedPointDisplacement", "value": [0.0, 0.0, 0.0]}
        elif kind in CONSTRAINT_TYPES:
            boundary[name] = {"type": kind}
        else:
            boundary[name] = {"type": "fixedValue", "value": [0.0, 0.0, 0.0]}
    with FoamFieldFile(case / "0/pointDisplacement") as f:
        f.dimensions = [0, 1, 0, 0, 0, 0, 0]
        f.internal_field = [0.0, 0.0, 0.0]
        f.boundary_field = boundary
        f["FoamFile"]["class"] = "pointVectorField"


def forces_function(patches: list[str], rho: float, cofr: tuple[float, float, float]) -> dict:
    """A ``forces`` function object on the beam patches, every time step."""
    return {
        "type": "forces",
        "libs": ["forces"],
        "writeControl": "timeStep",
        "writeInterval": 1,
        "patches": list(patches),
        "p": "p",
        "U": "U",
        "rho": "rhoInf",
        "rhoInf": float(rho),
        "CofR": list(cofr),
        "log": False,
    }


#: fluid.mesh_motion -> motion solver: the two stock ones solve for cellDisplacement; rbf
#: is our own (openfoam_cases.foam_lib), which records its own residual as rbfMotion
MOTION_SOLVERS = {
    "laplacian": "displacementLaplacian",
    "sbr_stress": "displacementSBRStress",
    "rbf": "rbfBeamDisplacement",
}
#: the residualControl entry that holds a step open while the interface moves
MOTION_RESIDUAL = {"laplacian": "cellDisplacement", "sbr_stress": "cellDisplacement",
                   "rbf": "rbfMotion"}  # fmt: skip


def hold_while_interface_moves(residual_control) -> None:
    """PIMPLE's ``residualControl`` (a dictionary of fvSolution) with every motion's
    residual at HELD_STILL: only the motion a case uses is ever solved, so the others
    do nothing, and a case may change its motion without its controls."""
    for name in sorted(set(MOTION_RESIDUAL.values())):
        residual_control[name] = dict(HELD_STILL)


def axis_normal_patches(case: Path, names: list[str]) -> list[str]:
    """Those of ``names`` that are straight, each normal to x or to y (the side faces of
    the 2-D mesh aside): along them the rbf motion lets points slide."""
    points = np.asarray(FoamFile(case / "constant/polyMesh/points")[None], dtype=float)
    offsets, idx = (np.asarray(a) for a in FoamFile(case / "constant/polyMesh/faces")[None])
    entries = dict(FoamFile(case / "constant/polyMesh/boundary")[None])
    out = []
    for name in names:
        start, n = int(entries[name]["startFace"]), int(entries[name]["nFaces"])
        first = offsets[start : start + n]
        a, b, c = (points[idx[first + k]] for k in range(3))
        normal = np.cross(b - a, c - a)
        normal /= np.linalg.norm(normal, axis=1, keepdims=True)
        if n and any(np.all(np.abs(normal[:, k]) > 1.0 - 1e-9) for k in (0, 1)):
            out.append(name)
    return out


def write_coupling(
    case: Path,
    beam_patches: list[str] | tuple[str, ...],
    axis: LumpedAxis,
    s: Any,
    fluid: Fluid,
    beam_length: float,
) -> None:
    """What any case needs to move with the beam: motion solver, coupler, comms dir.

    From the scene's ``fluid`` section: the density (the lumped forces' scale), the mesh
    motion, and for the rbf motion its rotation layer (``fluid.rbf_layer``, a fraction of
    ``beam_length``) and whether its straight walls let points slide
    (``fluid.rbf_sliding_walls``).
    """
    mesh_motion = fluid.mesh_motion
    rbf_layer = fluid.rbf_layer * beam_length
    solver = MOTION_SOLVERS[mesh_motion]
    libs = ["fvMotionSolvers"]
    coeffs: dict[str, Any] = {"diffusivity": ("quadratic", "inverseDistance", list(beam_patches))}
    if mesh_motion == "rbf":
        from .foam_lib import require_library

        libs.append(f'"{require_library("fluid.mesh_motion: rbf")}"')
        fixed = [n for n, kind in patch_types(case).items()
                 if n not in beam_patches and kind not in CONSTRAINT_TYPES]  # fmt: skip
        sliding = axis_normal_patches(case, fixed) if fluid.rbf_sliding_walls else []
        coeffs = {"movingPatches": list(beam_patches),
                  "fixedPatches": [n for n in fixed if n not in sliding],
                  "slidingPatches": sliding, "fixedStride": 2}  # fmt: skip
        if rbf_layer > 0:
            # the beam's normal at rest, in the plane (0.0 - : no negative zero)
            normal = [0.0 - math.sin(axis.direction), math.cos(axis.direction), 0.0]
            coeffs.update(layerDistance=float(rbf_layer), layerNormal=normal)
    with FoamFile(case / "constant/dynamicMeshDict") as f:
        f["dynamicFvMesh"] = "dynamicMotionSolverFvMesh"
        f["motionSolverLibs"] = libs
        f["solver"] = solver
        f[f"{solver}Coeffs"] = coeffs
    write_dict(case / "system/lumpedPointMovement", movement_dict(axis, s, rho_ref=fluid.density))
    write_point_displacement(case, beam_patches)
    (case / "comms").mkdir(exist_ok=True)
    (case / "case.foam").touch()


def opened_case(out: Path, report) -> FluidCase:
    """The case just built in ``out``, with the report of its checkMesh."""
    case = FluidCase(out)
    report.log = out / "log.checkMesh"
    case.mesh_report = report
    return case
