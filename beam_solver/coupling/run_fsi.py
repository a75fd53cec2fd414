"""One coupled simulation: build the pimpleFoam case, run it with the beam, record.

Outputs in the run directory:

* ``fluid/``: the OpenFOAM case (ParaView opens ``fluid/case.foam``);
* ``beam.npz``: as a structure-only run (psi, positions, voltage at the stations);
* ``coupling.csv``: per step: time, dt, coupling iterations, outer correctors,
  interface residual, wall time of fluid, beam, exchange and accelerator;
* ``summary.json``: totals, iterations, timings, and the fluid's own timings.
"""

from __future__ import annotations

import csv
import io
import json
import shutil
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

from peh_scene import Scene, stored_scene
from peh_signals import classify_motion

from ..dynamics import DynamicBeam, NewtonError
from ..initial import initial_displacement
from ..loads import SceneLoads
from ..model import BeamModel
from ..output import write_json, write_npz, write_text
from ..record import Recorder
from .acceleration import IQNILS, Accelerator, Aitken, ConstantRelaxation
from .driver import CouplingDriver, CouplingError
from .history import UNSETTLED, write_unsettled
from .interface import InterfaceMap
from .lco import NO_FLUTTER, Settled, lco_summary, settle_state, tip_motion
from .progress import PROGRESS, RunProgress
from .restart import (
    CHECKPOINTS,
    CheckpointWriter,
    gather_fluid_times,
    has_restart_point,
    latest_checkpoint_time,
    latest_restart,
    prune_checkpoints,
)
from .warm_start import WARM_START, source_moment, warm_case, warm_voltage

__all__ = ["accelerator_for", "run_fsi"]


def accelerator_for(scene: Scene, n_points: int) -> Accelerator:
    """The scene's accelerator for an interface of ``n_points`` lumped points."""
    c = scene.coupling
    ref = c.reference_displacement or 1e-3 * scene.beam.length
    tol = {"tol": c.tolerance, "atol": c.tolerance * ref * np.sqrt(3 * n_points)}
    if c.method == "iqn_ils":
        return IQNILS(omega0=c.omega, reuse=c.reuse, filter=c.filter, eps=c.filter_eps, **tol)
    if c.method == "aitken":
        return Aitken(omega0=c.omega, **tol)
    return ConstantRelaxation(c.omega, **tol)


#: time fields that may change between a run and its resumption (extending it)
_RESUMABLE_TIME = ("end", "span", "settle")


def _without_end(dump: dict) -> dict:
    """A scene dump without time.end, span and settle: extending a run is resuming it."""
    time_ = {k: v for k, v in (dump.get("time") or {}).items() if k not in _RESUMABLE_TIME}
    return {**dump, "time": time_}


def _holds_this_run(out_dir: Path, scene: Scene) -> bool:
    """``out_dir`` holds a run of ``scene`` (time.end, span and settle aside)."""
    before = stored_scene(out_dir / "scene.json")
    now = _without_end(scene.model_dump(mode="json"))
    return before is not None and _without_end(before.model_dump(mode="json")) == now


def _prepare_case(scene: Scene, out_dir: Path, overwrite: bool, say, restart_changed: bool = False):
    """The run's fluid case and restart point: resume a stopped run of the same scene.

    Returns (case, checkpoint or None). A run of another scene is refused, or with
    ``restart_changed`` replaced.
    """
    from foamlib import FoamFile

    from openfoam_cases import FluidCase, build_case

    scene_file = out_dir / "scene.json"
    case_dir = out_dir / "fluid"
    now = scene.model_dump(mode="json")
    if case_dir.exists() and not overwrite:
        other = not _holds_this_run(out_dir, scene)
        if other and restart_changed:
            return _prepare_case(scene, out_dir, True, say)
        if other:
            raise ValueError(
                f"{out_dir}: holds a run of another scene (or an incomplete one); "
                "use --overwrite to start again (only time.end may change to extend a run)"
            )
        checkpoint = latest_restart(out_dir, scene.fluid.dt)
        if checkpoint is not None and checkpoint.time > scene.time.end:
            raise ValueError(
                f"time.end: {scene.time.end} s is before the run's checkpoint at "
                f"{checkpoint.time:g} s; use --overwrite to start again"
            )
        if checkpoint is not None:
            write_json(scene_file, now)
            with FoamFile(case_dir / "system/controlDict") as f:
                f["startFrom"] = "latestTime"
            if say:
                say(f"resuming from t = {checkpoint.time:g} s")
            return FluidCase(case_dir), checkpoint
        overwrite = True  # nothing to resume: start again
    shutil.rmtree(out_dir / CHECKPOINTS, ignore_errors=True)
    (out_dir / WARM_START).unlink(missing_ok=True)
    case = build_case(scene, case_dir, end_time=scene.time.end, overwrite=overwrite, progress=say)
    write_json(scene_file, now)
    return case, None


def _write_table(path: Path, table: list[dict]) -> None:
    buf = io.StringIO()
    if table:
        writer = csv.DictWriter(buf, fieldnames=list(table[0]))
        writer.writeheader()
        writer.writerows(table)
    write_text(path, buf.getvalue())


#: why and where the last attempt stopped on a failure (absent after a run that ends well)
STOPPED = "stopped.json"


class RunStopped(RuntimeError):
    """A coupled run stopped on a failure: which step, the cause and what to change. Its
    checkpoints stay (the last one is named); a run of the same scene resumes from it."""


def _remedy(exc: Exception, scene: Scene) -> str:
    from openfoam_cases import FluidDiverged, FluidFailed

    if isinstance(exc, FluidDiverged):  # a blown-up solution or a folded mesh
        return (
            f"the flow or its mesh broke down: try a smaller fluid.dt (now {scene.fluid.dt:g} s) "
            "or fluid.max_courant, or fluid.mesh_motion: sbr_stress (keeps the cells valid to "
            "larger tip rotations, at about three times the outer correctors); warm-start the "
            "changed run from this run's last checkpoint (--warm-start DIR) to keep what is done"
        )
    if isinstance(exc, FluidFailed):
        return "pimpleFoam stopped: see the end of its log below"
    if isinstance(exc, CouplingError):
        return (
            "the coupling did not converge: a smaller fluid.dt, more fluid.outer_correctors "
            f"(now {scene.fluid.outer_correctors}) or coupling.on_max_iterations: warn"
        )
    return "the beam's Newton iteration failed: a smaller fluid.dt, or more newton.max_iterations"


def _end_time(scene: Scene, start: float) -> tuple[float, str]:
    """Where the run ends at the latest, and the setting that puts it there: time.end, or
    sooner time.span from ``start`` (0, or the warm start's time; the recorder's first
    sample, also when resumed)."""
    if scene.time.span is None or scene.time.end <= start + scene.time.span:
        return scene.time.end, "time.end"
    return start + scene.time.span, "time.span"


def run_fsi(
    scene: Scene,
    out_dir: str | Path,
    progress: bool = True,
    overwrite: bool = False,
    stop_after: int | None = None,
    warm_start: str | Path | None = None,
    restart_changed: bool = False,
    processes: int = 1,
    progress_interval: float = 30.0,
) -> dict:
    """Run the coupled scene into ``out_dir``; returns the summary.

    A run stopped at any point (killed, Ctrl-C, a failure) is resumed by the same
    call from its last checkpoint. ``stop_after`` ends the run after that many
    committed steps as if it had been killed (for tests of the restart).
    ``warm_start`` (a run directory) starts a new run from that run's last checkpoint
    (fluid and beam state; the voltage where the one-way circuit over the source's motion
    has it): another electrode, load or neighbouring flow condition on an established
    limit cycle. With ``time.settle`` the run ends once on its limit
    cycle (counted from the start or the warm start). ``processes`` > 1 runs pimpleFoam
    under mpirun on that many ranks. ``restart_changed`` starts again
    when ``out_dir`` holds a run of another scene (by default that is an error). Without
    ``progress`` (no bar) a progress line goes to stdout every ``progress_interval``
    seconds; ``progress.json`` holds the same either way.
    """
    from openfoam_cases import FluidFailed, FluidRun

    if scene.fluid is None or scene.time is None:
        raise ValueError("fluid: a coupled run needs a fluid and a time section")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    say = (lambda line: tqdm.write(line)) if progress else None
    warm = None
    if warm_start is not None and restart_changed and (out_dir / "fluid").exists():
        overwrite = overwrite or not _holds_this_run(out_dir, scene)
    if warm_start is not None and not overwrite and (out_dir / "fluid").exists():
        gather_fluid_times(out_dir)  # a killed parallel run's restart points count too
    if (
        warm_start is not None
        and not overwrite
        and (out_dir / "fluid").exists()
        and not has_restart_point(out_dir, scene.fluid.dt)
    ):
        # a warm start stopped before its first restart point: start it again from its
        # source (a resume would find no point and start from rest)
        overwrite = True
    if warm_start is not None and (overwrite or not (out_dir / "fluid").exists()):
        case, warm, warm_scene = warm_case(scene, out_dir, Path(warm_start), say)
        checkpoint = None
    else:
        case, checkpoint = _prepare_case(scene, out_dir, overwrite, say, restart_changed)

    model = BeamModel(scene)
    beam = DynamicBeam(
        model, scene.time.rho_inf, scene.newton.tolerance, scene.newton.max_iterations
    )
    loads = SceneLoads(model, scene)
    iface = InterfaceMap(model, np.asarray(case.s), scene.coupling.rotation)
    recorder = Recorder(model, scene.output.stations)
    accelerator = accelerator_for(scene, iface.n)
    if warm is not None:
        # the source's motion and fluid load; the new circuit at its one-way voltage, the
        # change of the piezoelectric moment balanced statically
        b = warm.beam
        state = beam.start(
            b.t, b.d, b.v, b.g, warm_voltage(model, warm), source_moment(warm_scene, b)
        )
        accelerator.restore(warm.accelerator, new_tolerance=True)
        recorder.add(state.t, state.d, state.phi)
    elif checkpoint is None:
        d0 = np.zeros(model.n_dofs)
        if scene.initial is not None:
            d0 = initial_displacement(model, scene.initial)
        state = beam.start(0.0, d0, np.zeros(model.n_dofs), loads(0.0))
        recorder.add(state.t, state.d, state.phi)
    else:
        beam.restore(checkpoint.beam)
        accelerator.restore(checkpoint.accelerator)
        recorder.restore(checkpoint.recorder)
    # progress in simulated seconds: with an adaptive fluid step the step count is unknown
    first = beam.checkpoint()  # the start, or the state resumed from
    done = first.step
    end_time, cap = _end_time(scene, float(recorder.t[0]))
    bar = tqdm(
        total=end_time,
        initial=first.t,
        desc="fsi",
        unit="s",
        bar_format="{desc}: {percentage:3.0f}%|{bar}| t = {n:.4f}/{total:g} s "
        "[{elapsed}<{remaining}]{postfix}",
        mininterval=1.0,
        disable=not progress,
    )
    every = scene.output.every
    writer = CheckpointWriter(out_dir, scene.fluid.write_interval, scene.fluid.dt)
    settle = scene.time.settle
    # a warm start's limit cycle is counted from where it started
    since = max(settle.after, float(recorder.t[0])) if settle is not None else 0.0
    # without the bar (a workflow job's log) a line at a steady interval says how it goes
    shown = RunProgress(
        out_dir, end_time, cap, settle, since,
        emit=None if progress else (lambda line: print(line, flush=True)),
        interval=progress_interval,
    )  # fmt: skip
    for stale in (PROGRESS, f"{UNSETTLED}.json", f"{UNSETTLED}.npz", f"{UNSETTLED}.png"):
        (out_dir / stale).unlink(missing_ok=True)

    def on_commit(st):
        if st.step % every == 0:
            recorder.add(st.t, st.d, st.phi)
        if writer.maybe_write(st, accelerator, recorder, driver) is not None:
            prune_checkpoints(out_dir, keep=2)
            if settle is not None:
                ended = settle_state(recorder, model, settle, since)
                if ended is not None:
                    raise Settled(ended)
        shown.maybe_report(st, recorder, model, driver)
        bar.update(st.t - bar.n)
        bar.set_postfix_str(f"step {st.step}", refresh=False)
        if stop_after is not None and st.step >= done + stop_after:
            raise KeyboardInterrupt(f"stopped after {stop_after} steps")

    tic = time.perf_counter()
    fluid = FluidRun(
        case,
        end_time=end_time,
        n_outer=scene.fluid.outer_correctors,
        clean=checkpoint is None and warm is None,
        processes=processes,
    )
    driver = CouplingDriver(
        beam,
        fluid,
        iface,
        accelerator,
        external_load=loads,
        on_max_iterations=scene.coupling.on_max_iterations,
        on_commit=on_commit,
        predictor=scene.coupling.predictor,
    )
    if checkpoint is not None:
        driver.restore(checkpoint.records, checkpoint.unconverged_steps)
    if warm is not None:  # the starting point is this run's first restart point
        writer.write(beam.checkpoint(), accelerator, recorder, driver)
    ended = None
    (out_dir / STOPPED).unlink(missing_ok=True)  # an earlier attempt's failure
    try:
        fluid.start()
        driver.run()
    except Settled as why:
        ended = why.args[0]
        if say:
            what = "on its limit cycle" if ended == "limit cycle" else "its motion died away"
            say(f"{what} at t = {beam.checkpoint().t:.4g} s: stopping")
    except (FluidFailed, CouplingError, NewtonError) as exc:
        last = beam.checkpoint()
        tip_rotation = float(np.max(np.abs(recorder.d[: recorder.n, -1])))
        kept = latest_checkpoint_time(out_dir)
        cause = str(exc).split("\n")[0]
        remedy = _remedy(exc, scene)
        lines = [
            f"stopped in step {last.step + 1} (after t = {last.t:.6g} s; largest tip rotation "
            f"so far {tip_rotation:.3g} rad): {cause}",
            f"remedy: {remedy}",
        ]
        if kept is not None:
            lines.append(f"checkpoint kept: t = {kept:g} s in {out_dir}")
        if getattr(exc, "tail", ""):
            lines.append(exc.tail)
        # kept beside the checkpoints (a failed job's outputs are deleted, this is not):
        # tables and reports read why and where a run stopped from here
        write_json(
            out_dir / STOPPED,
            {
                "step": last.step + 1,
                "after_t_s": float(last.t),
                "tip_rotation_max_rad": tip_rotation,
                "cause": cause,
                "kind": type(exc).__name__,
                "remedy": remedy,
                "checkpoint_t_s": kept,
            },
        )
        raise RunStopped("\n".join(lines)) from exc
    finally:
        fluid.finish()
        bar.close()
    wall = time.perf_counter() - tic

    result = recorder.result(scene, model.electrode is not None, {})
    arrays = result.arrays()
    if ended == NO_FLUTTER:  # the criterion then ranks nothing: every range harvests 0 V
        arrays["outcome"] = np.array(NO_FLUTTER)
    write_npz(out_dir / "beam.npz", **arrays)
    _write_table(out_dir / "coupling.csv", driver.table())
    summary = {
        "analysis": "fsi",
        "seconds": wall,
        "resumed_from": checkpoint.time if checkpoint is not None else None,
        "warm_start": (
            json.loads((out_dir / WARM_START).read_text())
            if (out_dir / WARM_START).exists()
            else None
        ),
        "end_time": float(recorder.t[recorder.n - 1]),
        # "limit cycle" or "no flutter" (time.settle), else the cap that ended it
        "stopped": ended or cap,
        "coupling": driver.summary(),
        "fluid_timings": fluid.timings.as_dict(),
        "cells": case.manifest.cells,
        "lumped_points": int(iface.n),
        "beam_newton_iterations": beam.stats.newton_iterations,
        "short_wave_rotation": recorder.short_wave_rotation(),
    }
    if result.voltage is not None and result.voltage.size:
        summary["voltage_max_abs"] = float(np.max(np.abs(result.voltage)))
    rest = model.elements.X[-1]
    tip = (result.x[:, -1] - rest[0]) * model.normal[0] + (
        result.z[:, -1] - rest[1]
    ) * model.normal[1]
    summary["tip_max_abs_m"] = float(np.max(np.abs(tip)))
    summary["lco"] = lco_summary(result.t, tip, result.voltage)
    t_since, tip_since = tip_motion(recorder, model, since)
    rtol = settle.rtol if settle is not None else 0.02
    periods = settle.periods if settle is not None else 4
    summary["outcome"] = classify_motion(
        t_since, tip_since, rtol=rtol, min_periods=periods
    ).as_dict()
    if ended == NO_FLUTTER:
        summary["outcome"]["kind"] = "decaying"
    if settle is not None and ended is None:
        # not settled by its cap: a record the workflow does not delete with the outputs
        write_unsettled(
            out_dir, result.t, tip, result.voltage,
            {"cap": cap, "end_s": end_time, "outcome": summary["outcome"],
             "reason": f"not settled by {cap} ({end_time:g} s): {summary['outcome']['reason']}"},
        )  # fmt: skip
    final = shown.report(beam.checkpoint(), recorder, model, driver, status=summary["stopped"])
    if not progress:
        print(f"ended: {summary['stopped']} | " + RunProgress.line(final), flush=True)
    write_json(out_dir / "summary.json", summary)
    return summary
