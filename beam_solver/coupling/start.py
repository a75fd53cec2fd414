"""How a coupled run starts: fresh, resumed from its own checkpoint, or warm-started from
another run's, decided in one place with the reason, then carried out.

The decision, in order:

1. ``--overwrite``, or no run in the folder yet: fresh (or warm, with a source).
2. The folder holds a run of another scene: an error, or with ``--restart-changed`` fresh
   (or warm). Only ``time.end``, ``span`` and ``settle`` may differ: extending a run is
   resuming it.
3. A run of this scene with a restart point (a beam checkpoint at a fluid write time):
   resume there; a point after ``time.end`` is an error.
4. A run of this scene that stopped before its first restart point: fresh (or warm: a warm
   start stopped early starts again from its source, not from rest).
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

from peh_scene import Scene, stored_scene

from ..output import write_json
from .restart import CHECKPOINTS, Checkpoint, latest_restart
from .warm_start import WARM_START, warm_case

__all__ = ["StartPlan", "plan_start", "start_case"]

#: time fields that may change between a run and its resumption (extending it)
_RESUMABLE_TIME = ("end", "span", "settle")


@dataclass(frozen=True)
class StartPlan:
    """``kind``: "fresh", "resume" or "warm"; ``reason``: why, in words for the log;
    ``checkpoint``: where a resume starts; ``source``: a warm start's run folder."""

    kind: str
    reason: str
    checkpoint: Checkpoint | None = None
    source: Path | None = None

    def describe(self) -> str:
        where = {
            "fresh": "starting from rest",
            "resume": f"resuming from t = {self.checkpoint.time:g} s" if self.checkpoint else "",
            "warm": f"warm start from {self.source}",
        }[self.kind]
        return f"{where} ({self.reason})"


def _without_end(dump: dict) -> dict:
    time_ = {k: v for k, v in (dump.get("time") or {}).items() if k not in _RESUMABLE_TIME}
    return {**dump, "time": time_}


def holds_this_run(out_dir: Path, scene: Scene) -> bool:
    """``out_dir`` holds a run of ``scene`` (time.end, span and settle aside)."""
    before = stored_scene(Path(out_dir) / "scene.json")
    now = _without_end(scene.model_dump(mode="json"))
    return before is not None and _without_end(before.model_dump(mode="json")) == now


def plan_start(
    scene: Scene,
    out_dir: Path,
    *,
    overwrite: bool = False,
    restart_changed: bool = False,
    warm_start: str | Path | None = None,
) -> StartPlan:
    """Decide how the run in ``out_dir`` starts (see the module's docstring)."""
    out_dir = Path(out_dir)
    source = Path(warm_start) if warm_start is not None else None
    anew = "warm" if source is not None else "fresh"

    def new(reason: str) -> StartPlan:
        return StartPlan(anew, reason, source=source)

    if overwrite:
        return new("--overwrite")
    if not (out_dir / "fluid").exists():
        return new("no run in this folder yet")
    if not holds_this_run(out_dir, scene):
        if not restart_changed:
            raise ValueError(
                f"{out_dir}: holds a run of another scene (or an incomplete one); use "
                "--overwrite to start again (only time.end, span and settle may change to "
                "extend a run), or --restart-changed"
            )
        return new("the folder held a run of another scene (--restart-changed)")
    checkpoint = latest_restart(out_dir, scene.fluid.dt)  # a parallel run's times first
    if checkpoint is None:
        return new("the run here stopped before its first restart point")
    if checkpoint.time > scene.time.end:
        raise ValueError(
            f"time.end: {scene.time.end} s is before the run's checkpoint at "
            f"{checkpoint.time:g} s; use --overwrite to start again"
        )
    return StartPlan("resume", "a run of this scene stopped here", checkpoint=checkpoint)


def start_case(plan: StartPlan, scene: Scene, out_dir: Path, say=None):
    """Carry the plan out: the run's fluid case, ready for pimpleFoam. Returns (case,
    checkpoint of a resume or None, warm-start state or None, the source's scene or
    None)."""
    from foamlib import FoamCase

    from openfoam_cases import FluidCase, build_case

    out_dir = Path(out_dir)
    if say:
        say(plan.describe())
    now = scene.model_dump(mode="json")
    if plan.kind == "resume":
        write_json(out_dir / "scene.json", now)
        with FoamCase(out_dir / "fluid").control_dict as f:
            f["startFrom"] = "latestTime"
        return FluidCase(out_dir / "fluid"), plan.checkpoint, None, None
    if plan.kind == "warm":
        case, warm, source_scene = warm_case(scene, out_dir, plan.source, say)
        return case, None, warm, source_scene
    shutil.rmtree(out_dir / CHECKPOINTS, ignore_errors=True)
    (out_dir / WARM_START).unlink(missing_ok=True)
    case = build_case(
        scene, out_dir / "fluid", end_time=scene.time.end, overwrite=True, progress=say
    )
    write_json(out_dir / "scene.json", now)
    return case, None, None, None
