"""The accuracy study's names and words (workflow/scripts/accuracy_text.py): what a run's
name says it is, the runs' table, and the level rule's verdict and breaches in words."""

from acc.convergence import level_rule, with_errors
from workflow.scripts.accuracy_text import NAME, breach_text, level_rule_text, run_kind, table


def test_run_names_say_what_each_run_is():
    assert run_kind("fine") == ("level", "fine")
    assert run_kind("coarse_dt2") == ("step", "coarse")
    assert run_kind("medium_dth") == ("step", "medium")
    assert run_kind("coarse_cont") == ("control", "coarse")
    assert run_kind("medium_warm") == ("warm", "medium")
    assert run_kind("outer1e-3") == ("lever", None)
    m = NAME.match("f_coarse_dt2")
    assert (m["branch"], m["rest"]) == ("f", "coarse_dt2")
    assert NAME.match("coarse") is None  # no branch


def _row(name, level, kind, amp, **extra):
    return {"condition": name, "branch": name[0], "kind": kind, "level": level,
            "tip_amplitude_m": amp, "dt_s": 1e-4, "frequency_hz": 20.0,
            "unconverged_steps": 0, **extra}  # fmt: skip


def test_the_table_shows_a_levels_error_and_a_levers_change():
    """The finest level is its own reference ("ref", as is a level's quantity without an
    error); the coarse level's error and the lever's change against its control, in %;
    a lever's quantity without a change "-"."""
    rows, _ = with_errors([
        _row("f_coarse", "coarse", "level", 0.09), _row("f_fine", "fine", "level", 0.10),
        _row("f_coarse_cont", "coarse", "control", 0.09),
        _row("f_outer", "coarse", "lever", 0.09 * 1.01, warm_start_from="f_coarse"),
    ])  # fmt: skip
    lines = table(rows).splitlines()
    by = {ln.split(" | ")[0][2:]: ln for ln in lines if ln.startswith("| f_")}
    assert "| ref / ref / ref / ref |" in by["f_fine"]
    assert "| level |" in by["f_coarse"] and "| +0.00 / -10.00 / ref / ref |" in by["f_coarse"]
    assert "| f_outer | lever |" in by["f_outer"] and "| +0.00 / +1.00 / - / - |" in by["f_outer"]


def test_the_level_rule_in_words():
    """Voltages -5, -2.5, -1 % (coarse, medium, fine) on two branches and medium's tip
    range 10 mm off: the breaches in words, fine chosen, every level's worst."""
    rows = [_row(f"{b}_{lvl}", lvl, "level", 0.1, tip_acc_V_error_percent=e,
                 tip_acc_shift_mm=10.0 if lvl == "medium" else 0.0)
            for b in ("f", "s")
            for lvl, e in (("coarse", -5.0), ("medium", -2.5), ("fine", -1.0))]  # fmt: skip
    _, verdicts = level_rule(rows)
    assert [breach_text(b) for b in verdicts[0]["breaches"]] == [
        "f_coarse ACC-range voltage (tip study) -5.0 %",
        "s_coarse ACC-range voltage (tip study) -5.0 %",
    ]
    assert breach_text(verdicts[1]["breaches"][0]) == "f_medium tip ACC range moved 10 mm"
    text = level_rule_text(rows)
    assert "`fine` is the cheapest level that meets it" in text
    assert "medium: ACC ranges within 10 mm, voltages up to 2.5 % off" in text
    assert "no level run meets it" in level_rule_text(rows, voltage_percent=0.5)
    # the precise level's rule, by its name; each level's cost a period against coarse's
    for r in rows:
        r["core_s_per_period"] = {"coarse": 20.0, "medium": 120.0, "fine": 800.0}[r["level"]]
    text = level_rule_text(rows, voltage_percent=1.0, rule="precise-level")
    assert text.startswith("The precise-level rule (") and "within 1 % of the" in text
    assert "`fine` is the cheapest level that meets it" in text
    assert "fine (40x coarse's core-seconds a period): " in text
    assert "medium (6x coarse's core-seconds a period): " in text and "coarse (" not in text
