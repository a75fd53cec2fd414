"""The smoke workflow end to end: scene check, beam run, ACC ranking, report."""

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _snakemake(*args, cwd):
    cmd = [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), *args]
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)


def test_smoke_workflow_runs_and_ranks(tmp_path):
    proc = _snakemake("--configfile", str(ROOT / "config/smoke.yaml"), "--cores", "2", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr[-3000:]
    report = (tmp_path / "results/report.md").read_text()
    assert "Study `tip`" in report and "Study `length`" in report
    choice = json.loads((tmp_path / "results/smoke/acc/tip/choice_tip.json").read_text())
    x1, x2 = choice["chosen"]["x1_m"], choice["chosen"]["x2_m"]
    assert 0.12 <= x1 < x2 <= 0.7 + 1e-12
    # a second run has nothing to do
    again = _snakemake("--configfile", str(ROOT / "config/smoke.yaml"), "-n", cwd=tmp_path)
    assert "Nothing to be done" in again.stdout + again.stderr


def test_bad_workflow_config_is_refused(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("scenes: {smoke: config/scenes/smoke.yaml}\nstudies: [tipp]\n")
    proc = _snakemake("--configfile", str(bad), "-n", cwd=tmp_path)
    assert proc.returncode != 0
    assert "tipp" in proc.stdout + proc.stderr
