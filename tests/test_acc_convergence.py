"""The convergence study's errors (acc.convergence) against series of known order and
limit: a Richardson value exactly where the levels are in their asymptotic range, the
finest run where they are not, and steps and levers against their control. The study's
names and words: test_accuracy_text.py."""

import math

import pytest

from acc.convergence import (
    RATIO,
    level_rule,
    merged,
    observed_order,
    order_band,
    richardson,
    two_level_estimates,
    with_errors,
)

H = [1.0, 1 / RATIO, 1 / RATIO**2, 1 / RATIO**3]  # coarse, medium, fine, finer


def test_richardson_recovers_a_known_order_and_limit():
    value, order = richardson([10.0 + 3.0 * x**2 for x in H[:3]])
    assert order == pytest.approx(2.0, rel=1e-9)
    assert value == pytest.approx(10.0, rel=1e-9)
    assert richardson([10.0, 11.0, 10.5]) is None  # oscillating: no clean order
    assert richardson([10.0, 10.5, 11.2]) is None  # the differences grow: diverging
    assert math.isclose(richardson([12.0, 11.0, 10.5])[1], 2.0)
    # below first order: not taken as a clean order
    assert richardson([10.0 + 3.0 * x**0.6 for x in H[:3]]) is None


def test_an_order_that_changes_between_level_triples_is_seen():
    """1 + h + h^2: the h^2 term weighs on the coarse levels (order 1.59), less on the
    finer ones (1.50), towards first order."""
    q = [1.0 + x + x**2 for x in H]
    coarse, fine = observed_order(q[:3]), observed_order(q[1:])
    assert 1.0 < fine < coarse < 2.0
    assert coarse - fine == pytest.approx(0.0855, abs=5e-4)
    assert observed_order([10.0, 11.0, 10.5]) is None  # oscillating
    assert observed_order([10.0, 10.5, 11.2]) < 0  # the differences grow


def _row(name, level, kind, amp, **extra):
    return {"condition": name, "branch": name[0], "kind": kind, "level": level,
            "tip_amplitude_m": amp, "dt_s": 1e-4, "frequency_hz": 20.0,
            "unconverged_steps": 0, **extra}  # fmt: skip


def test_levels_against_richardson_and_levers_against_their_control():
    """Tip amplitudes 0.1 (1 - 0.2 h^2) on four levels: every level's error is the
    series' own -20 h^2 %, the reference is the limit 0.1 with order 2; the finest
    level's ACC range shifted by one 5 mm candidate; a lever against the control."""
    amps = [0.1 * (1 - 0.2 * x**2) for x in H]
    levels = ("coarse", "medium", "fine", "finer")
    rows = [_row(f"f_{lvl}", lvl, "level", a, tip_acc_x1_m=0.53, tip_acc_x2_m=0.70,
                 tip_acc_V=50.0)
            for lvl, a in zip(levels, amps, strict=True)]  # fmt: skip
    rows[0]["tip_acc_x1_m"] = 0.525
    rows += [
        _row("f_coarse_cont", "coarse", "control", 0.0805),
        _row("f_outer", "coarse", "lever", 0.0805 * 1.01, warm_start_from="f_coarse"),
    ]
    rows, refs = with_errors(rows)
    ref = refs["f:tip_amplitude_m"]
    assert ref["value"] == pytest.approx(0.1, rel=1e-9)
    assert ref["order"] == pytest.approx(2.0, rel=1e-9)
    # steady: the three coarser levels show the same order
    assert ref["order_coarser"] == pytest.approx(2.0, rel=1e-9)
    assert ref["coarser_levels"] == ["coarse", "medium", "fine"]
    by = {r["condition"]: r for r in rows}
    for lvl, x in zip(("coarse", "medium", "fine", "finer"), H, strict=True):
        assert by[f"f_{lvl}"]["tip_amplitude_m_error_percent"] == pytest.approx(-20 * x**2)
    assert by["f_coarse"]["tip_acc_shift_mm"] == pytest.approx(5.0)
    assert by["f_fine"]["tip_acc_shift_mm"] == pytest.approx(0.0)
    lever = by["f_outer"]
    assert lever["compared_with"] == "f_coarse_cont"
    assert lever["tip_amplitude_m_change_percent"] == pytest.approx(1.0)


def test_without_a_clean_order_the_finest_run_is_the_reference():
    rows = [_row("s_coarse", "coarse", "level", 0.10), _row("s_medium", "medium", "level", 0.12),
            _row("s_fine", "fine", "level", 0.11)]  # fmt: skip
    rows, refs = with_errors(rows)
    assert refs["s:tip_amplitude_m"]["run"] == "s_fine"
    by = {r["condition"]: r for r in rows}
    assert by["s_coarse"]["tip_amplitude_m_error_percent"] == pytest.approx(100 * (0.10 / 0.11 - 1))
    assert "tip_amplitude_m_error_percent" not in by["s_fine"]  # its own reference


def test_a_rerun_keeps_the_runs_it_did_not_repeat():
    """Two runs measured earlier, one of them run again: the new one replaces it, the
    other stays without its stale error (recomputed over the union)."""
    earlier = [_row("f_coarse", "coarse", "level", 0.07, tip_amplitude_m_error_percent=-9.0),
               _row("f_fine", "fine", "level", 0.08)]  # fmt: skip
    again = [_row("f_fine", "fine", "level", 0.081)]
    rows = merged(again, earlier)
    assert [r["condition"] for r in rows] == ["f_coarse", "f_fine"]
    assert rows[1]["tip_amplitude_m"] == 0.081
    assert "tip_amplitude_m_error_percent" not in rows[0]
    rows, _ = with_errors(rows)
    assert rows[0]["tip_amplitude_m_error_percent"] == pytest.approx(100 * (0.07 / 0.081 - 1))


def test_the_level_rule_picks_the_cheapest_level_that_meets_both_parts():
    """Voltages -5, -2.5, -1 % (coarse, medium, fine) on two branches: medium is the
    cheapest within 3 %; an ACC range 10 mm off on medium moves the choice to fine; a
    voltage 4 % off on every level leaves no level."""

    def rows(errors, shift_medium=0.0):
        out = []
        for b in ("f", "s"):
            for lvl, e in zip(("coarse", "medium", "fine"), errors, strict=True):
                shift = shift_medium if lvl == "medium" else 0.0
                out.append(_row(f"{b}_{lvl}", lvl, "level", 0.1, tip_acc_V_error_percent=e,
                                tip_acc_shift_mm=shift, length_acc_shift_mm=0.0))  # fmt: skip
        return out

    chosen, verdicts = level_rule(rows((-5.0, -2.5, -1.0)))
    assert chosen == "medium"
    assert [v["meets"] for v in verdicts] == [False, True, True]
    assert verdicts[0]["breaches"] == [
        {"condition": f"{b}_coarse", "quantity": "tip_acc_V", "error_percent": -5.0}
        for b in ("f", "s")
    ]
    assert verdicts[1]["breaches"] == []
    chosen, verdicts = level_rule(rows((-5.0, -2.5, -1.0), shift_medium=10.0))
    assert chosen == "fine"
    assert verdicts[1]["breaches"] == [
        {"condition": f"{b}_medium", "study": "tip", "shift_mm": 10.0} for b in ("f", "s")
    ]
    assert level_rule(rows((-5.0, -2.5, -1.0), shift_medium=5.0))[0] == "medium"  # one step
    chosen, verdicts = level_rule(rows((-6.0, -5.0, -4.0)))
    assert chosen is None and verdicts[-1]["worst_voltage_error_percent"] == 4.0


def test_a_level_that_is_its_own_reference_does_not_meet_the_level_rule():
    """Voltages of three levels from with_errors: on the fast branch 100 (1 - 0.04 h^2)
    (Richardson: fine within 1 %), on the slow branch differences that do not shrink
    (order below 1: the fine run is its own reference). Fine meets the voltage part on
    the fast branch only; the slow branch's fine voltage is unmeasured, so no level
    meets the rule, and the verdict names that run."""
    rows = []
    for lvl, x, slow in zip(("coarse", "medium", "fine"), H, (90.0, 95.0, 99.0), strict=False):
        rows.append(_row(f"f_{lvl}", lvl, "level", 0.1, voltage_peak_V=100 * (1 - 0.04 * x**2)))
        rows.append(_row(f"s_{lvl}", lvl, "level", 0.1, voltage_peak_V=slow))
    rows, refs = with_errors(rows)
    assert "Richardson" in refs["f:voltage_peak_V"]["how"]
    assert refs["s:voltage_peak_V"]["run"] == "s_fine"
    chosen, verdicts = level_rule(rows, voltage_percent=3.0)
    assert chosen is None
    fine = verdicts[-1]
    assert fine["level"] == "fine" and fine["breaches"] == [] and not fine["meets"]
    assert fine["unmeasured"] == [{"condition": "s_fine", "quantity": "voltage_peak_V"}]
    assert verdicts[1]["unmeasured"] == [] and verdicts[1]["breaches"]  # s_medium 4 % off


def test_two_levels_extrapolate_within_the_band_of_orders_they_are_given():
    """Voltages 100 (1 - 0.2 h^p) with p = 1.2 (fast) and 1.4 (slow) on three levels:
    the band of observed orders is [1.2, 1.4]; the coarse-medium estimate at its middle
    (1.3) lies within its band of the limit, and the band's ends bracket it, though the
    medium level alone is 12-14 % low."""
    rows = []
    for b, p in (("f", 1.2), ("s", 1.4)):
        for lvl, x in zip(("coarse", "medium", "fine"), H, strict=False):
            rows.append(
                _row(f"{b}_{lvl}", lvl, "level", 0.1, voltage_peak_V=100 * (1 - 0.2 * x**p))
            )
    band = order_band(rows, quantities=("voltage_peak_V",))
    assert band == pytest.approx((1.2, 1.4), rel=1e-9)
    refs = {"f:voltage_peak_V": {"value": 100.0, "how": "limit"},
            "s:voltage_peak_V": {"value": 100.0, "how": "limit"}}  # fmt: skip
    out = two_level_estimates(rows, refs, band, quantities=("voltage_peak_V",))
    assert [r["branch"] for r in out] == ["f", "s"]
    for r in out:
        assert r["band"][0] <= 100.0 <= r["band"][1]
        assert abs(r["error_percent"]) <= r["band_percent"]
        assert r["finer_level_error_percent"] < -12.0
    # an order outside [0.5, 4] (here 0.3, noise) does not widen the band
    noisy = rows + [_row(f"f_{lvl}", lvl, "level", 0.1, tip_acc_V=100 * (1 - 0.2 * x**0.3))
                    for lvl, x in zip(("coarse", "medium", "fine"), H, strict=False)]  # fmt: skip
    assert order_band(noisy, quantities=("voltage_peak_V", "tip_acc_V")) == pytest.approx(
        (1.2, 1.4)
    )
