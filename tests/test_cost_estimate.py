"""The cost estimate (workflow.cost_estimate): its schedule on a known graph, a coupled
job's seconds from the record, the level's factor from the accuracy study's record, and
the default study's estimate end to end (a Snakemake dry run)."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_the_cost_estimate_schedules_a_known_graph():
    """Two chains a -> b (3 s + 1 s) and c -> d (1 s + 1 s), and e (2 s) after b and d:
    the critical path is 6 s; on one slot everything runs in turn (8 s); on two slots
    the longest path first gives 6 s. With a 10 s wait after each job, on one slot: a
    (0-3), c (3-4), b (13-14), d (14-15), e (25-27)."""
    from workflow.cost_estimate import schedule

    costs = {0: 3.0, 1: 1.0, 2: 1.0, 3: 1.0, 4: 2.0}
    edges = [(0, 1), (2, 3), (1, 4), (3, 4)]
    assert schedule(costs, edges, 1) == (6.0, 8.0)
    assert schedule(costs, edges, 2) == (6.0, 6.0)
    assert schedule(costs, edges, 8) == (6.0, 6.0)
    # 10 s from a job's end to its successors' start: two waits on every path
    assert schedule(costs, edges, 2, latency=10.0) == (26.0, 26.0)
    assert schedule(costs, edges, 1, latency=10.0) == (26.0, 27.0)


def test_a_coupled_job_costs_its_steps_at_its_conditions_seconds_a_step():
    """A condition the record warm-started (100 steps in 50 s: 0.5 s a step), run from
    rest: the record's starts from rest at the same step take 300 and 500 steps (the one
    at another step does not count), so 400 steps at 0.5 s."""
    from workflow.cost_estimate import coupled_seconds

    def run(cond, start, seconds, steps, dt=4e-4):
        return {"rule": "fsi", "condition": cond, "start": start, "seconds": seconds,
                "steps": steps, "dt_s": dt}  # fmt: skip

    runs = [run("a", "warm", 50.0, 100), run("b", "rest", 90.0, 300),
            run("c", "rest", 200.0, 500), run("d", "rest", 10.0, 5000, dt=6.25e-4)]  # fmt: skip
    assert coupled_seconds("fsi", "a", "rest", runs) == 200.0
    assert coupled_seconds("fsi", "a", "warm", runs) == 50.0
    assert coupled_seconds("fsi", "b", "rest", runs) == 90.0
    assert coupled_seconds("fsi", "z", "rest", runs) is None  # not in the record
    assert coupled_seconds("warm_range", "a", "warm", runs) is None


def test_a_search_run_costs_the_seconds_a_run_of_the_records_search_jobs():
    """The record's search job of condition a spent 1600 s on 8 runs (200 s a run), b's
    900 s on 3: a's own figure for a, the median of both for a condition without one;
    without any search job, a range job's warm start of the condition (or the rule's
    median)."""
    from workflow.cost_estimate import search_run_seconds

    runs = [{"rule": "two_way_search", "condition": "a", "seconds": 1600.0, "runs": 8},
            {"rule": "two_way_search", "condition": "b", "seconds": 900.0, "runs": 3},
            {"rule": "warm_range", "condition": "a", "start": "warm", "seconds": 50.0,
             "steps": 100, "dt_s": 4e-4}]  # fmt: skip
    assert search_run_seconds("a", runs, {}) == 200.0
    assert search_run_seconds("z", runs, {}) == pytest.approx(250.0)
    assert search_run_seconds("a", runs[2:], {}) == 50.0
    assert search_run_seconds("z", runs[2:], {"warm_range": 70.0}) == 70.0


def test_a_level_costs_its_core_seconds_a_period_from_the_record_given(tmp_path):
    """The medium level at 60 core-s a period against the coarse level's 20, measured at
    2e-4 s and run at 4e-4 s: 3 x 0.5 = 1.5 times the coarse job; a record without the
    level says so, by the file's name."""
    from workflow.cost_estimate import level_factor

    runs = tmp_path / "my_accuracy_runs.json"
    runs.write_text(json.dumps({"rows": [
        {"condition": "f_coarse", "core_s_per_period": 20.0, "dt_s": 4e-4},
        {"condition": "f_medium", "core_s_per_period": 60.0, "dt_s": 2e-4},
    ]}))  # fmt: skip
    config = {"accuracy": "medium", "accuracy_levels": {"medium": {"fluid.dt": 4e-4}}}
    factor, how = level_factor(config, runs)
    assert factor == pytest.approx(1.5) and "60 against 20 core-s a period" in how
    config = {"accuracy": "fine", "accuracy_levels": {"fine": {}}}
    with pytest.raises(SystemExit, match="my_accuracy_runs.json has no core-s per period"):
        level_factor(config, runs)


def test_the_cost_estimate_of_the_default_study_counts_its_jobs():
    run = subprocess.run([sys.executable, "-m", "workflow.cost_estimate", "--nodes", "1",
                          "--cores", "2"], cwd=ROOT, capture_output=True, text=True,
                         timeout=300)  # fmt: skip
    assert run.returncode == 0, run.stderr[-2000:]
    assert "fsi               12 jobs" in run.stdout, run.stdout
    assert "core-hours:" in run.stdout and "critical path:" in run.stdout


def test_the_measured_inputs_are_options_with_their_defaults_said():
    run = subprocess.run([sys.executable, "-m", "workflow.cost_estimate", "--help"], cwd=ROOT,
                         capture_output=True, text=True, timeout=120)  # fmt: skip
    assert run.returncode == 0, run.stderr[-2000:]
    said = " ".join(run.stdout.split())  # argparse wraps the help
    assert "--resources" in said and "benchmarks/measured/rule_resources.json" in said
    assert "--accuracy-runs" in said and "benchmarks/measured/accuracy_runs.json" in said
    missing = subprocess.run([sys.executable, "-m", "workflow.cost_estimate",
                              "--accuracy-runs", "nowhere.json"], cwd=ROOT,
                             capture_output=True, text=True, timeout=120)  # fmt: skip
    assert missing.returncode == 2 and "--accuracy-runs: nowhere.json: no such file" in (
        missing.stderr
    )
