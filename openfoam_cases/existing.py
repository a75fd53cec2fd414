"""Bring your own case: couple an existing 2D incompressible OpenFOAM case to the beam.

The case is copied and given only what the coupling needs: lumpedPointDisplacement on the
beam patches (``0/pointDisplacement``), ``constant/dynamicMeshDict``,
``system/lumpedPointMovement``, PIMPLE outer correctors with mesh motion, the comms
directory, a ``forces`` function object and the case manifest. Its mesh, fields, schemes
and transport properties are kept. What cannot be coupled is refused, every problem at
once: a missing case or mesh, a 3D mesh or one not in the x-y plane, missing beam
patches, a compressible solver.
"""

from __future__ import annotations

import difflib
import shutil
from pathlib import Path
from typing import Any

from foamlib import FoamCase, FoamFieldFile, FoamFile

from peh_io import atomic_dir
from peh_scene import Scene

from .case import MANIFEST_NAME, FluidCase, Manifest
from .case_setup import (
    BuildError,
    forces_function,
    hold_while_interface_moves,
    opened_case,
    write_coupling,
)
from .checkmesh import check_mesh
from .foam import run_utility
from .lumped_point import LumpedAxis, lumped_locations
from .traction import traction_functions

__all__ = ["build_existing", "INCOMPRESSIBLE_SOLVERS"]

#: Solvers whose pressure is kinematic and that run with a moving mesh.
INCOMPRESSIBLE_SOLVERS = ("pimpleFoam", "pisoFoam", "icoFoam", "pimpleDyMFoam")

_SOLVERS = {
    "p": {"solver": "GAMG", "smoother": "GaussSeidel", "tolerance": 1e-7, "relTol": 0.01},
    '"pcorr.*"': {"solver": "GAMG", "smoother": "GaussSeidel", "tolerance": 1e-5, "relTol": 0},
    '"cellDisplacement.*"': {
        "solver": "GAMG",
        "smoother": "GaussSeidel",
        "tolerance": 1e-8,
        "relTol": 0,
    },
}


def _problems_of_source(src: Path, beam_patches: list[str]) -> list[str]:
    """What makes ``src`` uncouplable, before anything is copied."""
    problems: list[str] = []
    if not (src / "system/controlDict").is_file():
        return [f"fluid.case.path: {src} is not an OpenFOAM case (no system/controlDict)"]
    app = str(FoamCase(src).control_dict.get("application", "pimpleFoam"))
    compressible = (src / "constant/thermophysicalProperties").is_file()
    if app not in INCOMPRESSIBLE_SOLVERS or compressible:
        why = "constant/thermophysicalProperties" if compressible else f"application {app}"
        problems.append(
            f"fluid.case: {why} is not an incompressible solver; the coupling runs pimpleFoam "
            f"(one of {', '.join(INCOMPRESSIBLE_SOLVERS)})"
        )
    p0 = src / "0/p"
    if p0.is_file():
        dims = FoamFieldFile(p0).dimensions
        if list(dims)[:3] != [0, 2, -2]:
            problems.append(f"fluid.case: 0/p has dimensions {list(dims)}, not kinematic [0 2 -2]")
    else:
        problems.append("fluid.case: no 0/p field")
    boundary = src / "constant/polyMesh/boundary"
    if not boundary.is_file() and not (src / "system/blockMeshDict").is_file():
        problems.append("fluid.case: no mesh (constant/polyMesh) and no system/blockMeshDict")
    if boundary.is_file():
        problems += _patch_problems(boundary, beam_patches)
    return problems


def _patch_problems(boundary: Path, beam_patches: list[str]) -> list[str]:
    patches = {name: str(d["type"]) for name, d in FoamFile(boundary)[None]}
    problems = []
    for name in beam_patches:
        if name not in patches:
            close = difflib.get_close_matches(name, list(patches), n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            problems.append(
                f"fluid.case.beam_patches: no patch '{name}' in the mesh{hint}; "
                f"patches: {', '.join(patches)}"
            )
        elif patches[name] not in ("wall", "patch"):
            problems.append(
                f"fluid.case.beam_patches: '{name}' is of type {patches[name]}, not a wall"
            )
    return problems


def _add_coupling_controls(case: Path, scene: Scene, end_time: float | None, depth: float):
    fluid = scene.fluid
    assert fluid is not None
    beams = list(fluid.case.beam_patches)  # type: ignore[union-attr]
    with FoamCase(case).control_dict as f:
        libs = [str(v).strip('"') for v in (f.get("libs") or [])]
        for lib in ("lumpedPointMotion", "fvMotionSolvers", "forces"):
            if lib not in libs and f"lib{lib}.so" not in libs:
                libs.append(lib)
        f["libs"] = libs
        f["application"] = "pimpleFoam"
        f["startFrom"] = "startTime"
        if end_time is not None:
            f["endTime"] = float(end_time)
        functions: dict[str, Any] = dict(f.get("functions") or {})
        functions["beamForces"] = forces_function(
            beams, fluid.density, (*scene.beam.clamp, 0.5 * depth)
        )
        if fluid.viscous_traction:
            functions.update(traction_functions(beams, fluid.wall_gradient))
        f["functions"] = functions
    with FoamFile(case / "system/fvSolution") as f:
        solvers = f["solvers"]
        for key, entry in _SOLVERS.items():
            if key.strip('"') not in [str(k).strip('"') for k in solvers]:
                solvers[key] = entry
        if "PIMPLE" not in f:
            f["PIMPLE"] = {}
        pimple = f["PIMPLE"]
        pimple["nOuterCorrectors"] = int(fluid.outer_correctors)
        pimple["moveMeshOuterCorrectors"] = True
        if "residualControl" not in pimple:
            tol = {
                "tolerance": float(fluid.outer_tolerance),
                "relTol": float(fluid.outer_relative_tolerance),
            }
            pimple["residualControl"] = {"p": dict(tol), "U": dict(tol)}
        hold_while_interface_moves(pimple["residualControl"])
    with FoamFieldFile(case / "0/U") as f:
        for name in beams:
            f["boundaryField"][name] = {"type": "movingWallVelocity", "value": [0.0, 0.0, 0.0]}
        inlet = fluid.case.inlet_velocity_patch  # type: ignore[union-attr]
        if inlet is not None:
            if inlet not in f["boundaryField"]:
                raise ValueError(f"fluid.case.inlet_velocity_patch: no patch '{inlet}' in 0/U")
            f["boundaryField"][inlet] = {
                "type": "fixedValue",
                "value": [float(fluid.inlet_velocity), 0.0, 0.0],
            }


def build_existing(
    scene: Scene,
    out: Path,
    *,
    end_time: float | None = None,
    overwrite: bool = False,
    progress=None,
) -> FluidCase:
    """Copy the case named by ``scene.fluid.case`` to ``out`` and make it couplable.

    Raises
    ------
    BuildError
        Listing every reason the case cannot be coupled.
    """
    say = progress or (lambda _line: None)
    fluid = scene.fluid
    assert fluid is not None and fluid.case is not None
    src = Path(fluid.case.path).expanduser().resolve()
    beams = list(fluid.case.beam_patches)
    if not src.is_dir():
        raise BuildError(f"fluid.case.path: {src} is not a directory")
    problems = _problems_of_source(src, beams)
    if problems:
        raise BuildError("cannot couple this case:\n  " + "\n  ".join(problems))
    out.parent.mkdir(parents=True, exist_ok=True)
    with atomic_dir(out) as tmp:  # a failed build leaves nothing, nor half a case
        say(f"copying {src}")
        shutil.copytree(
            src,
            tmp,
            dirs_exist_ok=True,
            ignore=shutil.ignore_patterns("processor*", "postProcessing", "log.*", "comms"),
        )
        for d in FoamCase(tmp):  # only the initial time is kept
            if d.time != 0:
                shutil.rmtree(d.path)
        if not (tmp / "constant/polyMesh/boundary").is_file():
            say("blockMesh")
            run_utility("blockMesh", tmp)
            problems = _patch_problems(tmp / "constant/polyMesh/boundary", beams)
            if problems:
                raise BuildError("cannot couple this case:\n  " + "\n  ".join(problems))
        report = check_mesh(tmp)
        say(report.summary())
        if report.directions != (1, 1, 0) or report.bounds is None:
            raise BuildError(
                f"cannot couple this case: the mesh must be 2D in the x-y plane (one cell "
                f"thick in z, empty front and back); checkMesh found geometric directions "
                f"{report.directions}"
            )
        (x0, y0, z0), (x1, y1, z1) = report.bounds
        depth = z1 - z0
        beam = scene.beam
        faces = sum(
            int(d["nFaces"])
            for name, d in FoamFile(tmp / "constant/polyMesh/boundary")[None]
            if name in beams
        )
        s = lumped_locations(beam.length, max(2, faces // 2), fluid.lumped_points)
        axis = LumpedAxis(tuple(beam.clamp), beam.direction, 0.5 * (z0 + z1))
        _add_coupling_controls(tmp, scene, end_time, depth)
        write_coupling(
            tmp,
            beams,
            axis,
            s,
            fluid,
            beam.length,
        )
        nu = FoamFile(tmp / "constant/transportProperties").get("nu")
        nu_value = float(nu[-1] if isinstance(nu, (list, tuple)) else getattr(nu, "value", nu))
        Manifest(
            geometry="existing",
            description=f"existing case {src} (beam patches {', '.join(beams)}), "
            f"{report.cells} cells",
            beam_patches=beams,
            depth=depth,
            origin=tuple(beam.clamp),
            direction=beam.direction,
            z=axis.z,
            s=[float(v) for v in s],
            density=fluid.density,
            viscosity=nu_value * fluid.density,
            inlet_velocity=fluid.inlet_velocity,
            dt=float(FoamCase(tmp).control_dict["deltaT"]),
            cells=report.cells,
            viscous_traction=fluid.viscous_traction,
        ).write(tmp / MANIFEST_NAME)
        if out.exists() and not overwrite:
            raise BuildError(f"{out}: exists (use --overwrite to replace it)")
    return opened_case(out, report)
