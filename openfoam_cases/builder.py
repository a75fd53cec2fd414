"""Build a complete pimpleFoam case for the beam from a scene.

The case is built in a temporary sibling directory and renamed into place at the end,
so a failed build leaves nothing half-written. Steps:

1. geometry: blockMesh from the geometry module, then ``topoSet`` + ``createBaffles``
   for zero-thickness beam patches;
2. fields ``0/U``, ``0/p``, ``0/pointDisplacement`` (lumpedPointDisplacement on the
   beam patches, zero on every other non-empty patch);
3. the coupling (shared with cases one brings, see :mod:`.existing`):
   ``system/lumpedPointMovement``, ``constant/dynamicMeshDict``, PIMPLE outer
   correctors with moving mesh, the ``comms`` directory;
4. checkMesh, whose failures are reported (and raise with ``strict``).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from foamlib import FoamCase, FoamFieldFile, FoamFile

from peh_io import atomic_dir
from peh_scene import Scene
from peh_scene.fluid import Fluid

from .case import MANIFEST_NAME, FluidCase, Manifest
from .case_setup import (
    BuildError,
    forces_function,
    hold_while_interface_moves,
    opened_case,
    write_coupling,
    write_dict,
)
from .checkmesh import check_mesh
from .existing import build_existing
from .foam import foamlib_runs, run_utility
from .geometry import COARSE_CELLS_ALONG_BEAM, MESH_LEVELS, Geometry, geometry_for
from .geometry.base import Baffle
from .lumped_point import LumpedAxis, lumped_locations
from .traction import traction_functions

__all__ = [
    "build_case",
    "BuildError",
    "write_dict",
    "write_coupling",
    "forces_function",
    "write_controls",
    "write_solver_controls",
]

Progress = Callable[[str], None]


def _copy_templates(case: Path) -> None:
    root = Path(__file__).parent / "templates"
    for sub in ("system", "constant"):
        (case / sub).mkdir(parents=True, exist_ok=True)
        for item in (root / sub).iterdir():
            (case / sub / item.name).write_bytes(item.read_bytes())


def _write_baffles(case: Path, baffles: list[Baffle], depth: float, tol: float) -> None:
    actions: list[dict[str, Any]] = []
    entries: dict[str, Any] = {}
    for k, b in enumerate(baffles):
        (x0, y0), (x1, y1) = b.start, b.end
        if abs(x0 - x1) > tol and abs(y0 - y1) > tol:
            raise BuildError(
                f"baffle {b.upper}/{b.lower}: only axis-parallel segments are supported"
            )
        zone = f"baffle{k}"
        lo = [min(x0, x1) - tol, min(y0, y1) - tol, -depth]
        hi = [max(x0, x1) + tol, max(y0, y1) + tol, 2 * depth]
        actions.append(
            {
                "name": zone,
                "type": "faceSet",
                "action": "new",
                "source": "boxToFace",
                "box": (lo, hi),
            }
        )
        actions.append(
            {
                "name": zone,
                "type": "faceZoneSet",
                "action": "new",
                "source": "setToFaceZone",
                "faceSet": zone,
            }
        )
        # Faces of the zone point from the owner (lower cell number) to the neighbour.
        # blockMesh numbers the blocks below / left of the segment first, so the zone
        # normal points to the left of start -> end and the master side is the lower one.
        entries[zone] = {
            "type": "faceZone",
            "zoneName": zone,
            "patches": {
                "master": {"name": b.lower, "type": "wall"},
                "slave": {"name": b.upper, "type": "wall"},
            },
        }
    with FoamFile(case / "system/topoSetDict") as f:
        f["actions"] = actions
    with FoamFile(case / "system/createBafflesDict") as f:
        f["internalFacesOnly"] = True
        f["baffles"] = entries


def _write_mesh(case: Path, geometry: Geometry, progress: Progress) -> None:
    write_dict(case / "system/blockMeshDict", geometry.mesh.block_mesh_dict())
    progress(f"blockMesh: {geometry.mesh.n_cells} cells")
    run_utility("blockMesh", case)
    if geometry.mesh.baffles:
        ys = [v for xy in geometry.mesh.vertices for v in xy]
        tol = 1e-7 * max(1.0, max(abs(v) for v in ys))
        _write_baffles(case, geometry.mesh.baffles, geometry.mesh.depth, tol)
        progress("topoSet + createBaffles: beam patches " + ", ".join(geometry.beam_patches))
        run_utility("topoSet", case)
        run_utility("createBaffles", case, ["-overwrite"])


def _write_fields(case: Path, geometry: Geometry, fluid: Fluid) -> None:
    (case / "0").mkdir(exist_ok=True)
    u_in = [fluid.inlet_velocity, 0.0, 0.0]
    zero = [0.0, 0.0, 0.0]
    U: dict[str, Any] = {
        geometry.inlet: {"type": "fixedValue", "value": u_in},
        geometry.outlet: {"type": "zeroGradient"},
    }
    p: dict[str, Any] = {
        geometry.inlet: {"type": "zeroGradient"},
        geometry.outlet: {"type": "fixedValue", "value": 0.0},
    }
    for w in geometry.walls:
        U[w] = {"type": "noSlip"}
        p[w] = {"type": "zeroGradient"}
    for b in geometry.beam_patches:
        U[b] = {"type": "movingWallVelocity", "value": zero}
        p[b] = {"type": "zeroGradient"}
    U['"frontAndBack"'] = p['"frontAndBack"'] = {"type": "empty"}
    with FoamFieldFile(case / "0/U") as f:
        f.dimensions = [0, 1, -1, 0, 0, 0, 0]
        f.internal_field = u_in
        f.boundary_field = U
    with FoamFieldFile(case / "0/p") as f:
        f.dimensions = [0, 2, -2, 0, 0, 0, 0]
        f.internal_field = 0.0
        f.boundary_field = p


def _parabolic_inlet(case: Path, geometry: Geometry, mean_speed: float) -> None:
    """Replace the inlet's uniform U by the channel's parabolic profile of ``mean_speed``.

    The inlet face centres come from OpenFOAM itself (foamlib's ``cell_centers``, which
    runs ``writeCellCentres``).
    """
    with foamlib_runs():
        cell_centres = FoamCase(case)[0].cell_centers()
    centres = np.asarray(cell_centres.boundary_field[geometry.inlet]["value"])
    for name in ("C", "Cx", "Cy", "Cz", "V"):
        (case / "0" / name).unlink(missing_ok=True)
    ys = [y for _x, y in geometry.mesh.vertices]
    y0, y1 = min(ys), max(ys)
    y = centres[:, 1]
    u = 6.0 * mean_speed * (y - y0) * (y1 - y) / (y1 - y0) ** 2  # mean = mean_speed
    values = np.zeros((y.size, 3))
    values[:, 0] = u
    with FoamFieldFile(case / "0/U") as f:
        f["boundaryField"][geometry.inlet]["value"] = values


def write_controls(
    case: Path,
    fluid: Fluid,
    end_time: float,
    functions: dict[str, Any],
) -> None:
    """``system/controlDict`` and the PIMPLE section of ``system/fvSolution``."""
    with FoamCase(case).control_dict as f:
        f["application"] = "pimpleFoam"
        f["libs"] = ["lumpedPointMotion", "fvMotionSolvers", "forces"]
        f["startFrom"] = "startTime"
        f["startTime"] = 0
        f["stopAt"] = "endTime"
        f["endTime"] = float(end_time)
        f["writeControl"] = "adjustableRunTime"
        f["purgeWrite"] = 0
        f["writeFormat"] = "binary"
        f["writePrecision"] = 10
        f["writeCompression"] = False
        f["timeFormat"] = "general"
        f["timePrecision"] = 8
        f["runTimeModifiable"] = False
        f["functions"] = functions
    with FoamFile(case / "system/fvSchemes") as f:
        f["ddtSchemes"]["default"] = fluid.ddt
    write_solver_controls(case, fluid)


def write_solver_controls(case: Path, fluid: Fluid) -> None:
    """The fluid's solver controls: time step, write interval and the PIMPLE loop. A warm
    start may change these on a copied case (they do not change the mesh or the fields)."""
    with FoamCase(case).control_dict as f:
        f["deltaT"] = float(fluid.dt)
        f["writeInterval"] = float(fluid.write_interval)
        # adjustableRunTime lands on the write times also with an adaptive step, so the
        # beam checkpoints stay at fluid write times
        f["adjustTimeStep"] = fluid.max_courant is not None
        if fluid.max_courant is not None:
            f["maxCo"] = float(fluid.max_courant)
            f["maxDeltaT"] = float(fluid.dt)
    with FoamFile(case / "system/fvSolution") as f:
        pimple = f["PIMPLE"]
        pimple["nOuterCorrectors"] = int(fluid.outer_correctors)
        pimple["nCorrectors"] = int(fluid.correctors)
        pimple["nNonOrthogonalCorrectors"] = int(fluid.non_orthogonal_correctors)
        pimple["moveMeshOuterCorrectors"] = True
        for field in ("p", "U"):
            pimple["residualControl"][field]["tolerance"] = float(fluid.outer_tolerance)
            pimple["residualControl"][field]["relTol"] = float(fluid.outer_relative_tolerance)
        hold_while_interface_moves(pimple["residualControl"])
        solvers = f["solvers"]
        solvers['"pcorr.*"']["tolerance"] = float(fluid.mesh_flux_tolerance)
        for name in ("p", "pFinal"):
            solvers[name]["tolerance"] = float(fluid.pressure_tolerance)
        solvers["p"]["relTol"] = float(fluid.pressure_relative_tolerance)


def _refinement(fluid: Fluid) -> float:
    """Cells per direction relative to the coarse level of the fluid's geometry."""
    if fluid.cells_along_beam is not None:
        return fluid.cells_along_beam / COARSE_CELLS_ALONG_BEAM[fluid.geometry]
    return MESH_LEVELS[fluid.mesh]


def build_case(
    scene: Scene,
    out: str | Path,
    *,
    end_time: float | None = None,
    overwrite: bool = False,
    strict: bool = False,
    progress: Progress | None = None,
) -> FluidCase:
    """Write a pimpleFoam case for ``scene`` into the directory ``out``.

    Parameters
    ----------
    scene : a scene with a ``fluid`` section
    out : case directory to create
    end_time : simulation end, s (default: ``scene.time.end``, else 1 s; a run may
        change it)
    overwrite : replace an existing ``out``
    strict : raise when checkMesh reports a failed check
    progress : called with one line per step (default: silent)

    Returns
    -------
    FluidCase
        With ``mesh_report`` set to the checkMesh result.

    Raises
    ------
    BuildError
        When the scene has no fluid section, ``out`` exists, the beam does not fit the
        geometry, or (``strict``) the mesh fails checkMesh.
    FoamError
        When an OpenFOAM utility fails (the message has the tail of its log).
    """
    say = progress or (lambda _line: None)
    fluid = scene.fluid
    if fluid is None:
        raise BuildError("scene has no 'fluid' section: nothing to build")
    out = Path(out).resolve()
    if out.exists() and not overwrite:
        raise BuildError(f"{out}: exists (use --overwrite to replace it)")
    if fluid.geometry == "existing":
        return build_existing(scene, out, end_time=end_time, overwrite=overwrite, progress=say)

    beam = scene.beam
    try:
        geometry = geometry_for(scene, _refinement(fluid))
    except ValueError as exc:
        raise BuildError(f"fluid.geometry '{fluid.geometry}': {exc}") from None
    if end_time is None:
        end_time = scene.time.end if scene.time is not None else 1.0
    out.parent.mkdir(parents=True, exist_ok=True)
    with atomic_dir(out) as tmp:  # a failed build leaves nothing, nor half a case
        say(f"building {geometry.description} in {out}")
        _copy_templates(tmp)
        functions = {
            "beamForces": forces_function(
                list(geometry.beam_patches), fluid.density, (*beam.clamp, 0.5 * geometry.mesh.depth)
            )
        }
        if fluid.viscous_traction:
            functions.update(traction_functions(list(geometry.beam_patches), fluid.wall_gradient))
        write_controls(tmp, fluid, end_time, functions)
        _write_mesh(tmp, geometry, say)
        _write_fields(tmp, geometry, fluid)
        if geometry.inlet_profile == "parabolic":
            say("parabolic inlet profile")
            _parabolic_inlet(tmp, geometry, fluid.inlet_velocity)
        with FoamFile(tmp / "constant/transportProperties") as f:
            f["nu"] = fluid.viscosity / fluid.density
        s = lumped_locations(
            beam.length, geometry.cells_along_beam, fluid.lumped_points, geometry.beam_faces
        )
        depth = geometry.mesh.depth
        axis = LumpedAxis(tuple(beam.clamp), beam.direction, 0.5 * depth)
        write_coupling(
            tmp,
            geometry.beam_patches,
            axis,
            s,
            fluid,
            beam.length,
        )
        say("checkMesh")
        report = check_mesh(tmp)
        say(report.summary())
        if strict and not report.ok:
            raise BuildError(f"checkMesh failed on the new mesh:\n{report.summary()}")
        Manifest(
            geometry=geometry.name,
            description=geometry.description,
            beam_patches=list(geometry.beam_patches),
            depth=depth,
            origin=tuple(beam.clamp),
            direction=beam.direction,
            z=0.5 * depth,
            s=[float(v) for v in s],
            density=fluid.density,
            viscosity=fluid.viscosity,
            inlet_velocity=fluid.inlet_velocity,
            dt=fluid.dt,
            cells=report.cells if report.cells > 0 else geometry.mesh.n_cells,
            viscous_traction=fluid.viscous_traction,
        ).write(tmp / MANIFEST_NAME)
    return opened_case(out, report)
