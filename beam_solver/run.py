"""Running a structure-only scene (static or dynamic) and recording its results."""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

from peh_scene import Scene, Static

from .dynamics import DynamicBeam
from .initial import initial_displacement
from .loads import SceneLoads
from .model import BeamModel
from .output import write_json, write_npz, write_vtk_series
from .record import BeamResult, Recorder
from .static import solve_static

__all__ = ["BeamResult", "run_scene", "save_result"]

VTK_FRAMES_DEFAULT = 50


def _progress(total: int, desc: str, enabled: bool):
    return tqdm(total=total, desc=desc, unit="step", mininterval=1.0, disable=not enabled)


def run_static(scene: Scene, progress: bool = True) -> BeamResult:
    model = BeamModel(scene)
    loads = SceneLoads(model, scene)
    steps = (scene.static or Static()).steps  # the default lives in the scene model
    tic = time.perf_counter()
    with _progress(steps, "static", progress) as bar:
        factors, path, iters = solve_static(
            model,
            loads.static,
            steps,
            tolerance=scene.newton.tolerance,
            max_iterations=scene.newton.max_iterations,
            progress=bar,
        )
    rec = Recorder(model, scene.output.stations, steps)
    for lf, d in zip(factors, path, strict=True):
        rec.add(lf, d, 0.0)
    summary = {
        "analysis": "static",
        "steps": steps,
        "newton_iterations": int(sum(iters)),
        "seconds": time.perf_counter() - tic,
    }
    return rec.result(scene, False, summary)


def run_dynamic(scene: Scene, progress: bool = True) -> BeamResult:
    model = BeamModel(scene)
    loads = SceneLoads(model, scene)
    tm = scene.time
    n_steps = int(math.ceil(tm.end / tm.dt - 1e-9))
    beam = DynamicBeam(model, tm.rho_inf, scene.newton.tolerance, scene.newton.max_iterations)
    d0 = np.zeros(model.n_dofs)
    if scene.initial is not None:
        d0 = initial_displacement(model, scene.initial)
    state = beam.start(0.0, d0, np.zeros(model.n_dofs), loads(0.0))
    every = scene.output.every
    rec = Recorder(model, scene.output.stations, n_steps // every + 1)
    rec.add(state.t, state.d, state.phi, state.extra[:, 1])
    tic = time.perf_counter()
    with _progress(n_steps, "dynamic", progress) as bar:
        for k in range(1, n_steps + 1):
            t1 = k * tm.dt
            state = beam.advance(t1 - state.t, loads(t1))
            if k % every == 0:
                rec.add(state.t, state.d, state.phi, state.extra[:, 1])
            bar.update(1)
    wall = time.perf_counter() - tic
    st = beam.stats
    summary = {
        "analysis": "dynamic",
        "steps": n_steps,
        "dt": tm.dt,
        "rho_inf": tm.rho_inf,
        "elements": scene.beam.elements,
        "newton_iterations": st.newton_iterations,
        "newton_iterations_max": int(max(st.history, default=0)),
        "seconds": wall,
        "seconds_assembly": st.seconds_assembly,
        "seconds_solve": st.seconds_solve,
        "ms_per_step": 1e3 * wall / max(n_steps, 1),
        "ms_per_newton_iteration": 1e3 * wall / max(st.newton_iterations, 1),
    }
    return rec.result(scene, model.electrode is not None, summary)


def run_scene(scene: Scene, progress: bool = True) -> BeamResult:
    """Run a structure-only scene: static when it has no ``time`` section, else dynamic."""
    if scene.fluid is not None:
        raise ValueError(
            "fluid: this scene has a fluid section; run it with 'python -m beam_solver fsi'"
        )
    runner = run_dynamic if scene.analysis == "dynamic" else run_static
    return runner(scene, progress)


def save_result(result: BeamResult, out_dir: Path) -> dict[str, Path]:
    """Write beam.npz, the ParaView series (vtk/beam.pvd) and summary.json into ``out_dir``."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = {"npz": out_dir / "beam.npz", "summary": out_dir / "summary.json"}
    write_npz(paths["npz"], **result.arrays())
    nt = result.t.size
    vtk_every = result.scene.output.vtk_every if result.scene else 0
    stride = vtk_every or max(1, nt // VTK_FRAMES_DEFAULT)
    sel = np.arange(0, nt, stride)
    paths["pvd"] = write_vtk_series(
        out_dir / "vtk",
        "beam",
        result.t[sel],
        result.x[sel],
        result.z[sel],
        {"psi": result.psi[sel]},
    )
    summary = dict(result.summary)
    if result.voltage is not None and result.voltage.size:
        summary["voltage_max_abs"] = float(np.max(np.abs(result.voltage)))
    summary["tip"] = {
        "x": float(result.x[-1, -1]),
        "z": float(result.z[-1, -1]),
        "psi": float(result.psi[-1, -1]),
    }
    write_json(paths["summary"], summary)
    return paths
