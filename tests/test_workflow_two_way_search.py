"""The two-way search's glue (workflow/scripts/two_way_search.py): what a finished run's
folder says it harvested, and which folders hold a run of the asked design. The search
itself: tests/test_acc_two_way_search.py; the rule end to end: tests/test_workflow.py
(slow)."""

import importlib
import json
import math
from pathlib import Path

import numpy as np
import pytest

from acc.two_way_search import TwoWayOutcome
from workflow.scripts.two_way_search import DEAD, _same_design, circuit_sets, outcome_of

F, R = 20.0, 400.0


def run_folder(path, *, amplitude, lco=True, kind="limit cycle", growth=0.0):
    """A two-way run's folder: a voltage a cos(w t) (times e^(growth t)) and a tip in
    phase with it, over 10 periods."""
    t = np.linspace(0.0, 10 / F, 10 * 200 + 1)
    env = np.exp(growth * t)
    V = amplitude * env * np.cos(2 * math.pi * F * t)
    z = np.zeros((t.size, 3))
    z[:, -1] = 0.05 * env * np.sin(2 * math.pi * F * t)
    path.mkdir(parents=True)
    np.savez(path / "beam.npz", t=t, voltage=V, z=z, resistance=np.array(R))
    summary = {"outcome": {"kind": kind}, "seconds": 12.0,
               "lco": {"reached": lco, "frequency_hz": F, "tip_amplitude_m": 0.05}}  # fmt: skip
    (path / "summary.json").write_text(json.dumps(summary))
    (path / "scene.json").write_text(
        json.dumps({"circuit": {"electrode": [0.3, 0.5], "resistance": R, "coupling": "two_way"}})
    )
    return path


def test_a_settled_run_harvests_its_mean_power(tmp_path):
    got = outcome_of(run_folder(tmp_path / "a", amplitude=8.0))
    assert got.power_W == pytest.approx(8.0**2 / (2 * R), rel=1e-3)
    assert got.steady and got.flutters
    assert got.frequency_hz == pytest.approx(F)
    assert got.tip_amplitude_m == pytest.approx(0.05, rel=1e-3)


def test_a_run_its_cap_ended_counts_its_last_period_unsettled(tmp_path):
    run = run_folder(tmp_path / "b", amplitude=8.0, lco=False, kind="growing", growth=2.0)
    got = outcome_of(run)
    last = 8.0 * math.exp(2.0 * (10 - 0.5) / F)  # the envelope in the middle of the last period
    assert got.power_W == pytest.approx(last**2 / (2 * R), rel=0.02)
    assert not got.steady and got.flutters
    assert got.frequency_hz == pytest.approx(F, rel=0.01)


def test_a_flutter_that_died_harvests_nothing(tmp_path):
    run = run_folder(tmp_path / "c", amplitude=8.0, lco=False, kind="decaying", growth=-20.0)
    assert outcome_of(run) == DEAD
    assert not DEAD.flutters


def test_only_an_ended_run_of_the_same_design_is_taken_again(tmp_path):
    run = run_folder(tmp_path / "d", amplitude=1.0)
    assert _same_design(run, [(0.3, 0.5, R, 1)])
    assert not _same_design(run, [(0.3, 0.505, R, 1)])
    assert not _same_design(run, [(0.3, 0.5, 1.01 * R, 1)])
    assert not _same_design(run, [(0.3, 0.5, R, 1), (0.55, 0.6, R, 1)])  # segmented
    (run / "summary.json").unlink()  # interrupted: run it (it resumes from its checkpoint)
    assert not _same_design(run, [(0.3, 0.5, R, 1)])
    assert not _same_design(tmp_path / "nowhere", [(0.3, 0.5, R, 1)])


def test_segments_on_their_own_loads_sum_their_powers_and_are_set_as_the_scene_has_them(
    tmp_path,
):
    run = run_folder(tmp_path / "e", amplitude=8.0)
    t = np.load(run / "beam.npz")["t"]
    V = np.stack([8.0 * np.cos(2 * math.pi * F * t), 3.0 * np.sin(2 * math.pi * F * t)], 1)
    np.savez(run / "beam.npz", t=t, voltage=V[:, 0], z=np.load(run / "beam.npz")["z"],
             resistance=np.array(R), segment_voltages=V,
             segment_resistances=np.array([R, 2 * R]))  # fmt: skip
    got = outcome_of(run)
    assert got.power_W == pytest.approx(8.0**2 / (2 * R) + 3.0**2 / (4 * R), rel=1e-3)
    # wired in series to one load: the record's voltage is the load's, no own loads
    np.savez(run / "beam.npz", t=t, voltage=V.sum(axis=1), z=np.load(run / "beam.npz")["z"],
             resistance=np.array(R), segment_voltages=V, wiring="series")  # fmt: skip
    amplitude2 = 8.0**2 + 3.0**2  # the two in quadrature
    assert outcome_of(run).power_W == pytest.approx(amplitude2 / (2 * R), rel=1e-3)
    sets = circuit_sets([(0.3, 0.5, R, 1), (0.55, 0.6, 2 * R, -1)])
    assert sets[:2] == ["circuit.electrode=[0.3, 0.5]", f"circuit.resistance={R!r}"]
    segments = json.loads(sets[2].split("=", 1)[1])
    assert segments == [{"electrode": [0.55, 0.6], "resistance": 2 * R, "polarity": -1}]
    from peh_scene import parse_scene  # the scene model takes what is set

    circuit = parse_scene({"circuit": {"electrode": [0.3, 0.5], "segments": segments}}).circuit
    assert circuit.segments[0].polarity == -1


def test_the_design_table_takes_the_searchs_best_and_the_one_way_optimums_range():
    from workflow.scripts.designs import TWO_WAY, two_way_rows

    def ran(name, x1, x2, R, p2, p1):
        return {"name": name, "x1_m": x1, "x2_m": x2, "R_Ohm": R, "two_way_power_W": p2,
                "one_way_W": p1, "steady": True}  # fmt: skip

    runs = [ran("run00", 0.5, 0.65, 190.0, 13.9, 18.5), ran("run01", 0.5, 0.65, 120.0, 12.1, 16.0),
            ran("run02", 0.49, 0.65, 180.0, 14.2, 18.1)]  # fmt: skip
    one_way = {"x1_m": 0.5, "x2_m": 0.65, "R_Ohm": 191.0, "one_way_W": 18.5}
    search = {"runs": runs, "best": runs[2], "one_way_optimum": one_way}
    best, at_one_way = two_way_rows(search)
    assert best["design"] == "two-way optimum" and best["power_W"] == 14.2
    assert (best["x1_m"], best["R_Ohm"], best["power"]) == ([0.49], [180.0], TWO_WAY)
    assert at_one_way["design"] == "power optimum, two-way" and at_one_way["power_W"] == 13.9
    assert two_way_rows({**search, "best": None}) == []


def test_a_load_step_that_harvests_more_two_way_keeps_the_search_and_says_why_no_model_fits():
    """The slow branch at 12.1 m/s: one load of the search's load step harvested 0.4 % more
    two-way than its one-way estimate, so no capacity fits; the search's record stands."""
    from acc.two_way_search import SearchRun, TwoWaySearch
    from workflow.scripts.two_way_search import model_record

    def ran(name, R, p1, p2):
        return SearchRun(name, "load", 0.47, 0.64, R, p1, 0.5, TwoWayOutcome(p2, True, 0.1, 15.0),
                         None)  # fmt: skip

    found = TwoWaySearch(
        runs=[ran("run00", 171.2, 7.812, 7.714), ran("run01", 114.3, 6.442, 6.467)]
    )
    record = model_record(None, found)
    assert record["fitted_on"] == ["run00", "run01"]
    assert "above its one-way" in record["not_fitted"]


# -- the one-way best designs run two-way after the search (a fake run_design: no runs) --

F_FIELD, THETA, C_PER_M = 20.0, 2.0e-3, 4.0e-7
X = np.linspace(0.12, 0.70, 59)  # 10 mm stations


@pytest.fixture(scope="module")
def field():
    from acc.periodic import limit_cycle_spectrum
    from acc.two_way_search import OneWayField

    w = 2 * math.pi * F_FIELD
    t = np.linspace(0.0, 8 / F_FIELD, 8 * 64 + 1)
    s = (X - X[0]) / (X[-1] - X[0])
    Psi = 0.3 * s**2 + 0.08j * np.sin(3 * math.pi * s)
    Q = np.real(Psi[:, None] * np.exp(1j * w * t)[None, :])
    return OneWayField(limit_cycle_spectrum(t, X, Q), X, C_PER_M, THETA)


def design_row(wiring, power, polarity=(1, -1, 1), R=(300.0,)):
    return {"design": "segmented", "segments": 3, "wiring": wiring, "requested_segments": 3,
            "x1_m": [0.2, 0.4, 0.6], "x2_m": [0.3, 0.5, 0.7], "polarity": list(polarity),
            "R_Ohm": list(R), "power_W": power, "gain_over_single_percent": 10.0}  # fmt: skip


DESIGNS = [design_row("separate", 9.0, R=(300.0, 200.0, 100.0)), design_row("parallel", 7.0),
           design_row("series", 8.0, polarity=(-1, 1, -1), R=(900.0,))]  # fmt: skip


class FakeRuns:
    """``run_design`` without a solver: each run's folder gets the summary the record's
    ``seconds`` reads; the two-way power peaks at load factor ``q_best`` (or the flutter
    dies everywhere)."""

    def __init__(self, out_dir, q_best=2.0, dies=False):
        self.out_dir, self.q_best, self.dies, self.calls = out_dir, q_best, dies, []

    def __call__(self, name, electrodes, start, wiring="separate"):
        self.calls.append((name, electrodes, start, wiring))
        (self.out_dir / name).mkdir(parents=True)
        (self.out_dir / name / "summary.json").write_text(json.dumps({"seconds": 7.0}))
        if self.dies:
            return DEAD
        q = electrodes[0][2] / 900.0  # the series design's load
        return TwoWayOutcome(1.0 / (1.0 + math.log(q / self.q_best) ** 2), True, 0.05, F)


def search_best(field):
    """The search's best run: a range at 1.5 times its one-way best load."""
    from acc.two_way_search import SearchRun

    own, p1 = field.best_load(0.4, 0.65)
    return SearchRun("run03", "range", 0.4, 0.65, 1.5 * own, p1, 0.5,
                     TwoWayOutcome(0.8, True, 0.05, F), "run00")  # fmt: skip


def test_the_wired_design_is_the_one_way_best_single_load_wiring():
    from acc.designs import best_wired

    assert best_wired(DESIGNS, 3)["wiring"] == "series"  # 8 W against parallel's 7 W
    swapped = [{**d, "power_W": 8.5} if d["wiring"] == "parallel" else d for d in DESIGNS]
    assert best_wired(swapped, 3)["wiring"] == "parallel"
    assert best_wired(DESIGNS, 2) is None  # none of 2 segments
    assert best_wired(DESIGNS[:1], 3) is None  # own loads only


def test_a_wired_design_is_set_on_its_one_load_and_taken_again_only_so_wired(tmp_path):
    from peh_scene import parse_scene

    electrodes = [(0.2, 0.3, R, 1), (0.4, 0.5, R, -1), (0.6, 0.7, R, 1)]
    sets = circuit_sets(electrodes, "series")
    assert sets[:2] == ["circuit.electrode=[0.2, 0.3]", f"circuit.resistance={R!r}"]
    assert sets[3] == "circuit.wiring=series"
    segments = json.loads(sets[2].split("=", 1)[1])
    assert segments == [{"electrode": [0.4, 0.5], "polarity": -1},
                        {"electrode": [0.6, 0.7], "polarity": 1}]  # fmt: skip
    given = {"electrode": [0.2, 0.3], "resistance": R, "segments": segments, "wiring": "series"}
    circuit = parse_scene({"circuit": given}).circuit
    assert circuit.wiring == "series" and circuit.segments[0].resistance is None
    # one electrode, wired or not, is one electrode (a wiring needs a further segment)
    assert circuit_sets(electrodes[:1], "parallel")[2:] == ["circuit.segments=[]",
                                                            "circuit.wiring=separate"]  # fmt: skip
    run = run_folder(tmp_path / "w", amplitude=1.0)
    (run / "scene.json").write_text(json.dumps({"circuit": {
        "electrode": [0.2, 0.3], "resistance": R, "coupling": "two_way", "wiring": "series",
        "segments": [{**g, "resistance": None} for g in segments]}}))  # fmt: skip
    assert _same_design(run, electrodes, "series")
    assert not _same_design(run, electrodes, "parallel")
    assert not _same_design(run, electrodes)  # on their own loads: another design
    assert not _same_design(run, [(*e[:2], 2 * R, e[3]) for e in electrodes], "series")


def test_the_wired_design_runs_two_way_on_its_one_load_scaled_within_its_budget(field, tmp_path):
    from acc.two_way_search import SearchBudget
    from acc.wiring import design_power
    from workflow.scripts.two_way_search import design_records

    best, runs = search_best(field), FakeRuns(tmp_path)
    budget = SearchBudget(segment_runs=0, wired_runs=3)
    got = design_records(field, DESIGNS, 3, best, budget, runs, tmp_path, lambda line: None)
    assert set(got) == {"wired"}  # segment_runs 0: the segments on own loads not run
    wired = got["wired"]
    assert wired["design"] == DESIGNS[2]
    assert [r["name"] for r in wired["runs"]] == ["wire00", "wire01", "wire02"]
    assert len(runs.calls) == 3 and wired["stopped"] == "runs spent (3)"
    q0 = best.R_Ohm / field.best_load(best.x1_m, best.x2_m)[0]  # the single range's ratio
    for (_, electrodes, start, wiring), r in zip(runs.calls, wired["runs"], strict=True):
        assert wiring == "series" and start == tmp_path / "run03"
        # one load on every segment, the first of polarity +1 (all flipped with it)
        assert [e[3] for e in electrodes] == [1, -1, 1]
        assert {e[2] for e in electrodes} == {900.0 * r["load_factor"]}
        assert r["R_Ohm"] == [900.0 * r["load_factor"]]
        assert q0 / budget.load_span <= r["load_factor"] <= q0 * budget.load_span
        i, j = (np.array([field.station(e[k]) for e in electrodes]) for k in (0, 1))
        p1, _ = design_power(field.spec, X, C_PER_M, THETA, i, j, np.array([1, -1, 1]),
                             "series", r["R_Ohm"][0])  # fmt: skip
        assert r["one_way_W"] == pytest.approx(float(p1))
        assert r["seconds"] == 7.0
    top = max(wired["runs"], key=lambda r: r["two_way_power_W"])
    assert wired["best"] == top
    assert wired["gain_over_single_percent"] == pytest.approx(
        100 * (top["two_way_power_W"] / 0.8 - 1)
    )
    # beside the segments on their own loads, which keep their own names and loads
    both = design_records(field, DESIGNS, 3, best, SearchBudget(segment_runs=1, wired_runs=1),
                          FakeRuns(tmp_path / "b"), tmp_path / "b", lambda line: None)  # fmt: skip
    assert [r["name"] for r in both["segmented"]["runs"]] == ["seg00"]
    assert len(both["segmented"]["runs"][0]["R_Ohm"]) == 3
    assert [r["name"] for r in both["wired"]["runs"]] == ["wire00"]


def test_a_wired_design_whose_flutter_dies_is_reported_so(field, tmp_path, monkeypatch):
    from acc.two_way_search import SearchBudget
    from workflow.scripts.designs import two_way_rows
    from workflow.scripts.two_way_search import design_records

    # report_md as when run as a script: its folder (accuracy_text.py) on the path
    monkeypatch.syspath_prepend(str(Path(__file__).parents[1] / "workflow/scripts"))
    two_way_section = importlib.import_module("workflow.scripts.report_md").two_way_section

    best = search_best(field)
    got = design_records(field, DESIGNS, 3, best, SearchBudget(segment_runs=0),
                         FakeRuns(tmp_path, dies=True), tmp_path, lambda line: None)  # fmt: skip
    wired = got["wired"]
    assert wired["best"] is None and len(wired["runs"]) == 3
    assert all(r["two_way_power_W"] == 0.0 and r["frequency_hz"] is None for r in wired["runs"])
    search = {"condition": "c", "runs": [best.row()], "best": best.row(), "stopped": "done",
              "run_seconds": 60.0, "model": None,
              "one_way_optimum": {"x1_m": 0.4, "x2_m": 0.65, "R_Ohm": 1.0, "one_way_W": 1.0},
              "wired": wired}  # fmt: skip
    found = tmp_path / "study/c/two_way_search"
    found.mkdir(parents=True)
    (found / "search.json").write_text(json.dumps(search))
    text = "\n".join(two_way_section(tmp_path / "study", ["c"]))
    line = next(ln for ln in text.splitlines() if "single-load wiring" in ln)
    assert "series" in line and "the flutter died at every load tried" in line
    assert "wired, two-way" not in [r["design"] for r in two_way_rows(search)]
    # a wired design that harvests: its row in the design table, beside the segments'
    alive = design_records(field, DESIGNS, 3, best, SearchBudget(segment_runs=0),
                           FakeRuns(tmp_path / "a"), tmp_path / "a", lambda line: None)  # fmt: skip
    rows = two_way_rows({**search, **alive})
    row = next(r for r in rows if r["design"] == "wired, two-way")
    assert (row["wiring"], row["segments"], row["polarity"]) == ("series", 3, [-1, 1, -1])
    assert row["power_W"] == alive["wired"]["best"]["two_way_power_W"]
    assert row["R_Ohm"] == alive["wired"]["best"]["R_Ohm"]


def test_wired_runs_0_runs_nothing(field, tmp_path):
    from acc.two_way_search import SearchBudget
    from workflow.scripts.two_way_search import design_records

    runs = FakeRuns(tmp_path)
    budget = SearchBudget(segment_runs=0, wired_runs=0)
    assert design_records(field, DESIGNS, 3, search_best(field), budget, runs, tmp_path,
                          lambda line: None) == {}  # fmt: skip
    assert runs.calls == []
    # nor without a search run that still flutters to start from
    assert design_records(field, DESIGNS, 3, None, SearchBudget(), runs, tmp_path,
                          lambda line: None) == {}  # fmt: skip
    assert runs.calls == []


def test_a_parallel_wiring_of_touching_segments_is_their_one_range_one_way(field):
    from workflow.scripts.two_way_search import one_way_power

    electrodes = [(X[10], X[20], 500.0, 1), (X[20], X[30], 500.0, 1)]
    assert one_way_power(field, electrodes, "parallel") == pytest.approx(
        float(field.power(X[10], X[30], 500.0)), rel=1e-9
    )


def test_a_wiring_that_is_one_electrode_spends_no_run_and_says_why(field, tmp_path, monkeypatch):
    """Where no split pays one-way the best single-load wiring is one electrode (the
    single range's own design, which the search runs): no run is spent on it, and the
    report says so rather than that its flutter died."""
    from acc.two_way_search import SearchBudget
    from workflow.scripts.designs import two_way_rows
    from workflow.scripts.two_way_search import design_records

    monkeypatch.syspath_prepend(str(Path(__file__).parents[1] / "workflow/scripts"))
    two_way_section = importlib.import_module("workflow.scripts.report_md").two_way_section
    one = {**DESIGNS[1], "segments": 1, "x1_m": [0.4], "x2_m": [0.65], "polarity": [1],
           "gain_over_single_percent": 0.0}  # fmt: skip
    best, runs = search_best(field), FakeRuns(tmp_path)
    got = design_records(field, [DESIGNS[0], one], 3, best, SearchBudget(segment_runs=0),
                         runs, tmp_path, lambda line: None)  # fmt: skip
    assert got["wired"]["one_electrode"] and got["wired"]["runs"] == [] and not runs.calls
    search = {"condition": "c", "runs": [best.row()], "best": best.row(), "stopped": "done",
              "run_seconds": 60.0, "model": None,
              "one_way_optimum": {"x1_m": 0.4, "x2_m": 0.65, "R_Ohm": 1.0, "one_way_W": 1.0},
              "wired": got["wired"]}  # fmt: skip
    assert [r["design"] for r in two_way_rows(search)] == [
        "two-way optimum",
        "power optimum, two-way",
    ]
    found = tmp_path / "study/c/two_way_search"
    found.mkdir(parents=True)
    (found / "search.json").write_text(json.dumps(search))
    text = "\n".join(two_way_section(tmp_path / "study", ["c"]))
    line = next(ln for ln in text.splitlines() if "single-load wiring" in ln)
    assert "is one electrode ([0.400, 0.650])" in line and "died" not in line
