"""The two-way power optimum of one condition: range and load searched on coupled runs.

Rule ``two_way_search`` (the conditions of the config's ``two_way_search:``). Glue only:
the search is :func:`acc.two_way_search.search_two_way` on the condition's one-way field;
each of its runs is ``python -m beam_solver fsi --warm-start`` from the nearest finished
run's limit cycle (the condition's own for the first), in ``two_way_search/runNN/``. A
rerun of the job finds its finished runs there and does not run them again (the search is
deterministic: it asks for the same designs in the same order).

After the search, from its best run's limit cycle: the condition's one-way best
segmented design on its own loads (``segNN/``) and its one-way best single-load wiring,
series or parallel (``wireNN/``), each with its loads scaled by one factor searched by
Brent's method in log (``segment_runs``, ``wired_runs``).

Writes ``search.json`` (the short list, every run, the best design, where the search
stopped, the energy balance fitted on the load step's runs with its error on the others
and its own optimum, the segmented and the wired design's runs under ``segmented`` and
``wired``, the wall time) and ``search.csv`` (one row a search run).
"""

import json
import subprocess
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TextIO

import numpy as np

from acc.designs import best_wired, pick_design
from acc.load_search import best_load
from acc.record import load_record
from acc.two_way_search import (
    OneWayField,
    SearchBudget,
    TwoWayOutcome,
    fit_on_loads,
    model_optimum,
    search_two_way,
)
from acc.wiring import design_power
from peh_io import RunFolder, read_csv, write_csv, write_json
from peh_signals import lco_period, steady_metrics

DEAD = TwoWayOutcome(0.0, False, 0.0, None)
#: a short-listed design's fields (acc.two_way_search.OneWayField.short_list)
DESIGN_KEYS = ("x1_m", "x2_m", "R_Ohm", "one_way_W")


def outcome_of(run_dir: Path) -> TwoWayOutcome:
    """A finished two-way run's outcome: the mean power of its load (of every segment's
    own load, for segments on their own loads) over its steady periods, or over its last
    whole period for a run its cap ended first; 0 where the flutter died."""
    run = RunFolder(run_dir)
    summary = json.loads(run.summary.read_text())
    motion = summary.get("outcome") or {}
    if motion.get("kind") == "decaying":
        return DEAD
    with np.load(run.beam) as d:
        t, tip = d["t"], d["z"][:, -1]
        if "segment_resistances" in d:  # segments on their own loads: each on its own
            V, Rs = d["segment_voltages"].T, d["segment_resistances"]
        else:  # one load: one electrode, or segments wired to it (voltage: the load's)
            V, Rs = d["voltage"][None, :], np.atleast_1d(d["resistance"])
    T = lco_period(t, tip[None, :])
    last = t >= t[-1] - T
    power, steady = float(np.sum(np.mean(V[:, last] ** 2, axis=1) / Rs)), False
    lco = summary.get("lco") or {}
    if lco.get("reached"):
        T = 1.0 / lco["frequency_hz"]
        m = steady_metrics(t, V, Rs, period=T)
        if np.all(np.isfinite(m.mean_power)):
            power, steady = float(np.sum(m.mean_power)), True
    return TwoWayOutcome(power, steady, float(0.5 * np.ptp(tip[last])), 1.0 / T)


def circuit_sets(electrodes, wiring: str = "separate") -> list[str]:
    """The ``--set`` overrides of a design: ``[(x1, x2, R, polarity)]``, the first the
    circuit's own electrode, the others its segments, each on its own load (``wiring``
    separate) or all on the first's one load (parallel, series: the others' ``R`` unused,
    the first's polarity taken as +1). One electrode, wired or not, is one electrode."""
    (x1, x2, R, _), *rest = electrodes
    sets = [f"circuit.electrode=[{x1!r}, {x2!r}]", f"circuit.resistance={R!r}"]
    if wiring == "separate":
        segments = [{"electrode": [a, b], "resistance": r, "polarity": int(s)}
                    for a, b, r, s in rest]  # fmt: skip
        return [*sets, f"circuit.segments={json.dumps(segments)}"]
    segments = [{"electrode": [a, b], "polarity": int(s)} for a, b, _, s in rest]
    return [*sets, f"circuit.segments={json.dumps(segments)}",
            f"circuit.wiring={wiring if rest else 'separate'}"]  # fmt: skip


def _same_design(run_dir: Path, electrodes, wiring: str = "separate") -> bool:
    """The folder holds an ended two-way run of this design, so wired (a rerun of the
    job; a wired segment's load is the circuit's one)."""
    run = RunFolder(run_dir)
    try:
        circuit = json.loads(run.scene.read_text())["circuit"]
    except (FileNotFoundError, KeyError):
        return False
    R = circuit["resistance"]
    ran = [(*circuit["electrode"], R, 1)]
    ran += [(*g["electrode"], g.get("resistance") or R, g.get("polarity", 1))
            for g in circuit.get("segments") or []]  # fmt: skip
    wired = wiring if len(electrodes) > 1 else "separate"
    return (run.summary.exists() and circuit.get("coupling") == "two_way"
            and circuit.get("wiring", "separate") == wired and len(ran) == len(electrodes)
            and np.allclose(np.array(ran, dtype=float), np.array(electrodes, dtype=float),
                            rtol=1e-9, atol=1e-12))  # fmt: skip


@dataclass
class DesignRuns:
    """The two-way runs of one condition's designs, each in its own folder under
    ``out_dir``, warm-started from a finished run's limit cycle and capped at its end plus
    ``warm_periods`` periods; each command and its output go to ``log``."""

    scene: str
    out_dir: Path
    period: float
    warm_periods: float
    log: TextIO
    condition: str

    def say(self, line: str) -> None:
        self.log.write(line + "\n")
        self.log.flush()

    def run(self, name: str, electrodes, start: Path, wiring: str = "separate") -> TwoWayOutcome:
        run_dir = self.out_dir / name
        if _same_design(run_dir, electrodes, wiring):
            self.say(f"{name}: ended earlier, read from {run_dir}")
            return outcome_of(run_dir)
        end = json.loads(RunFolder(start).summary.read_text())["end_time"]
        end += self.warm_periods * self.period
        sets = [
            *circuit_sets(electrodes, wiring), "circuit.coupling=two_way", f"time.end={end!r}",
            # the run ends when its own voltage settles: no ranking is made on it
            "time.settle.studies=[]",
        ]  # fmt: skip
        cmd = [
            sys.executable, "-m", "beam_solver", "fsi", self.scene,
            *(a for o in sets for a in ("--set", o)), "--warm-start", str(start),
            "--out", str(run_dir), "--restart-changed", "--allow-unsettled", "--quiet",
        ]  # fmt: skip
        self.say(" ".join(cmd))
        rc = subprocess.call(cmd, stdout=self.log, stderr=subprocess.STDOUT)
        if rc != 0:
            sys.exit(f"{self.condition} {name} {wiring} {electrodes} failed (exit {rc}); "
                     f"see {self.log.name}")  # fmt: skip
        return outcome_of(run_dir)


def _start(sm, out: str, log: TextIO):
    """The condition's record and runner; None (with the record written that says why)
    where the condition has no limit cycle to start from."""
    rec = load_record(sm.input.record, 0.0)
    source = json.loads(Path(sm.input.summary).read_text())
    lco = source.get("lco") or {}
    if rec.outcome is not None or not lco.get("reached"):
        said = rec.outcome or "no limit cycle to start from"
        write_json(out, {"condition": sm.wildcards.condition, "outcome": said, "runs": [],
                         "best": None})  # fmt: skip
        log.write(f"{sm.wildcards.condition}: {said}: nothing to run\n")
        return None
    runs = DesignRuns(sm.input.scene, Path(out).parent, 1.0 / lco["frequency_hz"],
                      float(sm.params.warm_periods), log, sm.wildcards.condition)  # fmt: skip
    return rec, runs


def main(sm) -> None:
    tic = time.perf_counter()
    out_dir = Path(sm.output.search).parent
    log = open(sm.log[0], "w")  # noqa: SIM115 (open for the whole search, each run appends)
    started = _start(sm, sm.output.search, log)
    if started is None:
        write_csv(sm.output.table, [], ["name"])
        return
    rec, runs = started
    source_dir, say, run_design = Path(sm.input.summary).parent, runs.say, runs.run

    def run(name, x1, x2, R, warm):
        return run_design(name, [(x1, x2, R, 1)], out_dir / warm.name if warm else source_dir)

    field = OneWayField.from_record(rec)
    budget = SearchBudget(**sm.params.budget)
    found = search_two_way(field, run, budget, log=say)
    rows = [r.row() for r in found.runs]
    for r in rows:
        r["seconds"] = _seconds(out_dir / r["name"])
    best = found.best
    record = {
        "condition": sm.wildcards.condition,
        "budget": sm.params.budget,
        "short_list": [dict(zip(DESIGN_KEYS, s, strict=True)) for s in found.short_list],
        "runs": rows,
        "best": best.row() if best else None,
        "stopped": found.stopped,
        "one_way_optimum": dict(zip(DESIGN_KEYS, found.short_list[0], strict=True)),
        "model": model_record(field, found),
    }
    designs = json.loads(Path(sm.input.designs).read_text()).get("designs") or []
    record.update(design_records(field, designs, sm.params.segments, best, budget, run_design,
                                 out_dir, say))  # fmt: skip
    seconds = [r["seconds"] for r in rows]
    for k in ("segmented", "wired"):
        seconds += [r["seconds"] for r in (record.get(k) or {}).get("runs", [])]
    record.update(run_seconds=round(sum(seconds), 1), wall_s=round(time.perf_counter() - tic, 1))
    write_csv(sm.output.table, rows)
    write_json(sm.output.search, record)
    said = "none: the flutter died in every run"
    if best:
        said = f"[{best.x1_m:.4f}, {best.x2_m:.4f}] m, {best.R_Ohm:.4g} Ohm, "
        said += f"{best.outcome.power_W:.4g} W"
    say(f"{sm.wildcards.condition}: {len(rows)} runs, {found.stopped}; best {said}")
    log.close()


def _seconds(run_dir: Path) -> float:
    return round(json.loads(RunFolder(run_dir).summary.read_text()).get("seconds", 0.0), 1)


def design_electrodes(design) -> list[tuple[float, float, float, int]]:
    """A design row's electrodes ``[(x1, x2, R, polarity)]`` (a wired design's one load on
    each), every polarity flipped with the first's so that the first is +1 (the circuit's
    own electrode): a sign of the load's voltage, no change of power."""
    n = len(design["x1_m"])
    loads = design["R_Ohm"] if len(design["R_Ohm"]) == n else [design["R_Ohm"][0]] * n
    sign = int(design["polarity"][0])
    ends = zip(design["x1_m"], design["x2_m"], loads, design["polarity"], strict=True)
    return [(float(a), float(b), float(r), sign * int(s)) for a, b, r, s in ends]


def one_way_power(field, electrodes, wiring: str = "separate") -> float:
    """A design's one-way power (W) on its loads: every electrode's own (separate), or
    the wiring's one source on the first's load (:func:`acc.wiring.design_power`)."""
    if wiring == "separate" or len(electrodes) == 1:
        return sum(float(field.power(a, b, r)) for a, b, r, _ in electrodes)
    i, j = (np.array([field.station(e[k]) for e in electrodes]) for k in (0, 1))
    s = np.array([e[3] for e in electrodes])
    P, _ = design_power(field.spec, field.x, field.c, field.theta, i, j, s, wiring,
                        electrodes[0][2])  # fmt: skip
    return float(P)


def load_factor_record(field, design, best, budget, run_design, out_dir, say, *, wiring,
                       prefix, label, max_runs) -> dict:  # fmt: skip
    """A design run two-way with every load scaled by one factor, searched by Brent's
    method in log q from the factor the single range's search found (its two-way best
    load over its one-way best), within ``max_runs`` runs named ``prefix00``, ... and
    each warm-started from the search's best run."""
    ends = design_electrodes(design)
    own, _ = field.best_load(best.x1_m, best.x2_m)
    q0 = best.R_Ohm / own
    runs = []

    def power_of(q):
        name = f"{prefix}{len(runs):02d}"
        electrodes = [(a, b, q * r, s) for a, b, r, s in ends]
        outcome = run_design(name, electrodes, out_dir / best.name, wiring=wiring)
        one_way = one_way_power(field, electrodes, wiring)
        loads = [e[2] for e in electrodes] if wiring == "separate" else [electrodes[0][2]]
        runs.append({"name": name, "load_factor": q, "R_Ohm": loads, "one_way_W": one_way,
                     **outcome.row(), "seconds": _seconds(out_dir / name)})  # fmt: skip
        say(f"{name} {label}, loads x{q:.3g}: {outcome.power_W:.4g} W two-way "
            f"({one_way:.4g} W one-way)")  # fmt: skip
        return outcome.power_W

    found = best_load(power_of, q0 / budget.load_span, q0 * budget.load_span,
                      rtol=budget.load_rtol, max_evaluations=max_runs)  # fmt: skip
    top = max(runs, key=lambda r: r["two_way_power_W"])
    single = best.outcome.power_W
    return {
        "design": design, "runs": runs, "best": top if top["two_way_power_W"] > 0 else None,
        "single_two_way_W": single,
        "gain_over_single_percent": 100.0 * (top["two_way_power_W"] / single - 1.0),
        "stopped": "done" if found.converged else f"runs spent ({max_runs})",
    }  # fmt: skip


def segmented_record(field, design, best, budget, run_design, out_dir, say) -> dict:
    """The one-way best segmented design on its own loads, run two-way with every load
    scaled by one factor (:func:`load_factor_record`, ``segment_runs``)."""
    return load_factor_record(field, design, best, budget, run_design, out_dir, say,
                              wiring="separate", prefix="seg", label="segmented",
                              max_runs=budget.segment_runs)  # fmt: skip


def wired_record(field, design, best, budget, run_design, out_dir, say) -> dict:
    """The one-way best single-load wired design (series or parallel,
    :func:`acc.designs.best_wired`), run two-way with its one load scaled by one factor
    (:func:`load_factor_record`, ``wired_runs``)."""
    return load_factor_record(field, design, best, budget, run_design, out_dir, say,
                              wiring=design["wiring"], prefix="wire",
                              label=f"{design['wiring']}-wired",
                              max_runs=budget.wired_runs)  # fmt: skip


def design_records(field, designs, segments, best, budget, run_design, out_dir, say) -> dict:
    """The condition's one-way best designs of ``segments`` segments (its designs.json
    rows) run two-way from the search's ``best`` run: ``segmented`` (on their own loads,
    :func:`segmented_record`) and ``wired`` (on one load, :func:`wired_record`), each
    where the design exists, its budget is not 0 and a search run still flutters."""
    out = {}
    if best is None:
        return out
    segmented = pick_design(designs, "segmented", "separate", segments)
    if segmented is not None and budget.segment_runs:
        out["segmented"] = segmented_record(field, segmented, best, budget, run_design,
                                            out_dir, say)  # fmt: skip
    wired = best_wired(designs, segments)
    if wired is not None and wired["segments"] == 1:
        # no split pays one-way: the best wiring is one electrode on one load, a design the
        # single range's search itself runs, so no run is spent on it
        out["wired"] = {
            "design": wired,
            "runs": [],
            "best": None,
            "one_electrode": True,
            "stopped": "one electrode: the single range's search covers it",
        }
    elif wired is not None and budget.wired_runs:
        out["wired"] = wired_record(field, wired, best, budget, run_design, out_dir, say)
    return out


def model_record(field, found) -> dict | None:
    """The energy balance fitted on the load step's runs: its constants, its error on
    every other run that still flutters, and its optimum over every design; None with
    fewer than two such runs. Where a run harvests more two-way than one-way (a circuit
    that barely acts on the flutter, the two within the one-way estimate's accuracy) no
    capacity fits: the record says why, and the search's answer stands without it."""
    fitted = found.load_runs
    try:
        model = fit_on_loads(found)
    except ValueError as exc:
        return {"fitted_on": [r.name for r in fitted], "not_fitted": str(exc)}
    if model is None:
        return None
    errors = {
        r.name: 100.0 * (float(model.power(r.one_way_W, r.share)[0]) / r.outcome.power_W - 1)
        for r in found.runs if r not in fitted and r.outcome.flutters
    }  # fmt: skip
    x1, x2, R, P = model_optimum(field, model)
    return {
        "capacity_W": model.capacity_W, "stiffening": model.stiffening,
        "fitted_on": [r.name for r in fitted], "errors_percent": errors,
        "max_abs_error_percent": max((abs(e) for e in errors.values()), default=None),
        "optimum": {"x1_m": x1, "x2_m": x2, "R_Ohm": R, "two_way_W": P},
    }  # fmt: skip


def main_robust(sm) -> None:
    """The study's robust design (its worst-case power range and load over every
    condition) run two-way on this condition, from the search's best run: what it
    harvests here beside the condition's own two-way optimum."""
    search = json.loads(Path(sm.input.search).read_text())
    log = open(sm.log[0], "w")  # noqa: SIM115 (open for the run, which appends)
    started = _start(sm, sm.output.robust, log)
    if started is None:
        return
    rec, runs = started
    robust = [r for r in read_csv(sm.input.robust)
              if r.get("objective") == "power" and r["goal"] == "worst_case"]  # fmt: skip
    best = search.get("best")
    if not robust or best is None:
        said = "no robust power design" if not robust else "the flutter died in every search run"
        write_json(sm.output.robust, {"condition": sm.wildcards.condition, "outcome": said})
        return
    x1, x2, R = (float(robust[0][k]) for k in ("x1_m", "x2_m", "R_Ohm"))
    field = OneWayField.from_record(rec)
    outcome = runs.run("robust", [(x1, x2, R, 1)], runs.out_dir / best["name"])
    own = best["two_way_power_W"]
    write_json(sm.output.robust, {
        "condition": sm.wildcards.condition, "x1_m": x1, "x2_m": x2, "R_Ohm": R,
        "one_way_W": float(field.power(x1, x2, R)), **asdict(outcome),
        "own_two_way_optimum_W": own,
        "loss_percent": 100.0 * (1.0 - outcome.power_W / own),
        "seconds": _seconds(runs.out_dir / "robust"),
    })  # fmt: skip
    runs.say(f"robust [{x1:.4f}, {x2:.4f}] m, {R:.4g} Ohm: {outcome.power_W:.4g} W two-way "
             f"against this condition's own {own:.4g} W")  # fmt: skip
    log.close()


if "snakemake" in globals():
    sm = snakemake  # noqa: F821 (the snakemake object)
    main_robust(sm) if "robust" in sm.output.keys() else main(sm)
