# The only place that turns the configuration into scenes, modes and paths.
import functools
import json
import re
from pathlib import Path

from snakemake.utils import validate

from peh_scene.study_config import (
    check_references,
    condition_levels,
    condition_overrides,
    condition_scene,
    extend_config,
    record_level,
)

# a study that extends another (config/paper.yaml): the other's keys under its own; in
# place, so that every reader of the config sees the whole
_whole = extend_config(config, workflow.basedir)
config.clear()
config.update(_whole)
validate(config, Path(workflow.basedir) / "workflow/schemas/config.schema.yaml")

from acc.rank import centre_name, coverage_name  # noqa: E402 (the names acc gives ranges)
from acc.two_way_search import SearchBudget  # noqa: E402

RESULTS = config["results"]
NAME = config["name"]
STUDIES = config["studies"]
# sorted: a config written back with its keys in another order is the same study
CONDITIONS = dict(sorted(config["conditions"].items()))
STUDY_DIR = f"{RESULTS}/{NAME}"
COND_DIR = f"{STUDY_DIR}/{{condition}}"


def _in_workflow(path):
    path = Path(path)
    return str(path if path.is_absolute() else Path(workflow.basedir) / path)


BASE_SCENE = _in_workflow(config["scene"])
LEVELS = condition_levels(config)
check_references(config)


@functools.cache
def overrides(condition):
    """The --set overrides of a condition (peh_scene.study_config.condition_overrides)."""
    return condition_overrides(config, condition, BASE_SCENE)


def set_args(condition):
    return " ".join(f"--set '{o}'" for o in overrides(condition))


SCENES = {c: condition_scene(BASE_SCENE, overrides(c), c) for c in CONDITIONS}


def coupled(condition):
    """The scene has a fluid: its full-coverage run is a coupled one."""
    return SCENES[condition].fluid is not None


def two_way(condition):
    c = SCENES[condition].circuit
    return c is not None and c.coupling == "two_way"


def range_names(condition, study):
    """Electrode ranges run one by one (two-way coupled runs warm-started from the
    condition's limit cycle): every range of a two-way scene, the ACC choice and the best
    one-way range of a confirmed one-way scene, none otherwise."""
    if not coupled(condition):
        return []
    if two_way(condition):
        fixed = {
            "tip": [coverage_name(c) for c in config["coverages"]],
            "length": [centre_name(x) for x in config["x_mid"]],
            "free": [],
        }[study]
        return fixed + ["acc", "best"]
    if condition in config.get("confirm", []):
        return ["acc", "best"]
    return []


def acc_twin(wildcards):
    """For the best range, the ACC range's run when the ranking picked the same range for
    both (that one run confirms both); nothing otherwise, and for every other range."""
    if wildcards.range != "best":
        return []
    ranked = checkpoints.acc_rank.get(condition=wildcards.condition, study=wildcards.study)
    choice = json.loads(Path(ranked.output.choice).read_text())
    acc, best = choice["chosen"], choice["best_by_voltage"]
    if acc is None or best is None:  # no flutter: no range run (warm_range says 0 V)
        return []
    if abs(acc["x1_m"] - best["x1_m"]) > 1e-9 or abs(acc["x2_m"] - best["x2_m"]) > 1e-9:
        return []
    return [f"{STUDY_DIR}/{wildcards.condition}/ranges/{wildcards.study}/acc/summary.json"]


def _span(condition):
    """Simulated seconds a condition's full-coverage run may take (time.span, else end)."""
    t = SCENES[condition].time
    return t.span if t.span is not None else t.end


def run_priority(condition):
    """The scheduler's priority of a condition's coupled runs: a rough length of the
    longest chain of coupled runs that starts with this one (its own run, a warm start
    taking half its span, then the runs that warm-start from it or confirm its ranges).
    Snakemake otherwise prefers the jobs with the largest input, i.e. the warm starts, and
    leaves a long run from rest and its dependants to the end, one core idle (measured in
    the default study: the last run from rest started 46 min in, and its warm start ran
    alone for 9.5 min)."""
    warm_from = config.get("warm_start_from", {})
    own = _span(condition) / (2 if condition in warm_from else 1)
    after = [run_priority(c) for c, src in warm_from.items() if src == condition]
    after += [_ranges_priority(condition, study) for study in STUDIES]
    return round(own + max(after, default=0.0), 6)


def _ranges_priority(condition, study):
    """A study's range runs (warm starts: half the span), 0 when it has none."""
    return _span(condition) / 2 if range_names(condition, study) else 0


#: above every run's priority (run_priority is in simulated seconds: at most a few)
SCENE_PRIORITY = 1000


def fsi_priority(wildcards):
    return run_priority(wildcards.condition)


def range_priority(wildcards):
    """A study's ranking and its range runs, when it has range runs, follow the condition's
    run at once (else they would wait for every other run to start)."""
    return _ranges_priority(wildcards.condition, wildcards.study)


def warm_source(wildcards):
    """The full-coverage summary of the condition this one starts from ([] for none)."""
    src = config.get("warm_start_from", {}).get(wildcards.condition)
    return [f"{STUDY_DIR}/{src}/fsi/summary.json"] if src else []


def warm_start_arg(wildcards, input):
    return f"--warm-start {Path(input.source[0]).parent}" if input.source else ""


#: each condition's full-coverage run folder: fsi/ (coupled) or beam/ (structure only);
#: the one place that decides it (rules and scripts take it from here)
RUN_KIND = {c: "fsi" if coupled(c) else "beam" for c in CONDITIONS}


def record_dir(wildcards):
    """Folder of a condition's full-coverage run."""
    return f"{STUDY_DIR}/{wildcards.condition}/{RUN_KIND[wildcards.condition]}"


def record(wildcards):
    return f"{record_dir(wildcards)}/beam.npz"


def run_summary(wildcards):
    return f"{record_dir(wildcards)}/summary.json"


def range_summaries(wildcards):
    return [
        f"{STUDY_DIR}/{wildcards.condition}/ranges/{wildcards.study}/{r}/summary.json"
        for r in range_names(wildcards.condition, wildcards.study)
    ]


def two_way_tables(wildcards):
    return [
        f"{STUDY_DIR}/{c}/acc/{wildcards.study}/two_way_{wildcards.study}.csv"
        for c in CONDITIONS
        if range_names(c, wildcards.study)
    ]


#: the study's readable report (results/report.md unless the config names another)
REPORT = f"{RESULTS}/{config.get('report', 'report.md')}"
#: the accuracy record the config names (``accuracy_record:``), else none: the report
#: quotes that file's errors of the study's level, or says they are unknown
ACCURACY_RECORD = (
    _in_workflow(config["accuracy_record"]) if config.get("accuracy_record") else None
)

REPORT_ARGS = (
    f"--results {RESULTS} --name {NAME} --studies {' '.join(STUDIES)} --out {REPORT} "
    + (f"--accuracy {ACCURACY_RECORD} " if ACCURACY_RECORD else "")
    # the errors of the accuracy study's level of the same mesh (precise: fine's)
    + f"--level {record_level(config)} "
    f"--conditions {' '.join(CONDITIONS)} --kinds {' '.join(RUN_KIND.values())}"
)


#: the conditions whose two-way power optimum is searched (rule two_way_search)
SEARCHED = [c for c in config["two_way_search"]["conditions"] if coupled(c)]


def search_budget():
    """The two-way search's budget (acc.two_way_search.SearchBudget's fields)."""
    return {k: v for k, v in config["two_way_search"].items() if k != "conditions"}


try:  # what the schema cannot say (one load factor a step), before any job runs
    SearchBudget(**search_budget())
except ValueError as exc:
    raise ValueError(f"config: two_way_search: {exc}") from None


def two_way_searches(wildcards=None):
    """Each searched condition's search and its robust design's two-way run."""
    return [f"{STUDY_DIR}/{c}/two_way_search/{f}.json" for c in SEARCHED
            for f in ("search", "robust")]  # fmt: skip


def final_targets():
    return [REPORT]


wildcard_constraints:
    condition="|".join(re.escape(c) for c in CONDITIONS),
    study="|".join(STUDIES),
    range="[a-z0-9]+",
