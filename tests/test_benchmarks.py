"""Each benchmark script imports the package as a user would and answers --help; the
cost estimate's schedule on a known graph."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCRIPTS = sorted(p for p in (ROOT / "benchmarks").glob("*.py")
                 if "__main__" in p.read_text())  # fmt: skip


@pytest.mark.parametrize("script", SCRIPTS, ids=[p.stem for p in SCRIPTS])
def test_benchmark_script_answers_help(script):
    run = subprocess.run([sys.executable, str(script), "--help"], cwd=ROOT,
                         capture_output=True, text=True, timeout=120)  # fmt: skip
    assert run.returncode == 0, run.stderr[-2000:]
    assert "usage:" in run.stdout


def test_the_cost_estimate_schedules_a_known_graph():
    """Two chains a -> b (3 s + 1 s) and c -> d (1 s + 1 s), and e (2 s) after b and d:
    the critical path is 6 s; on one slot everything runs in turn (8 s); on two slots
    the longest path first gives 6 s."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from estimate_cost import schedule

    costs = {0: 3.0, 1: 1.0, 2: 1.0, 3: 1.0, 4: 2.0}
    edges = [(0, 1), (2, 3), (1, 4), (3, 4)]
    assert schedule(costs, edges, 1) == (6.0, 8.0)
    assert schedule(costs, edges, 2) == (6.0, 6.0)
    assert schedule(costs, edges, 8) == (6.0, 6.0)


def test_the_cost_estimate_of_the_default_study_counts_its_jobs():
    run = subprocess.run([sys.executable, "benchmarks/estimate_cost.py", "--nodes", "1",
                          "--cores", "2"], cwd=ROOT, capture_output=True, text=True,
                         timeout=300)  # fmt: skip
    assert run.returncode == 0, run.stderr[-2000:]
    assert "fsi               12 jobs" in run.stdout, run.stdout
    assert "core-hours:" in run.stdout and "critical path:" in run.stdout
