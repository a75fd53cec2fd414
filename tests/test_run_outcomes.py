"""The three ends of a coupled run with time.settle, on the smoke scene's tiny case: a
motion that dies away is an answer (no flutter, exit 0), a run its cap ends first names
that cap and keeps its history (exit 3); the progress line and ``status`` say the same."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "config/scenes/smoke_fsi.yaml"


def _fsi(out, *sets):
    args = [sys.executable, "-m", "beam_solver", "fsi", str(SCENE), "--out", str(out),
            "--quiet", "--progress-interval", "1"]  # fmt: skip
    for s in sets:
        args += ["--set", s]
    return subprocess.run(args, cwd=ROOT, capture_output=True, text=True, timeout=600)


def _status(folder):
    run = subprocess.run([sys.executable, "-m", "beam_solver", "status", str(folder)],
                         cwd=ROOT, capture_output=True, text=True, timeout=60)  # fmt: skip
    assert run.returncode == 0, run.stderr
    return run.stdout


@pytest.mark.xdist_group("smoke")
def test_a_motion_that_dies_away_is_no_flutter(smoke_study):
    """No base excitation, a short pulse, a damped flag in a slow flow (the smoke study's
    still condition, run by ``python -m beam_solver fsi``): the run ends once the decay
    is clear, well before its cap, and says so."""
    work, _ = smoke_study
    log = (work / "logs/smoke/still/fsi.log").read_text()
    assert "no flutter at this condition" in log
    assert "ended: no flutter" in log
    summary = json.loads((work / "results/smoke/still/fsi/summary.json").read_text())
    assert summary["stopped"] == "no flutter"
    assert summary["end_time"] < 3.0  # ended on the decay, not at time.end (4 s)
    assert summary["outcome"]["kind"] == "decaying"
    status = _status(work / "results/smoke").splitlines()
    assert next(ln for ln in status if ln.startswith("still")).split()[1:3] == ["no", "flutter"]


@pytest.mark.openfoam
@pytest.mark.skipif(shutil.which("pimpleFoam") is None, reason="pimpleFoam not on PATH")
def test_a_run_its_span_ends_names_the_span_and_keeps_its_history(tmp_path):
    run = _fsi(tmp_path / "cap", "time.span=0.8")
    assert run.returncode == 3, run.stderr
    assert "when time.span = 0.8 s ended the run" in run.stderr
    assert "raise time.span" in run.stderr and "time.end" not in run.stderr
    record = json.loads((tmp_path / "cap/unsettled.json").read_text())
    assert record["cap"] == "time.span"
    assert (tmp_path / "cap/unsettled.png").stat().st_size > 1000
    # the progress lines: simulated time against the cap, the motion, steps a second
    lines = [ln for ln in run.stdout.splitlines() if ln.startswith("t = ")]
    assert lines and "(time.span)" in lines[0] and "steps/s" in lines[0]
    assert "not settled" in _status(tmp_path / "cap")


def test_status_reads_each_runs_state(tmp_path):
    """Folders as a study leaves them: one failed, one waiting, one interrupted."""
    study = tmp_path / "study"
    (study / "a/fsi").mkdir(parents=True)
    (study / "a/fsi/stopped.json").write_text(json.dumps({"cause": "SIGFPE", "remedy": "dt"}))
    (study / "b/fsi").mkdir(parents=True)
    (study / "c/fsi").mkdir(parents=True)
    (study / "c/fsi/progress.json").write_text(json.dumps(
        {"status": "running", "pid": 2**22 + 12345, "t_s": 0.2, "end_s": 0.8,
         "settled_periods": 1, "settle_periods": 4, "tip_amplitude_m": 0.05}))  # fmt: skip
    out = _status(study).splitlines()
    assert out[0].split()[:2] == ["a", "failed"] and "SIGFPE" in out[0]
    assert out[1].split()[:2] == ["b", "waiting"]
    assert out[2].split()[:2] == ["c", "interrupted"] and "t = 0.200/0.8 s" in out[2]
    assert out[-1] == "1 failed, 1 interrupted, 1 waiting"


def test_the_incomplete_report_links_the_history_of_a_run_that_did_not_settle(
    tmp_path, monkeypatch
):
    import importlib.util

    # as when run as a script: its folder (accuracy_text.py) on the path
    monkeypatch.syspath_prepend(str(ROOT / "workflow/scripts"))
    spec = importlib.util.spec_from_file_location(
        "report_md", ROOT / "workflow/scripts/report_md.py"
    )
    report_md = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(report_md)
    run = tmp_path / "results/flag/v8p5/fsi"
    run.mkdir(parents=True)
    (run / "unsettled.json").write_text(json.dumps({
        "reason": "not settled by time.span (1.6 s): growing: amplitude +2.0 % a period",
        "figure": "unsettled.png", "npz": "unsettled.npz"}))  # fmt: skip
    said = report_md.failure(tmp_path / "logs/flag", tmp_path / "results/flag", "v8p5")
    assert "time.span" in said
    assert "(flag/v8p5/fsi/unsettled.png)" in said and "(flag/v8p5/fsi/unsettled.npz)" in said


def test_the_incomplete_report_tables_the_finished_conditions_no_flutter_as_zero(tmp_path):
    """A study whose gather did not run (one condition not settled): the report still
    tables the condition that finished, a flag that does not flutter as zero volts with
    its decay rate, and links the unsettled one's history."""
    study = tmp_path / "results/flag"
    cond = study / "v6"
    (cond / "acc/tip").mkdir(parents=True)
    (cond / "fsi").mkdir()
    (cond / "fsi/summary.json").write_text(
        json.dumps({"stopped": "no flutter", "outcome": {"kind": "decaying", "rate_per_s": -4.54}})
    )
    (cond / "acc/tip/choice_tip.json").write_text(
        json.dumps({"study": "tip", "no_flutter": True, "chosen": None})
    )
    (cond / "acc/tip/ranking_tip.csv").write_text("kind,x1_m,x2_m,peak_voltage_V\n")
    (cond / "designs.json").write_text(json.dumps({"outcome": "no flutter", "designs": []}))
    (study / "v8p5/fsi").mkdir(parents=True)
    (study / "v8p5/fsi/unsettled.json").write_text(json.dumps({
        "reason": "not settled by time.span (1.6 s): growing", "figure": "unsettled.png",
        "npz": "unsettled.npz"}))  # fmt: skip
    run = subprocess.run(
        [sys.executable, str(ROOT / "workflow/scripts/report_md.py"), "--results",
         str(tmp_path / "results"), "--name", "flag", "--studies", "tip", "--conditions",
         "v6", "v8p5", "--kinds", "fsi", "fsi", "--logs", str(tmp_path / "logs"),
         "--incomplete"], capture_output=True, text=True, timeout=120)  # fmt: skip
    assert run.returncode == 0, run.stderr
    text = (tmp_path / "results/report.incomplete.md").read_text()
    assert "1 of 2 conditions complete. Failed or missing: v8p5." in text
    row = next(ln for ln in text.splitlines() if ln.startswith("| v6 | - | 0.000 |"))
    assert "no flutter (decay -4.54 1/s)" in row and "| 0 |" in row
    assert "| v6 | - | no flutter | no flutter | 0 |" in text  # the design table
    assert "(flag/v8p5/fsi/unsettled.png)" in text


def test_the_report_quotes_only_the_accuracy_record_its_config_names(tmp_path):
    """No record named: the study's expected error is unknown (the workflow reads no
    benchmark record of its own accord); a record named: its errors of the study's level."""
    record = tmp_path / "accuracy_layer_runs.json"
    record.write_text(json.dumps([{
        "condition": "f_coarse", "branch": "f", "kind": "level", "level": "coarse",
        "frequency_hz_error_percent": -1.0, "tip_amplitude_m_error_percent": 2.0,
        "voltage_peak_V_error_percent": 3.0}]))  # fmt: skip
    (tmp_path / "accuracy_layer_pareto.png").write_bytes(b"png of this record")
    (tmp_path / "accuracy_pareto.png").write_bytes(b"png of another record")

    def report(*more):
        run = subprocess.run(
            [sys.executable, str(ROOT / "workflow/scripts/report_md.py"), "--results",
             str(tmp_path / "results"), "--name", "flag", "--studies", "tip", "--conditions",
             "v6", "--kinds", "fsi", "--logs", str(tmp_path / "logs"), "--level", "coarse",
             *more], capture_output=True, text=True, timeout=120)  # fmt: skip
        assert run.returncode == 0, run.stderr
        return (tmp_path / "results/report.md").read_text()

    assert "Expected error of this study's level (`coarse`): unknown." in report()
    quoted = report("--accuracy", str(record))
    assert "unknown" not in quoted
    said = "f_coarse: frequency -1.0 %, tip amplitude +2.0 %, full-coverage voltage +3.0 %"
    assert said in quoted
    # the record's own figure, not another record's beside it
    assert "(accuracy_layer_pareto.png)" in quoted
    assert (tmp_path / "results/accuracy_layer_pareto.png").read_bytes() == b"png of this record"


def test_the_summary_tables_put_the_expected_error_of_its_branch_beside_each_voltage(tmp_path):
    """Two conditions, one on each branch: each one-way voltage carries the error of the
    accuracy study's level run nearest in frequency, for its own study; a condition
    that does not flutter carries none."""
    study = tmp_path / "results/flag"
    head = ("condition,frequency_Hz,tip_amplitude_m,acc_x1_m,acc_x2_m,acc_peak_V,best_x1_m,"
            "best_x2_m,best_peak_V,exact_x1_m,exact_x2_m,exact_peak_V,acc_over_best,"
            "acc_optimal_R_Ohm,note\n")  # fmt: skip
    (study).mkdir(parents=True)
    (study / "summary_tip.csv").write_text(
        head + "fast,24.0,0.08,0.53,0.70,91.7,0.53,0.70,91.7,0.53,0.70,91.7,1.0,2e5,\n"
        "slow,14.0,0.11,0.49,0.70,70.6,0.49,0.70,70.6,0.49,0.70,70.6,1.0,2e5,\n"
        "still,,0,,,0,,,0,,,0,,,no flutter (decay -4.54 1/s)\n"
        "beating,23.0,0.10,0.51,0.70,75.8,0.51,0.70,75.8,0.51,0.70,75.8,1.0,,"
        "the optimal load is not resolved\n"
    )
    for c in ("fast", "slow", "still", "beating"):
        (study / c / "acc/tip").mkdir(parents=True)
        (study / c / "acc/tip/choice_tip.json").write_text("{}")
    record = tmp_path / "accuracy_runs.json"
    record.write_text(json.dumps([
        {"condition": "f_coarse", "branch": "f", "kind": "level", "level": "coarse",
         "frequency_hz": 23.1, "tip_acc_V_error_percent": -2.7,
         "length_acc_V_error_percent": -9.0, "voltage_peak_V_error_percent": -4.0},
        {"condition": "s_coarse", "branch": "s", "kind": "level", "level": "coarse",
         "frequency_hz": 14.8, "tip_acc_V_error_percent": -1.6,
         "length_acc_V_error_percent": -9.0, "voltage_peak_V_error_percent": -4.0},
        {"condition": "f_medium", "branch": "f", "kind": "level", "level": "medium",
         "frequency_hz": 23.3, "tip_acc_V_error_percent": -0.5}]))  # fmt: skip
    run = subprocess.run(
        [sys.executable, str(ROOT / "workflow/scripts/report_md.py"), "--results",
         str(tmp_path / "results"), "--name", "flag", "--studies", "tip", "--conditions",
         "fast", "slow", "still", "beating", "--kinds", "fsi", "fsi", "fsi", "fsi", "--logs",
         str(tmp_path / "logs"), "--level", "coarse", "--accuracy", str(record)],
        capture_output=True, text=True, timeout=120)  # fmt: skip
    assert run.returncode == 0, run.stderr
    text = (tmp_path / "results/report.md").read_text()
    rows = {ln.split(" | ")[0][2:]: ln for ln in text.splitlines() if ln.startswith("| ")}
    assert rows["fast"].count("91.7 (-2.7 %)") == 3
    assert rows["slow"].count("70.6 (-1.6 %)") == 3
    assert "%" not in rows["still"]
    # a load left out says why, once, under its table; a still flag's note is its row's
    assert text.count("- beating: no ACC optimal R: the optimal load is not resolved") == 1
    assert "- still:" not in text
    assert "f_coarse at 23.1 Hz (-2.7 %)" in text and "s_coarse at 14.8 Hz (-1.6 %)" in text
    assert "measured by branch" not in text  # no references beside the record: not said
    # the record's references (benchmarks.accuracy writes them beside it): what its errors
    # are measured against, said under every table and in the Accuracy section
    (tmp_path / "accuracy_references.json").write_text(json.dumps({
        "f:tip_acc_V": {"value": 97.4, "order": 1.67, "how": "Richardson"},
        "f:voltage_peak_V": {"value": 27.4, "order": 1.33, "how": "Richardson"},
        "s:tip_acc_V": {"value": 73.3, "run": "s_fine", "how": "finest level run (fine)"},
        "s:frequency_hz": {"value": 14.9, "order": 3.0, "how": "Richardson"}}))  # fmt: skip
    run = subprocess.run(run.args, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    text = (tmp_path / "results/report.md").read_text()
    said = ("The voltages' errors are measured by branch (f: against a Richardson value "
            "(observed order 1.33-1.67); s: against the finest level run (fine)). A finest "
            "level is itself not converged")  # fmt: skip
    assert text.count(said) == 2  # under the table and in the Accuracy section


@pytest.mark.parametrize(
    "span, stopped, named",
    [(None, "time.end", "time.end = 10 s"), (1.6, "time.span", "time.span = 1.6 s")],
)
def test_the_message_names_the_cap_that_ended_the_run(span, stopped, named):
    from types import SimpleNamespace

    from beam_solver.cli import _unsettled_message

    scene = SimpleNamespace(time=SimpleNamespace(span=span, end=10.0))
    summary = {"stopped": stopped, "end_time": 1.6,
               "outcome": {"kind": "growing", "reason": "growing: +2.0 % a period"}}  # fmt: skip
    message, code = _unsettled_message(summary, scene)
    assert named in message and f"raise {stopped}" in message and code == 3
    decaying = {
        **summary,
        "outcome": {"kind": "decaying", "reason": "decaying", "rate_per_s": -3.0},
    }
    message, code = _unsettled_message(decaying, scene)
    assert message.startswith("no flutter") and code == 0
