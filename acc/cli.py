"""Command line: ``python -m acc rank PSI.npz --study tip|length|free --out DIR``."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from pydantic import ValidationError

from . import __version__
from .options import RankOptions, option_errors
from .output import csv_bytes, figure_bytes, json_bytes, write_files
from .params import CircuitConstants, SteadyTest
from .rank import COLUMNS, STUDIES, Ranking, StudySpec, rank_study
from .record import PsiRecord, load_record

__all__ = ["main", "build_parser"]

_DESCRIPTION = """\
Rank electrode ranges of a piezoelectric beam by the averaged curvature criterion
(ACC) and by their exact one-way voltage, from a recorded rotation field psi(x, t).

The input is the beam solver's npz: t [nt] (s), s [ns] (m, arc length from the
clamp) or axial [ns] (m), psi [nt, ns] (rad, time first), and optionally theta
(N m/V), capacitance_per_length (F/m), resistance (Ohm). Stations are x = axial when
present, else clamp_x + s (--clamp-x is then required). Each circuit constant comes
from its option, else from the npz; one found in neither is an error.

Studies:
  tip     x2 at the tip; coverage 10 %, 15 %, ..., 100 % of the beam length from the
          tip, plus the Algorithm 1 range, the strain-node baselines and the best x1 by
          exact one-way voltage and by power.
  length  electrodes of --length centred at --x-mid, plus the Algorithm 2 range, the
          node baseline and the best position by exact voltage and by power.
  free    both ends free, at least --min-length long: the ACC free optimum, the exact
          optimum over all station pairs (by voltage, by power), the strain-node
          baselines and full coverage.

Writes into DIR (atomically; nothing on error):
  ranking_<study>.csv   one row per range: ranks, x1, x2, length, x_mid, coverage,
                        ACC value (1/m), steady peak voltage (V), mean power (W)
  ranges_<study>.json   the study's ranges by name: acc, best, cNNN (tip), mNNN (length)
  choice_<study>.json   the ACC range, the best ranges, the period and where each
                        circuit constant came from
  ranking_<study>.<fmt> a figure of peak voltage over the ranges

Exit status: 0 on success, 1 when the input or its signal cannot be used (one line on
stderr says why), 2 on a bad command line."""


def _default(name: str) -> str:
    field = RankOptions.model_fields[name]
    value = field.default_factory() if field.default_factory else field.default
    return " ".join(f"{v:g}" for v in value) if isinstance(value, list) else f"{value:g}"


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m acc",
        description="Averaged curvature criterion (ACC): electrode ranking from psi(x, t).",
    )
    parser.add_argument("--version", action="version", version=f"acc {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    rank = sub.add_parser(
        "rank",
        help="rank electrode ranges of one study",
        description=_DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    rank.add_argument(
        "npz", metavar="PSI.npz", type=Path, help="rotation record (the beam solver's beam.npz)"
    )
    rank.add_argument(
        "--study", required=True, choices=STUDIES, help="which study to run (see above)"
    )
    rank.add_argument(
        "--out",
        required=True,
        metavar="DIR",
        type=Path,
        help="output directory (created if needed)",
    )
    rank.add_argument(
        "--clamp-x",
        type=str,
        default=None,
        metavar="M",
        help="axial coordinate of the clamp, m; used as x = clamp_x + s when the "
        "npz has no 'axial' key (required then; the beam solver's npz has one)",
    )
    rank.add_argument(
        "--theta",
        type=str,
        default=None,
        metavar="NM_PER_V",
        help="coupling theta = e31 b (hS + hP), N m/V; overrides the npz value "
        "(required when the npz has none)",
    )
    rank.add_argument(
        "--capacitance",
        type=str,
        default=None,
        metavar="F_PER_M",
        help="capacitance per electrode length c = 2 b eps33 / hP, F/m; overrides "
        "the npz value (required when the npz has none)",
    )
    rank.add_argument(
        "--resistance",
        type=str,
        default=None,
        metavar="OHM",
        help="load resistance R, Ohm; overrides the npz value (required when the npz has none)",
    )
    rank.add_argument(
        "--length",
        type=str,
        metavar="M",
        help="electrode length of the 'length' study, m; both ends must be "
        f"stations for Algorithm 2 (default {_default('length')})",
    )
    rank.add_argument(
        "--x-mid",
        type=str,
        nargs="+",
        metavar="M",
        help="electrode centres of the 'length' study, m (default the paper's 20 "
        "values 0.17 ... 0.65)",
    )
    rank.add_argument(
        "--coverage",
        type=str,
        nargs="+",
        metavar="PCT",
        help="coverages of the 'tip' study, percent of the beam length from the "
        "tip (default 10 15 ... 100)",
    )
    rank.add_argument(
        "--min-length",
        type=str,
        metavar="M",
        help="shortest electrode of the 'free' study, m (default "
        f"{_default('min_length')}; a choice, the paper gives none)",
    )
    rank.add_argument(
        "--rtol",
        type=str,
        help="limit-cycle test: peak |phi| and RMS of the last periods must agree "
        f"to this relative tolerance, in (0, 1) (default {_default('rtol')})",
    )
    rank.add_argument(
        "--min-periods",
        type=str,
        metavar="N",
        help=f"limit-cycle test: steady whole periods required (default {_default('min_periods')})",
    )
    rank.add_argument(
        "--figure-format",
        choices=("png", "pdf", "svg"),
        default="png",
        help="file format of the figure (default png)",
    )
    return parser


def _constants(record: PsiRecord, args: RankOptions) -> tuple[CircuitConstants, dict[str, str]]:
    values, sources = {}, {}
    missing = []
    for key, flag, option, stored in (
        ("theta", "--theta", args.theta, record.theta),
        ("capacitance_per_length", "--capacitance", args.capacitance, record.c),
        ("resistance", "--resistance", args.resistance, record.R),
    ):
        if option is not None:
            values[key], sources[key] = option, "option"
        elif stored is not None:
            values[key], sources[key] = stored, "npz"
        else:
            missing.append(f"{key} ({flag})")
    if missing:
        raise ValueError(
            f"{record.path}: no circuit constant {', '.join(missing)} in the npz or on the "
            "command line (the beam solver stores them for a beam with piezoelectric layers)"
        )
    return CircuitConstants(
        values["theta"], values["capacitance_per_length"], values["resistance"]
    ), sources


def _ratio(a: float, b: float) -> float | None:
    return a / b if b > 0.0 else None


def _choice(
    ranking: Ranking,
    record: PsiRecord,
    constants: CircuitConstants,
    sources: dict[str, str],
    clamp_x: float | None,
    seconds: float,
) -> dict:
    best_v, best_p = ranking.best("voltage"), ranking.best("power")
    c = ranking.chosen
    not_from_npz = [k for k, s in sources.items() if s != "npz"]
    notes = list(ranking.notes)
    if not_from_npz:
        notes.append(
            "not taken from the npz: " + ", ".join(f"{k} ({sources[k]})" for k in not_from_npz)
        )
    return {
        "study": ranking.study,
        "chosen": c.as_dict(),
        "best_by_voltage": best_v.as_dict(),
        "best_by_power": best_p.as_dict(),
        "acc_over_best_voltage": _ratio(c.peak_voltage, best_v.peak_voltage),
        "acc_over_best_power": _ratio(c.mean_power, best_p.mean_power),
        "period_s": ranking.period,
        "circuit": {
            "theta_N_m_per_V": constants.theta,
            "capacitance_per_length_F_per_m": constants.c,
            "resistance_Ohm": constants.R,
            "source": sources,
        },
        "parameters_not_from_npz": not_from_npz,
        "settings": ranking.settings,
        "input": {
            "path": record.path,
            "stations": int(record.x.size),
            "samples": int(record.t.size),
            "t_span_s": [float(record.t[0]), float(record.t[-1])],
            "x_span_m": [float(record.x[0]), float(record.x[-1])],
            "x_source": record.x_source,
            "clamp_x_m": clamp_x if record.x_source != "axial" else None,
        },
        "exact_ranges_evaluated": int(ranking.exact.x1.size),
        "exact_ranges_not_steady": ranking.exact.n_unsteady,
        "wall_time_s": seconds,
        "notes": notes,
    }


#: a record's outcome when its flag did not flutter (beam_solver writes it)
NO_FLUTTER = "no flutter"


def _no_flutter(args, opt: RankOptions, record: PsiRecord) -> int:
    """A flag that did not flutter harvests nothing: no range is chosen, each is worth
    0 V. The choice says so; the table has its header only; the figure a line of text."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = opt.study
    fig, ax = plt.subplots(figsize=(6, 1.5))
    ax.axis("off")
    ax.text(0.5, 0.5, f"{s} study: no flutter at this condition (no range harvests)",
            ha="center", va="center")  # fmt: skip
    choice = {
        "study": s,
        "no_flutter": True,
        "chosen": None,
        "best_by_voltage": None,
        "best_by_power": None,
        "acc_over_best_voltage": None,
        "acc_over_best_power": None,
        "period_s": None,
        "input": {"path": record.path, "samples": int(record.t.size)},
        "notes": ["the run's motion died away (no flutter): every range harvests 0 V"],
    }
    paths = write_files(
        args.out,
        {
            f"ranking_{s}.csv": csv_bytes(COLUMNS, []),
            f"choice_{s}.json": json_bytes(choice),
            f"ranking_{s}.{args.figure_format}": figure_bytes(fig, fmt=args.figure_format),
            f"ranges_{s}.json": json_bytes({}),
        },
    )
    print(f"{s}: no flutter at this condition; wrote " + ", ".join(str(p) for p in paths))
    return 0


def _rank(args, opt: RankOptions) -> int:
    from .figure import ranking_figure  # matplotlib only when a figure is drawn

    start = time.perf_counter()
    record = load_record(args.npz, opt.clamp_x)
    if record.outcome == NO_FLUTTER:
        return _no_flutter(args, opt, record)
    constants, sources = _constants(record, opt)
    ranking = rank_study(
        opt.study,
        record.t,
        record.x,
        record.Q,
        constants,
        spec=StudySpec(opt.length, tuple(opt.x_mid), tuple(opt.coverage), opt.min_length),
        steady=SteadyTest(opt.rtol, opt.min_periods),
    )
    table = csv_bytes(COLUMNS, [r.as_dict() for r in ranking.rows])
    figure = figure_bytes(ranking_figure(ranking), fmt=args.figure_format)
    choice = json_bytes(
        _choice(ranking, record, constants, sources, opt.clamp_x, time.perf_counter() - start)
    )
    s = opt.study
    paths = write_files(
        args.out,
        {
            f"ranking_{s}.csv": table,
            f"choice_{s}.json": choice,
            f"ranking_{s}.{args.figure_format}": figure,
            f"ranges_{s}.json": json_bytes(ranking.named_ranges()),
        },
    )
    c = ranking.chosen
    print(
        f"{s}: ACC range [{c.x1:.6g}, {c.x2:.6g}] m, {c.peak_voltage:.4g} V "
        f"(rank {c.rank_voltage} of {len(ranking.rows)} by voltage); wrote "
        + ", ".join(str(p) for p in paths)
    )
    return 0


def _options(parser: argparse.ArgumentParser, args) -> RankOptions:
    """The command line's values checked by ``RankOptions``; a refused one exits with 2."""
    given = {
        name: getattr(args, name)
        for name in RankOptions.model_fields
        if getattr(args, name, None) is not None
    }
    try:
        return RankOptions(**given)
    except ValidationError as exc:
        parser.exit(2, f"python -m acc {args.command}: error: {'; '.join(option_errors(exc))}\n")


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    options = _options(parser, args)
    try:
        return _rank(args, options)
    except (ValueError, OSError) as exc:  # RecordError and NotLimitCycleError are ValueErrors
        msg = " ".join(str(exc).split())
        print(f"python -m acc {args.command}: error: {msg}", file=sys.stderr)
        return 1
