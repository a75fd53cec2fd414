"""Turek-Hron FSI2/FSI3: our coupled runs against the published tip displacement.

    python -m beam_solver fsi config/scenes/turek_hron_fsi3.yaml --out runs/fsi3_coarse
    ... (the same scene with fluid.mesh: medium, fine) ...
    python -m benchmarks.turek_hron fsi3 runs/fsi3_coarse runs/fsi3_medium runs/fsi3_fine \
        --out results/turek_hron_fsi3

Per run (one mesh level each): cells, u_y of point A (the flag tip) as mean +- amplitude
and frequency over the limit cycle, their errors against the current reference (Featflow's
tables; openfoam_cases.geometry.turek_hron.REFERENCE) and Turek & Hron (2006), wall time
(total and per simulated second), coupling iterations and outer correctors per step.
The iterations are also given for the steps after the IQN-ILS reuse window filled
(the issue's goal: at most 4 on FSI3 at tolerance 1e-4). Writes ``<out>.json``,
``<out>.csv`` and ``<out>.png`` (tip history of every level).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from beam_solver.coupling import RunFolder
from beam_solver.coupling.driver import WALL_PARTS, read_step_records
from beam_solver.coupling.lco import lco_summary
from beam_solver.output import write_json
from benchmarks.rows import KEEP_HELP, OUT_HELP, kept_rows, record_file, rel
from openfoam_cases.geometry.turek_hron import REFERENCE, REFERENCE_2006
from peh_io import write_csv
from peh_scene import stored_scene

#: the reference today (Featflow's tables) and the 2006 paper's values (history)
PUBLISHED = REFERENCE


def run_figures(run_dir: Path, benchmark: str) -> dict:
    """One run's limit cycle and cost against the published values."""
    folder = RunFolder(run_dir)
    summary = json.loads(folder.summary.read_text())
    scene = stored_scene(folder.scene)
    if scene is None:
        raise SystemExit(f"{folder.scene}: not a scene this version can read")
    rows = read_step_records(folder.coupling)
    iterations = np.array([r.iterations for r in rows])
    correctors = np.array([r.correctors for r in rows])
    reuse = scene.coupling.reuse
    t, uy = tip_history(run_dir)
    lco = lco_summary(t, uy)  # from the record, whatever version wrote the summary
    ref, old = PUBLISHED[benchmark], REFERENCE_2006[benchmark]
    out = {
        "run": rel(run_dir),
        "mesh": scene.fluid.mesh,
        "mesh_motion": scene.fluid.mesh_motion,
        "viscous_traction": scene.fluid.viscous_traction,
        "wall_grading": scene.fluid.wall_grading,
        **_layer(scene.fluid),
        "ddt": scene.fluid.ddt,
        "cells": summary["cells"],
        "dt_s": scene.fluid.dt,
        "rho_inf": scene.time.rho_inf,
        "reuse": reuse,
        "rotation": scene.coupling.rotation,
        "predictor": scene.coupling.predictor,
        "coupling_tolerance": scene.coupling.tolerance,
        "end_s": scene.time.end,
        # from the per-step table, so a resumed run counts all its steps (not start-up)
        "wall_s": float(sum(getattr(r, k) for r in rows for k in WALL_PARTS)),
        "fluid_s": summary["coupling"]["seconds_fluid"],
        "iterations_mean": float(iterations.mean()),
        "iterations_mean_after_reuse": float(iterations[reuse:].mean()),
        "iterations_max": int(iterations.max()),
        "correctors_mean": float(correctors.mean()),
        "unconverged_steps": summary["coupling"]["unconverged_steps"],
        "limit_cycle": lco["reached"],
    }
    out["wall_per_simulated_s"] = out["wall_s"] / rows[-1].time
    if lco["reached"]:
        out.update(
            mean_m=lco["tip_mean_m"],
            amplitude_m=lco["tip_amplitude_m"],
            frequency_hz=lco["frequency_hz"],
            lco_from_s=lco["start_s"],
            amplitude_error=lco["tip_amplitude_m"] / ref["amplitude_m"] - 1.0,
            frequency_error=lco["frequency_hz"] / ref["frequency_hz"] - 1.0,
            amplitude_error_2006=lco["tip_amplitude_m"] / old["amplitude_m"] - 1.0,
            frequency_error_2006=lco["frequency_hz"] / old["frequency_hz"] - 1.0,
        )
    else:
        out["reason"] = lco["reason"]
    return out


def _layer(fluid) -> dict:
    """The run's near-wall layer in coarse-level lengths (None: wall_grading's cells)."""
    layer = fluid.layer
    return {
        "layer_first_cell_m": None
        if layer is None
        else layer.first_cell_height(fluid.viscosity / fluid.density),
        "layer_growth": None if layer is None else layer.growth,
        "layer_end_cell_m": None if layer is None else layer.end_cell,
    }


def tip_history(run_dir: Path) -> tuple[np.ndarray, np.ndarray]:
    """Time and u_y of the tip (m) from beam.npz (the beam lies along +x)."""
    with np.load(RunFolder(run_dir).beam) as d:
        z = d["z"][:, -1]
        return d["t"], z - z[0]


def figure(runs: list[Path], rows: list[dict], benchmark: str, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ref = PUBLISHED[benchmark]
    fig, ax = plt.subplots(figsize=(9, 4), constrained_layout=True)
    for run, row in zip(runs, rows, strict=True):
        t, uy = tip_history(run)
        label = (
            f"{row['mesh']} ({row['cells']} cells), dt {row['dt_s']:g} s, "
            f"{row['rotation']} rotations, rho_inf {row['rho_inf']:g}, reuse {row['reuse']}"
        )
        if row.get("mesh_motion", "laplacian") != "laplacian":
            label += f", {row['mesh_motion']} motion"
        if row["wall_grading"] != 1.0:
            label += f", grading {row['wall_grading']:g}"
        if row.get("layer_first_cell_m") is not None:
            label += f", layer {1e3 * row['layer_first_cell_m']:.3g} mm"
        if row.get("coupling_tolerance", 1e-4) != 1e-4:
            label += f", coupling tolerance {row['coupling_tolerance']:g}"
        if row.get("predictor", "beam") != "beam":
            label += f", {row['predictor']} predictor"
        ax.plot(t, 1e3 * uy, lw=0.8, label=label)
    for sign in (-1, 1):
        ax.axhline(1e3 * (ref["mean_m"] + sign * ref["amplitude_m"]), color="k", ls="--", lw=0.8)
    ax.set_xlabel("t, s")
    ax.set_ylabel("u_y of point A, mm")
    ax.set_title(f"Turek-Hron {benchmark.upper()}: dashed = Featflow's mean +- amplitude")
    ax.legend(loc="upper left")
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("benchmark", choices=sorted(PUBLISHED))
    ap.add_argument("runs", nargs="+", type=Path, help="fsi output directories, coarse first")
    ap.add_argument("--out", type=Path, required=True, help=OUT_HELP)
    ap.add_argument("--keep", action="store_true",
                    help=KEEP_HELP + " (the figure draws the given runs only)")  # fmt: skip
    args = ap.parse_args(argv)
    for run in args.runs:
        f = RunFolder(run)
        missing = [p.name for p in (f.summary, f.scene, f.coupling, f.beam) if not p.exists()]
        if missing:
            print(f"{run}: no {', '.join(missing)}; is the run finished?", file=sys.stderr)
            return 2
    rows = new = [run_figures(run, args.benchmark) for run in args.runs]
    earlier = record_file(args.out, ".json")
    if args.keep and earlier.exists():
        rows = kept_rows(json.loads(earlier.read_text())["runs"], rows, lambda r: r["run"])
    result = {"benchmark": args.benchmark, "published": PUBLISHED[args.benchmark], "runs": rows}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_json(record_file(args.out, ".json"), result)
    write_csv(record_file(args.out, ".csv"), rows)
    figure(args.runs, new, args.benchmark, record_file(args.out, ".png"))
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
