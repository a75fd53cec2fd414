"""``python -m acc rank``: studies, outputs, provenance of constants, refusals."""

import csv
import json
import subprocess
import sys

import numpy as np
import pytest

import acc
from acc import modes
from acc.cli import build_parser, main

X = np.linspace(0.12, 0.7, 59)  # 1 cm stations: 0.1 m electrodes end on stations
T = np.arange(0.0, 1.2, 5e-4)


def field():
    return modes.rotation_field(
        X,
        T,
        clamp_x=0.12,
        length=0.58,
        amplitudes=[0.03, 0.01, 0.004],
        phases=[0.0, 1.2, 2.5],
        frequency=8.0,
        rise_time=0.05,
    )


# the circuit constants the beam solver stores for the paper's flag, computed by hand:
# theta = e31 b (hS + hP) = -12.54 * 1 * 4e-4, c = 2 b eps33 / hP = 2 * 1.3281e-8 / 1e-4
CONSTANTS = {
    "theta": np.float64(-5.016e-3),
    "capacitance_per_length": np.float64(2.6562e-4),
    "resistance": np.float64(5e4),
}


def write_npz(path, **overrides):
    """A record laid out as the beam solver's beam.npz (stations in 'axial' and 's')."""
    data = {"t": T, "s": X - 0.12, "axial": X, "psi": field().T, **CONSTANTS}
    data.update(overrides)
    data = {k: v for k, v in data.items() if v is not None}
    np.savez(path, **data)
    return path


def read_csv(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_tip_study(tmp_path, capsys):
    npz = write_npz(tmp_path / "beam.npz", axial=None)
    code, out, err = run(
        ["rank", str(npz), "--study", "tip", "--out", str(tmp_path / "o"), "--clamp-x", "0.12"],
        capsys,
    )
    assert code == 0, err
    rows = read_csv(tmp_path / "o" / "ranking_tip.csv")
    assert len(rows) == 19 + 5  # coverages + Algorithm 1 + two baselines + two exact
    assert [int(r["rank_voltage"]) for r in rows] == list(range(1, 25))
    peaks = [float(r["peak_voltage_V"]) for r in rows]
    assert peaks == sorted(peaks, reverse=True)
    coverages = sorted(float(r["coverage_percent"]) for r in rows if r["kind"] == "study")
    np.testing.assert_allclose(coverages, np.arange(10, 101, 5), atol=1e-9)
    choice = json.loads((tmp_path / "o" / "choice_tip.json").read_text())
    assert choice["chosen"]["label"] == "Algorithm 1"
    assert choice["chosen"]["x1_m"] == pytest.approx(acc.algorithm1(X, field(), 0.7))
    assert choice["chosen"]["x2_m"] == pytest.approx(0.7)
    assert choice["period_s"] == pytest.approx(0.125, rel=1e-3)
    # all three constants from the file, and said so
    assert choice["parameters_not_from_npz"] == []
    assert choice["circuit"]["theta_N_m_per_V"] == pytest.approx(-5.016e-3)
    assert choice["circuit"]["capacitance_per_length_F_per_m"] == pytest.approx(2.6562e-4)
    assert choice["circuit"]["resistance_Ohm"] == 5e4
    assert set(choice["circuit"]["source"].values()) == {"npz"}
    assert choice["input"]["x_source"] == "clamp_x + s"
    assert choice["input"]["clamp_x_m"] == 0.12
    assert (tmp_path / "o" / "ranking_tip.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == [
        "choice_tip.json",
        "ranges_tip.json",
        "ranking_tip.csv",
        "ranking_tip.png",
    ]
    assert "ACC range" in out


def test_length_study_uses_algorithm2_and_the_x_mid_list(tmp_path, capsys):
    npz = write_npz(tmp_path / "beam.npz")
    code, _, err = run(["rank", str(npz), "--study", "length", "--out", str(tmp_path)], capsys)
    assert code == 0, err
    rows = read_csv(tmp_path / "ranking_length.csv")
    mids = sorted(float(r["x_mid_m"]) for r in rows if r["kind"] == "study")
    np.testing.assert_allclose(mids, acc.rank.PAPER_X_MID, atol=1e-12)
    chosen = json.loads((tmp_path / "choice_length.json").read_text())["chosen"]
    assert (chosen["x1_m"], chosen["x2_m"]) == pytest.approx(acc.algorithm2(X, field(), 0.1))
    for r in rows:
        assert float(r["length_m"]) == pytest.approx(0.1, abs=1e-9)


def test_free_study_reports_the_exact_optimum(tmp_path, capsys):
    npz = write_npz(
        tmp_path / "beam.npz",
        theta=np.float64(-4e-3),
        capacitance_per_length=np.float64(3e-4),
        resistance=np.float64(2e4),
    )
    code, _, err = run(
        ["rank", str(npz), "--study", "free", "--out", str(tmp_path), "--min-length", "0.08"],
        capsys,
    )
    assert code == 0, err
    choice = json.loads((tmp_path / "choice_free.json").read_text())
    assert choice["parameters_not_from_npz"] == []
    assert set(choice["circuit"]["source"].values()) == {"npz"}
    ex = acc.exact_optimum(T, X, field(), acc.CircuitConstants(-4e-3, 3e-4, 2e4), min_length=0.08)
    rows = {r["kind"]: r for r in read_csv(tmp_path / "ranking_free.csv")}
    exact = rows["exact-voltage"]
    assert (float(exact["x1_m"]), float(exact["x2_m"])) == pytest.approx(ex.by_voltage)
    assert float(exact["peak_voltage_V"]) == pytest.approx(ex.peak_voltage, rel=1e-9)
    # nothing beats it (the ACC row may tie with it when both pick the same range)
    assert float(exact["peak_voltage_V"]) == max(float(r["peak_voltage_V"]) for r in rows.values())
    acc_row = rows["acc"]
    assert (float(acc_row["x1_m"]), float(acc_row["x2_m"])) == pytest.approx(
        acc.free_optimum(X, field(), 0.08)
    )
    assert choice["exact_ranges_evaluated"] == ex.x1.size


def test_options_override_and_axial_stations(tmp_path, capsys):
    npz = write_npz(tmp_path / "beam.npz", s=None, axial=X, resistance=np.float64(2e4))
    code, _, err = run(
        [
            "rank",
            str(npz),
            "--study",
            "tip",
            "--out",
            str(tmp_path),
            "--resistance",
            "1e3",
            "--coverage",
            "20",
            "50",
        ],
        capsys,
    )
    assert code == 0, err
    choice = json.loads((tmp_path / "choice_tip.json").read_text())
    assert choice["circuit"]["resistance_Ohm"] == 1e3
    assert choice["circuit"]["source"]["resistance"] == "option"
    assert choice["input"]["x_source"] == "axial"
    assert len(read_csv(tmp_path / "ranking_tip.csv")) == 2 + 5


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        ({"psi": None}, "missing key(s) psi"),
        ({"psi": field()}, "key 'psi' has shape (59, 2400), expected (nt, ns) = (2400, 59)"),
        (
            {"psi": np.where(np.arange(59) == 4, np.nan, field().T)},
            "holds nan at time sample 0, station 4",
        ),
        ({"t": T[::-1]}, "key 't' must increase strictly"),
        ({"resistance": np.float64(-1.0)}, "key 'resistance' must be positive"),
        ({"theta": np.array([1.0, 2.0])}, "key 'theta' must be one number"),
    ],
)
def test_bad_npz_exits_with_one_line_and_writes_nothing(tmp_path, capsys, overrides, message):
    npz = write_npz(tmp_path / "bad.npz", **overrides)
    out_dir = tmp_path / "out"
    code, out, err = run(["rank", str(npz), "--study", "tip", "--out", str(out_dir)], capsys)
    assert code == 1
    assert err.count("\n") == 1 and message in err and str(npz) in err
    assert not out_dir.exists()


def test_constants_and_clamp_found_nowhere_are_refused_by_name(tmp_path, capsys):
    # acc reads no scene: what the npz lacks must come from the command line
    npz = write_npz(tmp_path / "beam.npz", theta=None, resistance=None)
    out_dir = tmp_path / "out"
    code, _, err = run(["rank", str(npz), "--study", "tip", "--out", str(out_dir)], capsys)
    assert code == 1 and err.count("\n") == 1
    assert "theta (--theta)" in err and "resistance (--resistance)" in err
    assert "capacitance" not in err
    assert not out_dir.exists()
    args = ["--theta=-5e-3", "--resistance", "5e4"]
    code, _, err = run(["rank", str(npz), "--study", "tip", "--out", str(out_dir), *args], capsys)
    assert code == 0, err
    npz = write_npz(tmp_path / "s_only.npz", axial=None)
    out_dir = tmp_path / "out2"
    code, _, err = run(["rank", str(npz), "--study", "tip", "--out", str(out_dir)], capsys)
    assert code == 1 and err.count("\n") == 1
    assert "has no key 'axial'" in err and "--clamp-x" in err
    assert not out_dir.exists()


def test_unreadable_inputs(tmp_path, capsys):
    out_dir = tmp_path / "out"
    np.save(tmp_path / "a.npy", np.zeros(3))
    (tmp_path / "junk.npz").write_text("not a zip")
    for path, message in [
        (tmp_path / "none.npz", "no such file"),
        (tmp_path / "a.npy", "single array"),
        (tmp_path / "junk.npz", "cannot read"),
    ]:
        code, _, err = run(["rank", str(path), "--study", "free", "--out", str(out_dir)], capsys)
        assert code == 1 and message in err and err.count("\n") == 1
    assert not out_dir.exists()


def test_a_motion_without_limit_cycle_writes_nothing(tmp_path, capsys):
    growing = field() * np.exp(2.0 * T)[None, :]
    npz = write_npz(tmp_path / "beam.npz", psi=growing.T)
    code, _, err = run(["rank", str(npz), "--study", "tip", "--out", str(tmp_path / "o")], capsys)
    assert code == 1 and "reached a limit cycle" in err and err.count("\n") == 1
    assert not (tmp_path / "o").exists()


def test_electrodes_outside_the_beam_are_refused(tmp_path, capsys):
    npz = write_npz(tmp_path / "beam.npz")
    code, _, err = run(
        ["rank", str(npz), "--study", "length", "--out", str(tmp_path / "o"), "--x-mid", "0.15"],
        capsys,
    )
    assert code == 1 and "x_mid: an electrode of 0.1 m centred at 0.15 m" in err


def test_help_explains_every_option():
    parser = build_parser()
    rank = parser._subparsers._group_actions[0].choices["rank"]
    text = rank.format_help()
    for action in rank._actions:
        assert action.help, action.dest
        for opt in action.option_strings:
            assert opt in text
    proc = subprocess.run(
        [sys.executable, "-m", "acc", "rank", "--help"], capture_output=True, text=True, check=True
    )
    for word in (
        "--study",
        "--clamp-x",
        "--theta",
        "--capacitance",
        "--resistance",
        "--length",
        "--x-mid",
        "--coverage",
        "--min-length",
        "--rtol",
        "--min-periods",
        "atomically",
        "Exit status",
    ):
        assert word in proc.stdout


def test_bad_option_values_exit_2(tmp_path):
    for bad in (["--rtol", "2"], ["--resistance", "nan"], ["--min-periods", "0"]):
        with pytest.raises(SystemExit) as info:
            main(["rank", "x.npz", "--study", "tip", "--out", str(tmp_path), *bad])
        assert info.value.code == 2


def test_an_unsettled_range_stays_unranked_and_the_study_goes_on():
    from acc.params import CircuitConstants
    from acc.rank import rank_study

    x = np.linspace(0.12, 0.7, 581)
    t = np.linspace(0.0, 2.0, 4001)
    w = 2 * np.pi * 10.0
    steady = np.outer(np.tanh((x - 0.40) / 0.03), np.sin(w * t))
    # a small motion near x = 0.65 that keeps growing: no limit cycle there
    growing = 0.01 * np.outer(np.tanh((x - 0.65) / 0.01), np.exp(t / 0.5) * np.sin(w * t))
    ranking = rank_study(
        "length", t, x, 0.05 * (steady + growing), CircuitConstants(-5e-3, 2.6e-4, 5e4)
    )
    assert abs(0.5 * (ranking.chosen.x1 + ranking.chosen.x2) - 0.40) < 0.02
    unranked = [r for r in ranking.rows if np.isnan(r.peak_voltage)]
    # only ranges over the growing motion (flat steady part there) are left unranked
    assert unranked and all(0.5 * (r.x1 + r.x2) > 0.55 for r in unranked)
    assert all(r.rank_voltage > len(ranking.rows) - len(unranked) for r in unranked)
    assert any(n.startswith("left unranked") for n in ranking.notes)


def test_the_criterion_reads_the_limit_cycle_not_a_start_transient():
    """A start pulse that bends the tip region far more than the limit cycle does, and
    decays: the ACC choice is the limit cycle's, and the answer with the transient equals
    the answer on the limit cycle alone."""
    from acc.params import CircuitConstants
    from acc.rank import rank_study

    x = np.linspace(0.12, 0.7, 581)
    t = np.linspace(0.0, 2.0, 4001)
    w = 2 * np.pi * 10.0
    cycle = np.outer(np.tanh((x - 0.40) / 0.03), np.sin(w * t))  # curvature at 0.40 m
    # 10 times the cycle's curvature at 0.65 m, gone (e^-10) after the first 0.5 s
    pulse = np.outer(np.tanh((x - 0.65) / 0.01), np.exp(-t / 0.05) * np.sin(3 * w * t))
    constants = CircuitConstants(-5e-3, 2.6e-4, 5e4)
    with_pulse = rank_study("length", t, x, 0.05 * (cycle + 3.0 * pulse), constants)
    alone = rank_study("length", t, x, 0.05 * cycle, constants)
    assert abs(0.5 * (with_pulse.chosen.x1 + with_pulse.chosen.x2) - 0.40) < 0.02
    assert (with_pulse.chosen.x1, with_pulse.chosen.x2) == (alone.chosen.x1, alone.chosen.x2)
    assert with_pulse.settings["criterion_window_s"][0] > 1.5  # the last 3 periods of 0.1 s


def test_every_refused_option_is_named_with_its_value(tmp_path, capsys):
    bad = ["--rtol", "2", "--coverage", "50", "120", "--capacitance=-1e-4", "--length", "inf"]
    with pytest.raises(SystemExit) as info:
        main(["rank", "x.npz", "--study", "tip", "--out", str(tmp_path), *bad])
    assert info.value.code == 2
    err = capsys.readouterr().err
    for named in ("--rtol", "'2'", "--coverage", "'120'", "--capacitance", "--length", "'inf'"):
        assert named in err, named


def test_rank_names_the_studys_ranges_for_the_runs(tmp_path):
    """ranges_<study>.json holds each grid range by the name its run goes by (the names the
    workflow mints: acc.rank.coverage_name, centre_name), and acc and best."""
    from acc.rank import coverage_name

    npz = write_npz(tmp_path / "beam.npz")
    out = tmp_path / "out"
    assert main(["rank", str(npz), "--study", "tip", "--out", str(out)]) == 0
    ranges = json.loads((out / "ranges_tip.json").read_text())
    choice = json.loads((out / "choice_tip.json").read_text())
    assert ranges["acc"] == [choice["chosen"]["x1_m"], choice["chosen"]["x2_m"]]
    x1, x2 = ranges[coverage_name(50)]
    assert x2 == pytest.approx(0.7) and x2 - x1 == pytest.approx(0.5 * 0.58)
