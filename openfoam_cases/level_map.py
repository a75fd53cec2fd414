"""A case at another mesh level that carries a source case's flow at one time.

A cross-level warm start: the limit cycle of a coarser level, refined. Three steps:

1. The new case's mesh is moved to the source's interface at that time, with no flow
   (``moveDynamicMesh``): the lumped points ramped from rest, then held for a few steps so
   that the mesh flux of the written time is that of a still mesh, not of the ramp. The
   displacement Laplacian solves for the displacement from the rest mesh, so the moved
   mesh does not depend on the path, only on where the points end.
2. That time is renamed to the source's time, so that the beam's checkpoint and the fluid
   start together.
3. U and p are mapped from the source's moved mesh onto the new one (``mapFields
   -consistent``, cell-centre interpolation), from a scratch copy of the source that holds
   only those two fields: the new case keeps its own mesh-motion fields. The old-time
   fields, the flux and the face velocity are left out; pimpleFoam rebuilds them from U
   (its first step is then first order in time). The source's wall shear stress sample of
   that time is the viscous load of the first step (it is lumped by position, so it does
   not need the new mesh's faces).
"""

from __future__ import annotations

import math
import shutil
import tempfile
from pathlib import Path

import numpy as np
from foamlib import FoamCase, FoamFile

from .case import FluidCase
from .foam import FoamError, run_utility, time_directories
from .run import FluidRun
from .traction import SAMPLER

__all__ = ["map_flow_onto", "move_mesh_to", "RAMP_STEPS", "HOLD_STEPS"]

#: steps over which the lumped points are ramped from rest to the source's interface, and
#: steps they are then held still (the Laplacian's solution and a still mesh flux)
RAMP_STEPS, HOLD_STEPS = 10, 3
#: fields taken from the source: the flow; the rest is the new case's own or rebuilt
MAPPED = ("U", "p")
#: fields of the moved time that pimpleFoam rebuilds from U, or that belong to the ramp
_DROPPED = ("phi", "Uf", "U_0", "Uf_0", "p_0", "wallShearStress", "secondOrderWallShearStress",
            "meshPhi_0")  # fmt: skip


def map_flow_onto(
    case: FluidCase,
    source_case: Path,
    source_time: str,
    points: np.ndarray,
    angles: np.ndarray,
    *,
    say=None,
) -> Path:
    """Give ``case`` (a fresh case of another mesh level) the flow of ``source_case`` at
    its time directory ``source_time``, on a mesh moved to the lumped points ``points``
    (n, 2) and ``angles`` (n,) of the new case. Returns the new case's time directory.

    Raises
    ------
    FoamError
        When moveDynamicMesh or mapFields fails (the message has its log's tail).
    ValueError
        When the source has no such time, or its U or p are missing there.
    """
    source_case, path = Path(source_case), case.path
    src_time = source_case / source_time
    missing = [f for f in MAPPED if not (src_time / f).exists()]
    if not src_time.is_dir() or missing:
        raise ValueError(
            f"level map: {src_time} holds no {' or '.join(missing or MAPPED)} to map from"
        )
    points, angles = np.asarray(points, float), np.asarray(angles, float)
    moved = move_mesh_to(case, points, angles, say)
    target = path / source_time
    moved.rename(target)
    _set_time(target, float(source_time))
    for name in MAPPED:  # the new case's own boundary conditions, to be filled
        shutil.copy2(path / "0" / name, target / name)
    if say:
        say(f"mapFields: U and p from {src_time}")
    _map_fields(path, source_case, source_time)
    for kept in target.glob("*.unmapped"):  # mapFields sets aside what it did not map
        kept.rename(kept.with_suffix(""))
    for name in _DROPPED:
        (target / name).unlink(missing_ok=True)
    sample = source_case / "postProcessing" / SAMPLER / source_time
    if sample.is_dir():
        shutil.copytree(sample, path / "postProcessing" / SAMPLER / source_time)
    return target


def move_mesh_to(case: FluidCase, points, angles, say=None, processes: int = 1) -> Path:
    """Move the mesh of ``case`` (a fresh case) to the lumped points ``points`` (n, 2) and
    ``angles`` (n,), with no flow: ramped from rest, then held, on ``processes`` ranks.
    Returns the written time (its mesh the moved one). Also the test bed of a mesh motion
    at a given shape."""
    path = case.path
    control = path / "system/controlDict"
    kept = control.read_bytes()
    rest = case.rest_points()
    with FoamFile(control) as f:
        dt = float(f["deltaT"])
        steps = RAMP_STEPS + HOLD_STEPS
        # no function objects: forces and wall shear stress need a flow
        f["functions"] = {}
        f["writeControl"] = "timeStep"
        f["writeInterval"] = steps
    if say:
        say(f"moveDynamicMesh: the mesh to the source's interface in {RAMP_STEPS} steps")
    try:
        run = FluidRun(
            case,
            end_time=steps * dt,
            application="moveDynamicMesh",
            max_courant=math.inf,
            max_continuity=math.inf,
            log=path / "log.moveDynamicMesh",
            processes=processes,
        )
        with run:
            while (ex := run.wait_forces()) is not None:
                r = min(1.0, ex.time_index / RAMP_STEPS)
                run.send_motion(rest + r * (points - rest), r * angles)
    finally:
        control.write_bytes(kept)
    written = [d for t, d in time_directories(path) if t > 0]
    if not written or not (written[-1] / "polyMesh/points").exists():
        raise FoamError(
            f"moveDynamicMesh wrote no moved mesh in {path}", path / "log.moveDynamicMesh"
        )
    for d in written[:-1]:
        shutil.rmtree(d)
    shutil.rmtree(path / "postProcessing", ignore_errors=True)
    return written[-1]


def _set_time(time_dir: Path, value: float) -> None:
    """The time dictionary of a renamed time directory: its value (the stored name, which
    OpenFOAM would prefer to the directory's, goes: the directory names the time)."""
    path = time_dir / "uniform/time"
    if path.exists():
        with FoamFile(path) as f:
            f["value"] = value
            if "name" in f:
                del f["name"]


def _map_fields(case: Path, source_case: Path, source_time: str) -> None:
    """mapFields of U and p from the source's time onto ``case``'s latest time."""
    with tempfile.TemporaryDirectory(prefix="level_map_", dir=case.parent) as tmp:
        scratch = Path(tmp)
        for part in ("constant", "system"):
            (scratch / part).symlink_to((source_case / part).resolve())
        src_time = scratch / source_time
        src_time.mkdir()
        (src_time / "polyMesh").symlink_to((source_case / source_time / "polyMesh").resolve())
        for name in MAPPED:
            shutil.copy2(source_case / source_time / name, src_time / name)
        with FoamCase(case).control_dict as f:
            start = f.get("startFrom")
            f["startFrom"] = "latestTime"
        try:
            run_utility(
                "mapFields",
                case,
                [str(scratch.absolute()), "-consistent", "-sourceTime", source_time],
                log=case / "log.mapFields",
            )
        finally:
            with FoamCase(case).control_dict as f:
                f["startFrom"] = start if start is not None else "startTime"
