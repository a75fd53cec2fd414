"""The workflow: job counts of every config (dry runs), the smoke study end to end with a
coupled fluid job, a rerun of one changed condition only, refused configurations, the
SLURM profile, and a killed study resumed from its checkpoints (slow)."""

import base64
import csv
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
needs_openfoam = pytest.mark.skipif(shutil.which("pimpleFoam") is None, reason="no pimpleFoam")


def _snakemake(*args, cwd, **kw):
    cmd = [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), *args]
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, **kw)


def _job_counts(output: str) -> dict[str, int]:
    """The 'Job stats' table of a dry run."""
    table = output[output.index("Job stats:") :].split("\n\n")[0]
    return {m[1]: int(m[2]) for m in re.finditer(r"^(\w+)\s+(\d+)$", table, re.M)}


# the graph of each config; two_way_ranges/warm_range counts follow the scene's circuit
EXPECTED = {
    # 12 conditions x 2 studies one-way; one condition confirmed: ACC + best range per study
    "config.yaml": {"check_scene": 12, "fsi": 12, "acc_rank": 24, "warm_range": 4,
                    "two_way_ranges": 2, "gather": 2, "figures": 12, "report": 1,
                    "two_way_search": 2, "two_way_robust": 2},
    # every range two-way: (19 coverages + ACC + best) + (20 centres + ACC + best) each
    "paper.yaml": {"check_scene": 12, "fsi": 12, "acc_rank": 24, "warm_range": 12 * 43,
                   "two_way_ranges": 24, "gather": 2, "two_way_search": 12,
                   "two_way_robust": 12},
    # base excitation, no fluid: no fsi job, no mesh, no range runs
    "structure.yaml": {"check_scene": 1, "beam": 1, "acc_rank": 3, "gather": 3},
    "smoke.yaml": {"check_scene": 1, "fsi": 1, "acc_rank": 1, "warm_range": 2,
                   "two_way_ranges": 1, "gather": 1},
}  # fmt: skip


@pytest.fixture(scope="module")
def default_plan(tmp_path_factory):
    """The default study's dry run (its job counts and priorities), planned once."""
    proc = _snakemake(
        "-n", "--configfile", str(ROOT / "config/config.yaml"),
        cwd=tmp_path_factory.mktemp("plan"),
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    return proc.stdout + proc.stderr


@pytest.mark.xdist_group("default_plan")
@pytest.mark.parametrize(
    "name",
    # the paper study's 516 range jobs take 20 s to plan: slow (its config is the default
    # study's with every range two-way, tested in-process below)
    [pytest.param(n, marks=pytest.mark.slow) if n == "paper.yaml" else n for n in sorted(EXPECTED)],
)
def test_dry_run_job_counts(name, default_plan, tmp_path):
    if name == "config.yaml":
        out = default_plan
    else:
        proc = _snakemake("-n", "--configfile", str(ROOT / "config" / name), cwd=tmp_path)
        assert proc.returncode == 0, proc.stderr[-3000:]
        out = proc.stdout + proc.stderr
    counts = _job_counts(out)
    for rule, n in EXPECTED[name].items():
        assert counts.get(rule, 0) == n, (rule, counts)
    if name == "structure.yaml":
        assert "fsi" not in counts and "warm_range" not in counts


def test_the_paper_study_is_the_default_study_with_every_range_two_way():
    """Its levels, steps, warm starts and scene settings are the default study's: so its
    jobs cost what the default study's measured jobs cost (workflow/cost_estimate.py),
    and the accuracy study's error bands hold for it."""
    from peh_scene.study_config import load_study_config

    default = load_study_config(ROOT / "config/config.yaml", ROOT)
    paper = load_study_config(ROOT / "config/paper.yaml", ROOT)
    assert "extends" not in paper and paper["conditions"] == default["conditions"]
    assert paper["set"].pop("circuit.coupling") == "two_way"
    assert default["set"].pop("circuit.coupling") == "one_way"
    assert paper.pop("confirm") == [] and default.pop("confirm")
    assert (paper.pop("name"), default.pop("name")) == ("paper", "flag")
    searched = paper.pop("two_way_search")
    assert sorted(searched.pop("conditions")) == sorted(paper["conditions"])
    # the wired design's runs only in the paper study (off the default's critical path)
    assert (searched.pop("wired_runs"), default["two_way_search"].pop("wired_runs")) == (3, 0)
    assert default.pop("two_way_search") == {"conditions": ["v15p0_r20p0", "v12p1_r18p7"],
                                             **searched}  # fmt: skip
    assert paper == default


def _priorities(output: str, rule: str) -> dict[str, float]:
    """Each job of ``rule`` in a dry run: its condition and priority."""
    jobs = re.findall(
        rf"^rule {rule}:\n(?:    .*\n)*?    wildcards: condition=(\w+).*\n    priority: (\S+)",
        output,
        re.M,
    )
    return {c: float(p) for c, p in jobs}


@pytest.mark.xdist_group("default_plan")
def test_long_chains_of_coupled_runs_start_first(default_plan):
    """The default study's runs from rest that others warm-start from go before every warm
    start (Snakemake would otherwise prefer the warm starts, the jobs with more input),
    and a confirmed condition's ranking and range runs follow its run at once."""
    out = default_plan
    fsi = _priorities(out, "fsi")
    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    warm = cfg["warm_start_from"]
    assert len(fsi) == 12
    sources = {src for src in warm.values() if src not in warm}
    assert min(fsi[c] for c in sources) > max(fsi[c] for c in warm)
    for c, src in warm.items():  # a chain is longer than any of its parts
        assert fsi[src] > fsi[c]
    scenes = _priorities(out, "check_scene")  # every scene checked before any run starts
    assert len(scenes) == 12 and min(scenes.values()) > max(fsi.values())
    confirmed = _priorities(out, "warm_range")
    assert set(confirmed) == set(cfg["confirm"]) and min(confirmed.values()) > 0


def test_one_way_scene_runs_no_range_jobs(tmp_path):
    """The same study with nothing to confirm: one-way ranges are circuit solves only."""
    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    cfg["confirm"] = []
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(cfg))
    proc = _snakemake("-n", "--configfile", str(path), cwd=tmp_path)
    counts = _job_counts(proc.stdout + proc.stderr)
    assert "warm_range" not in counts and counts["fsi"] == 12


def test_a_condition_warm_starts_from_its_neighbour(tmp_path):
    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    cfg["scene"] = str(ROOT / cfg["scene"])
    cfg["warm_start_from"] = {"v16p3_r19p0": "v16p8_r17p8"}
    path = tmp_path / "w.yaml"
    path.write_text(yaml.safe_dump(cfg))
    target = "results/flag/v16p3_r19p0/fsi/summary.json"
    proc = _snakemake(target, "-n", "-p", "--configfile", str(path), cwd=tmp_path)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-3000:]
    assert _job_counts(out)["fsi"] == 2  # the source runs first
    assert "--warm-start results/flag/v16p8_r17p8/fsi" in out


@pytest.mark.parametrize("level", ["coarse", "medium"])
def test_slow_conditions_step_at_the_scaled_dt_of_each_level(level):
    """A condition under time_step_scale runs at its level's fluid.dt times the factor, so
    that every accuracy level keeps its steps a period there too; the others at the
    level's dt (the overrides the workflow hands to each run, in-process)."""
    from peh_scene.study_config import condition_overrides, load_study_config

    cfg = load_study_config(ROOT / "config/config.yaml", ROOT)
    cfg["accuracy"] = level
    base = ROOT / cfg["scene"]
    level_dt = cfg["accuracy_levels"][level]["fluid.dt"]
    scaled = "v10p3_r17p5"
    assert cfg["time_step_scale"][scaled] > 1 and "v16p8_r17p8" not in cfg["time_step_scale"]
    for condition, factor in ((scaled, cfg["time_step_scale"][scaled]), ("v16p8_r17p8", 1)):
        sets = dict(o.split("=", 1) for o in condition_overrides(cfg, condition, base))
        assert float(sets["fluid.dt"]) == pytest.approx(level_dt * factor, rel=1e-12)


def test_each_run_ends_only_once_its_studies_ranges_have_settled():
    """The workflow hands each coupled run the study's electrode studies, so that the run
    ends on the limit cycle its rankings will test (time.settle.studies)."""
    from peh_scene.study_config import condition_overrides, condition_scene, load_study_config

    cfg = load_study_config(ROOT / "config/config.yaml", ROOT)
    cfg["electrode_length"] = 0.12
    base = ROOT / cfg["scene"]
    settle = condition_scene(base, condition_overrides(cfg, "v16p8_r17p8", base), "c").time.settle
    assert settle.studies == cfg["studies"] == ["tip", "length"]
    assert settle.electrode_length == 0.12


def test_slurm_profile_dry_run(tmp_path):
    pytest.importorskip("snakemake_executor_plugin_slurm")
    proc = _snakemake(
        "-n", "--profile", str(ROOT / "workflow/profiles/slurm"), "--configfile",
        str(ROOT / "config/config.yaml"), cwd=tmp_path,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert _job_counts(proc.stdout + proc.stderr)["fsi"] == 12


@pytest.mark.parametrize(
    "change, named",
    [
        ({"studies": ["tipp"]}, "tipp"),
        ({"condtions": {}}, "condtions"),
        ({"accuracy": "ultra"}, "ultra"),
        ({"conditions": {"a": {"fluid.inlet_velocty": 3.0}}, "confirm": []}, "inlet_velocty"),
        ({"conditions": {"a": {"fluid.inlet_velocity": -3.0}}, "confirm": []}, "inlet_velocity"),
        ({"confirm": ["nowhere"]}, "nowhere"),
        ({"time_step_scale": {"nowhere": 1.5}}, "nowhere"),
        ({"time_step_scale": {"slow": -1.0}}, "time_step_scale"),
        ({"designs": {"proove": True}}, "proove"),
        ({"designs": {"prove": True, "prove_rtol": 0.5}}, "prove_rtol"),
        ({"warm_start_from": {"slow": "v99"}}, "warm_start_from"),
        ({"levels": {"slow": "ultra"}}, "ultra"),
        ({"two_way_search": {"conditions": ["nowhere"]}}, "nowhere"),
        ({"two_way_search": {"runs": 0}}, "runs"),
        ({"two_way_search": {"wired_runs": -1}}, "wired_runs"),
        ({"two_way_search": {"stepz": [0.01]}}, "stepz"),
    ],
)
def test_bad_workflow_config_is_refused_naming_the_field(change, named):
    """In-process, as the workflow reads a config: extended, checked against the schema,
    its names resolved, each condition's scene built."""
    from snakemake.utils import validate

    from peh_scene.study_config import (
        check_references,
        condition_overrides,
        condition_scene,
        extend_config,
    )

    cfg = yaml.safe_load((ROOT / "config/smoke.yaml").read_text())
    cfg.update(change)
    with pytest.raises(Exception) as refused:
        whole = extend_config(cfg, ROOT)
        validate(whole, str(ROOT / "workflow/schemas/config.schema.yaml"))
        check_references(whole)
        base = ROOT / whole["scene"]
        for c in whole["conditions"]:
            condition_scene(base, condition_overrides(whole, c, base), c)
    assert named in str(refused.value)


def test_the_workflow_refuses_a_bad_config_before_it_runs(tmp_path):
    """One refusal through Snakemake itself: the same checks run when the workflow loads."""
    cfg = yaml.safe_load((ROOT / "config/smoke.yaml").read_text())
    cfg["scene"] = str(ROOT / cfg["scene"])
    cfg["conditions"] = {"a": {"fluid.inlet_velocty": 3.0}}
    cfg["confirm"] = []
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(cfg))
    proc = _snakemake("-n", "--configfile", str(bad), cwd=tmp_path)
    assert proc.returncode != 0
    assert "inlet_velocty" in proc.stdout + proc.stderr
    assert not (tmp_path / "results").exists()


#: two structure-only conditions, keys in a chosen order (the order test writes them back)
_TWO = {
    "results": "results", "name": "two", "scene": str(ROOT / "config/scenes/smoke.yaml"),
    "accuracy": "default", "accuracy_levels": {"default": {}, "same": {"output.every": 1}},
    "set": {"output.every": 1, "static.steps": 20},
    "conditions": {"a": {}, "b": {"loads.base_acceleration.amplitude": 2.0,
                                  "output.every": 1}},
    "levels": {"b": "same"},
    "studies": ["tip"],
}  # fmt: skip


#: what the planning tests ask for: each condition's ranking (its scene, its run), not the
#: tables and report over both (the smoke study runs those)
_TWO_TARGETS = [f"results/two/{c}/acc/tip/choice_tip.json" for c in ("a", "b")]


@pytest.fixture(scope="module")
def two_study(tmp_path_factory):
    """The two-condition structure-only study's rankings, run once for the tests that
    plan on it."""
    work = tmp_path_factory.mktemp("two")
    path = work / "two.yaml"
    path.write_text(yaml.safe_dump(_TWO, sort_keys=False))
    run = _snakemake(*_TWO_TARGETS, "--configfile", str(path), "--cores", "2", cwd=work)
    assert run.returncode == 0, run.stderr[-3000:]
    return work, path


@pytest.mark.xdist_group("two")
def test_changing_one_condition_reruns_only_it(two_study):
    """Changing one condition's values makes a dry run of both rankings schedule that
    condition's jobs again, nothing of the other."""
    work, _ = two_study
    cfg = json.loads(json.dumps(_TWO))
    cfg["conditions"]["b"]["loads.base_acceleration.amplitude"] = 3.0
    path = work / "changed.yaml"
    path.write_text(yaml.safe_dump(cfg))
    dry = _snakemake(*_TWO_TARGETS, "-n", "--configfile", str(path), cwd=work)
    out = dry.stdout + dry.stderr
    counts = _job_counts(out)
    assert counts["check_scene"] == 1 and counts["beam"] == 1 and counts["acc_rank"] == 1
    assert "results/two/b/scene.json" in out and "results/two/a/scene.json" not in out


@pytest.mark.xdist_group("two")
def test_the_same_config_with_its_keys_in_another_order_plans_nothing(two_study):
    """A config written back with its keys sorted or reversed is the same study: each
    condition's overrides become one mapping in a fixed order before they are params."""
    work, _ = two_study

    def reversed_keys(d):
        return {k: reversed_keys(v) if isinstance(v, dict) else v for k, v in reversed(d.items())}

    for name, text in (
        ("same.yaml", yaml.safe_dump(_TWO, sort_keys=False)),
        ("sorted.yaml", yaml.safe_dump(_TWO, sort_keys=True)),
        ("reversed.yaml", yaml.safe_dump(reversed_keys(_TWO), sort_keys=False)),
    ):
        path = work / name
        path.write_text(text)
        again = _snakemake(*_TWO_TARGETS, "-n", "--configfile", str(path), cwd=work)
        assert "Nothing to be done" in again.stdout + again.stderr, (name, again.stdout[-2000:])


@pytest.mark.xdist_group("smoke")
def test_a_condition_that_does_not_flutter_is_an_answer_in_the_report(smoke_study):
    """The run ends on the decay, the ranking chooses no range, the confirmed ranges run
    nothing, and the report's table says 0 V with the decay, not a failure."""
    work, _ = smoke_study
    choice = json.loads((work / "results/smoke/still/acc/tip/choice_tip.json").read_text())
    assert choice["no_flutter"] and choice["chosen"] is None
    assert not (work / "results/smoke/still/ranges/tip/acc/fluid").exists()
    report = (work / "results/report.md").read_text()
    row = next(ln for ln in report.splitlines() if ln.startswith("| still"))
    assert "no flutter" in row, row


@pytest.mark.xdist_group("smoke")
def test_smoke_study_runs_end_to_end_with_a_coupled_fluid_job(smoke_study):
    work, _ = smoke_study
    cond = work / "results/smoke/slow"
    fsi = json.loads((cond / "fsi/summary.json").read_text())
    assert fsi["stopped"] == "limit cycle" and fsi["lco"]["reached"]
    # the base excitation's frequency, 4 Hz, is what the coupled run settles on
    assert fsi["lco"]["frequency_hz"] == pytest.approx(4.0, rel=0.01)
    choice = json.loads((cond / "acc/tip/choice_tip.json").read_text())
    assert 0.12 <= choice["chosen"]["x1_m"] < choice["chosen"]["x2_m"] <= 0.7 + 1e-12
    two_way = (cond / "acc/tip/two_way_tip.csv").read_text().splitlines()
    assert two_way[0].startswith("range,") and len(two_way) == 3  # acc and best
    for name in ("acc", "best"):
        run = json.loads((cond / f"ranges/tip/{name}/summary.json").read_text())
        assert run["warm_start"]["time"] == pytest.approx(fsi["end_time"])
    # one coupled run when the ACC choice is the best one-way range, two otherwise
    acc, best = choice["chosen"], choice["best_by_voltage"]
    same = (acc["x1_m"], acc["x2_m"]) == (best["x1_m"], best["x2_m"])
    best_run = json.loads((cond / "ranges/tip/best/summary.json").read_text())
    assert ((best_run.get("range") or {}).get("same_run_as") == "acc") == same
    assert best_run["electrode"] == pytest.approx([best["x1_m"], best["x2_m"]])
    assert (cond / "ranges/tip/best/fluid").exists() != same
    report = (work / "results/report.md").read_text()
    assert "| slow |" in report and "```json" not in report
    for png in re.findall(r"!\[[^]]*\]\(([^)]+)\)", report):
        assert (work / "results" / png).stat().st_size > 1000, png


@pytest.mark.xdist_group("smoke")
def test_a_finished_study_has_nothing_to_be_done(smoke_study):
    work, path = smoke_study
    again = _snakemake("-n", "--configfile", str(path), cwd=work)
    assert "Nothing to be done" in again.stdout + again.stderr


@pytest.mark.xdist_group("smoke")
def test_snakemakes_html_report_renders_in_a_browser(smoke_study):
    work, path = smoke_study
    _check_html_report(work, path)


def _check_html_report(tmp_path, config):
    """Snakemake's own report: built, every figure embedded, and its page renders in a
    real browser (headless Chromium, when installed) with the result categories."""
    html = tmp_path / "results/report.html"
    proc = _snakemake("--configfile", str(config), "--report", str(html), cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr[-3000:]
    text = html.read_text()
    for png in (tmp_path / "results/smoke").rglob("*.png"):
        assert base64.b64encode(png.read_bytes())[:400].decode() in text, png
    browser = shutil.which("chromium")
    if browser is None:
        return
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             f"--user-data-dir={tmp_path / 'chromium'}", "--virtual-time-budget=10000"]  # fmt: skip
    dom = subprocess.run(
        [browser, *flags, "--dump-dom", html.as_uri()], capture_output=True, text=True, timeout=120
    ).stdout
    for category in ("Electrode ranking", "Limit cycle", "Summary"):
        assert category in dom, category


def _pimple_foams(under: Path) -> list[int]:
    out = subprocess.run(["pgrep", "-f", "pimpleFoam"], capture_output=True, text=True).stdout
    pids = []
    for pid in out.split():
        try:
            if str(under) in os.readlink(f"/proc/{pid}/cwd"):
                pids.append(int(pid))
        except OSError:
            continue
    return pids


@pytest.mark.slow
@needs_openfoam
def test_killed_study_resumes_from_its_checkpoint(tmp_path):
    """SIGKILL the smoke study's pimpleFoam mid-run, then SIGINT snakemake: nothing is
    left running, the same command resumes the coupled run from its last checkpoint and
    ends on the same limit cycle as an uninterrupted run."""
    cfg = yaml.safe_load((ROOT / "config/smoke.yaml").read_text())
    cfg["scene"] = str(ROOT / cfg["scene"])
    cfg["confirm"] = []
    path = tmp_path / "k.yaml"
    path.write_text(yaml.safe_dump(cfg))
    cmd = [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "--configfile",
           str(path), "--cores", "1"]  # fmt: skip
    proc = subprocess.Popen(cmd, cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    ck = tmp_path / "results/smoke/slow/fsi/checkpoints"
    deadline = time.time() + 300
    while time.time() < deadline and not any(
        float(p.stem) >= 0.5 for p in (ck.glob("*.npz") if ck.is_dir() else [])
    ):
        time.sleep(0.5)
    for pid in _pimple_foams(tmp_path):
        os.kill(pid, signal.SIGKILL)
    time.sleep(2)
    proc.send_signal(signal.SIGINT)
    proc.wait(timeout=60)
    time.sleep(2)
    assert not _pimple_foams(tmp_path)
    rerun = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True)
    assert rerun.returncode == 0, rerun.stderr[-3000:]
    resumed = json.loads((tmp_path / "results/smoke/slow/fsi/summary.json").read_text())
    assert resumed["resumed_from"] is not None and resumed["resumed_from"] >= 0.5
    clean = tmp_path / "clean"
    scene = tmp_path / "results/smoke/slow/scene.json"
    subprocess.run(
        [sys.executable, "-m", "beam_solver", "fsi", str(scene), "--out", str(clean), "--quiet"],
        check=True,
        capture_output=True,
    )
    whole = json.loads((clean / "summary.json").read_text())
    assert resumed["end_time"] == pytest.approx(whole["end_time"])
    # not bit for bit: the resumed fluid starts from its written fields, and on the
    # near-wall layer's mesh the limit cycle moved by 1.7e-6 (tip amplitude; 1e-6 held on
    # the graded mesh)
    for key in ("tip_amplitude_m", "voltage_peak_V", "frequency_hz"):
        assert resumed["lco"][key] == pytest.approx(whole["lco"][key], rel=1e-5)


@pytest.mark.parametrize("name", ["config.yaml"])
def test_snakemake_lint_is_clean(name, tmp_path):
    proc = _snakemake("--lint", "--configfile", str(ROOT / "config" / name), cwd=tmp_path)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0 and "Congratulations" in out, out[-3000:]


@pytest.mark.slow
@needs_openfoam
def test_the_reduced_accuracy_study_runs_and_gives_the_coarse_levels_error(tmp_path):
    """config/accuracy_smoke.yaml (two levels of one condition) through the workflow, then
    benchmarks/accuracy.py: each level's figures, the coarse level's error against the
    medium one, the Pareto figure; the report is the config's own."""
    cfg = ROOT / "config/accuracy_smoke.yaml"
    run = _snakemake("--configfile", str(cfg), "--cores", "2", cwd=tmp_path)
    assert run.returncode == 0, run.stderr[-3000:]
    assert (tmp_path / "results/accuracy_smoke_report.md").exists()
    assert not (tmp_path / "results/report.md").exists()
    out = tmp_path / "acc"
    table = subprocess.run(
        [sys.executable, "-m", "benchmarks.accuracy",
         str(tmp_path / "results/accuracy_smoke"), "--out", str(out)],
        cwd=ROOT, capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert table.returncode == 0, table.stderr[-2000:]
    rows = {r["condition"]: r for r in json.loads((tmp_path / "acc_runs.json").read_text())}
    assert set(rows) == {"s_coarse", "s_medium"}
    assert rows["s_medium"]["cells"] > rows["s_coarse"]["cells"]
    err = rows["s_coarse"]["frequency_hz_error_percent"]
    expected = 100 * (rows["s_coarse"]["frequency_hz"] / rows["s_medium"]["frequency_hz"] - 1)
    assert err == pytest.approx(expected)
    assert "tip_acc_V_error_percent" in rows["s_coarse"]
    assert (tmp_path / "acc_pareto.png").stat().st_size > 10_000


@pytest.mark.slow
@needs_openfoam
def test_the_two_way_search_spends_its_budget_warm_and_reports_every_run(tmp_path):
    """The smoke study with its condition searched two-way on three runs: each run after
    the first starts from an earlier run's limit cycle, the report lists every run beside
    its one-way estimate, the segmented and the wired designs run two-way from the best
    run, and the job run again (as after an interruption) takes the finished runs from
    their folders instead of running them again. About 4 minutes."""
    cfg = yaml.safe_load((ROOT / "config/smoke.yaml").read_text())
    cfg["scene"] = str(ROOT / cfg["scene"])
    cfg["two_way_search"] = {"conditions": ["slow"], "runs": 3, "load_runs": 2,
                             "candidates": 2, "segment_runs": 1, "wired_runs": 1}  # fmt: skip
    path = tmp_path / "smoke.yaml"
    path.write_text(yaml.safe_dump(cfg))
    run = _snakemake("--configfile", str(path), "--cores", "2", cwd=tmp_path)
    assert run.returncode == 0, run.stderr[-3000:]
    found = tmp_path / "results/smoke/slow/two_way_search"
    search = json.loads((found / "search.json").read_text())
    runs = search["runs"]
    assert [r["name"] for r in runs] == ["run00", "run01", "run02"]
    assert [r["stage"] for r in runs] == ["load", "load", "candidate"]
    assert runs[0]["warm_from"] is None and {r["warm_from"] for r in runs[1:]} <= {"run00", "run01"}
    assert search["stopped"] == "runs spent (3) in the range step"  # its first move
    one_way = search["one_way_optimum"]
    assert (runs[0]["x1_m"], runs[0]["x2_m"]) == pytest.approx((one_way["x1_m"], one_way["x2_m"]))
    for r in runs:  # the circuit takes energy out of the base-excited resonance: less
        assert r["steady"] and 0.0 < r["two_way_power_W"] < r["one_way_W"]
    best = search["best"]
    assert best["two_way_power_W"] == max(r["two_way_power_W"] for r in runs)
    assert search["model"]["fitted_on"] == ["run00", "run01"]
    seg = search["segmented"]  # the one-way best 3 segments, from the best run's cycle
    assert [r["name"] for r in seg["runs"]] == ["seg00"] and seg["design"]["segments"] == 3
    assert 0.0 < seg["runs"][0]["two_way_power_W"] < seg["runs"][0]["one_way_W"]
    started = json.loads((found / "seg00/summary.json").read_text())["warm_start"]["source"]
    assert Path(started).name == best["name"]
    wired = search["wired"]  # the one-way best single-load wiring, on its one load
    assert [r["name"] for r in wired["runs"]] == ["wire00"] and wired["design"]["segments"] > 1
    top = wired["runs"][0]
    assert len(top["R_Ohm"]) == 1 and 0.0 < top["two_way_power_W"] < top["one_way_W"]
    circuit = json.loads((found / "wire00/scene.json").read_text())["circuit"]
    assert circuit["wiring"] == wired["design"]["wiring"] and circuit["coupling"] == "two_way"
    assert len(circuit["segments"]) == wired["design"]["segments"] - 1
    started = json.loads((found / "wire00/summary.json").read_text())["warm_start"]["source"]
    assert Path(started).name == best["name"]
    report = (tmp_path / "results/report.md").read_text()
    assert "## Power designs two-way (measured)" in report
    assert sum(ln.startswith("| run0") for ln in report.splitlines()) == 3
    designs = list(csv.DictReader((tmp_path / "results/smoke/designs.csv").open()))
    two = [r for r in designs if r["power"] == "two-way (measured)"]
    assert [r["design"] for r in two] == [
        "two-way optimum", "robust (worst case), two-way", "segmented, two-way",
        "wired, two-way", "power optimum, two-way",
    ]  # fmt: skip
    robust = json.loads((found / "robust.json").read_text())  # from the search's best run
    started = json.loads((found / "robust/summary.json").read_text())["warm_start"]["source"]
    assert Path(started).name == best["name"] and robust["steady"]
    assert robust["loss_percent"] == pytest.approx(
        100 * (1 - robust["power_W"] / best["two_way_power_W"])
    )
    assert float(two[0]["power_W"]) == pytest.approx(best["two_way_power_W"])
    assert all(r["power"] == "one-way (upper estimate)" for r in designs if r not in two)
    # the job again, as after an interruption: its finished runs are in their folders
    again = _snakemake("--configfile", str(path), "--cores", "2", "--forcerun",
                       "two_way_search", cwd=tmp_path)  # fmt: skip
    assert again.returncode == 0, again.stderr[-3000:]
    log = (tmp_path / "logs/smoke/slow/two_way_search.log").read_text()
    assert log.count("ended earlier, read from") == 5 and "beam_solver fsi" not in log
    assert json.loads((found / "search.json").read_text())["runs"] == runs
