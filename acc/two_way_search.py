"""The electrode range and load of largest two-way power, searched on coupled runs.

One-way, a design ``(x1, x2, R)`` costs a circuit solve on one rotation field; two-way,
where the circuit acts back on the flutter, it costs a coupled run. The search spends a
budget of such runs where the one-way field says the optimum is:

1. **Short list**: the ranges of largest one-way power at their own best load, each at
   least ``separation`` from the others at one end (:meth:`OneWayField.short_list`).
2. **Load**: on the first candidate, Brent's bounded search in log R
   (:func:`acc.load_search.best_load`) over ``[R1 / load_span, R1 load_span]`` around its
   one-way best load ``R1``.
3. **Candidates**: the others at their own one-way best load times the ratio that the
   load step found (two-way, the best load moves by about the same factor on one
   condition).
4. **Range and load**: from the best run so far, ``x1`` and ``x2`` moved one at a time
   by each of ``steps`` in turn, at the load scaled by the length (a matched load goes as
   ``1 / C``), and the load alone by the step's factor down and up, while a move gains
   power (two-way, the best load may move by a factor of three and more, past what the
   load step's few runs find).

A run of a design never repeats: a design already run returns its result. Each run
starts from the limit cycle of the nearest finished run whose flag still flutters (the
caller's ``run`` gets it, or None for the condition's own limit cycle). The search stops
when ``runs`` are spent and says in which step.

(The workflow's search then runs the one-way best segmented design on its own loads,
every load scaled by one factor searched the same way: ``segment_runs``; and the one-way
best single-load wiring, series or parallel, its one load scaled the same way:
``wired_runs``.)

Then the energy balance of :mod:`acc.two_way_power` is fitted to the load step's runs
(one range, loads of different in-phase share) and checked against the runs it was not
fitted to, and its optimum over every station pair and load is computed: what a model
that needs two runs a condition would have chosen.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, field

import numpy as np

from ._checks import as_positive
from .load_search import best_load
from .one_way_field import OneWayField
from .periodic import mean_power
from .two_way_power import TwoWayModel, fit_two_way, in_phase_share

__all__ = [
    "OneWayField",
    "SearchBudget",
    "TwoWayOutcome",
    "SearchRun",
    "TwoWaySearch",
    "search_two_way",
    "model_optimum",
]


@dataclass(frozen=True)
class SearchBudget:
    """How the search spends its coupled runs (see the module docstring)."""

    runs: int = 10
    candidates: int = 3
    separation: float = 0.02  # m
    load_runs: int = 4
    load_span: float = 4.0
    load_rtol: float = 0.1
    steps: tuple[float, ...] = (0.01, 0.005)  # m
    load_factors: tuple[float, ...] = (1.25, 1.1)  # the load's moves beside each step
    min_length: float = 0.01  # m, the shortest range a move may make
    #: runs of the segmented design's common load factor (0: the design is not run)
    segment_runs: int = 3
    #: runs of the best single-load wired design's load factor (0: the design is not run)
    wired_runs: int = 3

    def __post_init__(self):
        for name in ("runs", "candidates", "load_runs"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise ValueError(f"{name}: a whole number >= 1, got {v!r}")
        for name in ("segment_runs", "wired_runs"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 0:
                raise ValueError(f"{name}: a whole number >= 0, got {v!r}")
        as_positive(self.separation, "separation")
        as_positive(self.min_length, "min_length")
        if not self.load_span > 1.0:
            raise ValueError(f"load_span: a factor > 1, got {self.load_span!r}")
        if not 0.0 < self.load_rtol < 1.0:
            raise ValueError(f"load_rtol: in (0, 1), got {self.load_rtol!r}")
        if not self.steps or any(not s > 0.0 for s in self.steps):
            raise ValueError(f"steps: lengths > 0 m, got {self.steps!r}")
        if len(self.load_factors) != len(self.steps) or any(not q > 1.0 for q in self.load_factors):
            raise ValueError(f"load_factors: one factor > 1 a step, got {self.load_factors!r}")


@dataclass(frozen=True)
class TwoWayOutcome:
    """What a two-way run of a design gave: its mean power on its last steady periods
    (W; 0 where the flutter died), whether it settled, its tip amplitude (m) and
    frequency (Hz; None where the flutter died)."""

    power_W: float
    steady: bool
    tip_amplitude_m: float
    frequency_hz: float | None

    @property
    def flutters(self) -> bool:
        return self.power_W > 0.0 and self.frequency_hz is not None

    def row(self) -> dict:
        """Its fields as a table row, the power named ``two_way_power_W``."""
        return {f"two_way_{k}" if k == "power_W" else k: v for k, v in asdict(self).items()}


@dataclass(frozen=True)
class SearchRun:
    """One design run two-way, in the order run: ``name`` (``run00``, ...), the step of
    the search that asked for it, the design, its one-way power, the run's outcome and
    the run it started from (None: the condition's limit cycle)."""

    name: str
    stage: str
    x1_m: float
    x2_m: float
    R_Ohm: float
    one_way_W: float
    share: float
    outcome: TwoWayOutcome
    warm_from: str | None

    def row(self) -> dict:
        out = {k: v for k, v in asdict(self).items() if k != "outcome"}
        return {**out, **self.outcome.row()}


class _Spent(Exception):
    """The search's runs are spent."""


@dataclass
class TwoWaySearch:
    """The search's runs, its best design and where it stopped."""

    runs: list[SearchRun] = field(default_factory=list)
    short_list: list[tuple[float, float, float, float]] = field(default_factory=list)
    stopped: str = "done"

    @property
    def load_runs(self) -> list[SearchRun]:
        """The load step's runs whose flag still flutters: what the energy balance is
        fitted on (:func:`fit_on_loads`)."""
        return [r for r in self.runs if r.stage == "load" and r.outcome.flutters]

    @property
    def best(self) -> SearchRun | None:
        alive = [r for r in self.runs if r.outcome.flutters]
        return max(alive, key=lambda r: r.outcome.power_W) if alive else None


def _distance(run: SearchRun, x1: float, x2: float, R: float, length: float) -> float:
    """How far a design is from a run's, ends in beam lengths and the load in decades."""
    return (abs(run.x1_m - x1) + abs(run.x2_m - x2)) / length + abs(math.log10(R / run.R_Ohm))


def search_two_way(
    field_: OneWayField,
    run: Callable[[str, float, float, float, SearchRun | None], TwoWayOutcome],
    budget: SearchBudget = SearchBudget(),
    log: Callable[[str], None] | None = None,
) -> TwoWaySearch:
    """Search the two-way optimum of one condition (the module docstring says how).

    ``run(name, x1, x2, R, warm_from)`` runs the design two-way from ``warm_from``'s limit
    cycle (None: the condition's own) and returns its :class:`TwoWayOutcome`.
    """
    out = TwoWaySearch(short_list=field_.short_list(budget.candidates, budget.separation))
    length = float(field_.x[-1] - field_.x[0])
    seen: dict[tuple[int, int, float], SearchRun] = {}

    def evaluate(x1: float, x2: float, R: float, stage: str) -> SearchRun:
        x1, x2 = field_.snap(x1, x2)
        key = (field_.station(x1), field_.station(x2), round(math.log(R), 4))
        if key in seen:
            return seen[key]
        if len(out.runs) >= budget.runs:
            raise _Spent(stage)
        alive = [r for r in out.runs if r.outcome.flutters]
        warm = min(alive, key=lambda r: _distance(r, x1, x2, R, length)) if alive else None
        name = f"run{len(out.runs):02d}"
        outcome = run(name, x1, x2, R, warm)
        done = SearchRun(
            name, stage, x1, x2, float(R), float(field_.power(x1, x2, R)),
            float(field_.share(x1, x2, R)), outcome, warm.name if warm else None,
        )  # fmt: skip
        seen[key] = done
        out.runs.append(done)
        if log:
            log(f"{name} {stage}: [{x1:.4f}, {x2:.4f}] m, {R:.4g} Ohm: "
                f"{outcome.power_W:.4g} W two-way ({done.one_way_W:.4g} W one-way)")  # fmt: skip
        return done

    x1, x2, R1, _ = out.short_list[0]
    try:
        load = best_load(
            lambda R: evaluate(x1, x2, R, "load").outcome.power_W,
            R1 / budget.load_span, R1 * budget.load_span,
            rtol=budget.load_rtol, max_evaluations=min(budget.load_runs, budget.runs),
        )  # fmt: skip
        ratio = load.resistance / R1
        for c1, c2, Rc, _ in out.short_list[1:]:
            evaluate(c1, c2, Rc * ratio, "candidate")
        for step, factor in zip(budget.steps, budget.load_factors, strict=True):
            while True:
                best = out.best
                if best is None:  # every run so far stopped the flutter
                    break
                L = best.x2_m - best.x1_m
                moves = [(best.x1_m + d1, best.x2_m + d2, best.R_Ohm * L / (L - d1 + d2))
                         for d1, d2 in ((-step, 0), (step, 0), (0, -step), (0, step))]  # fmt: skip
                moves += [(best.x1_m, best.x2_m, best.R_Ohm * q) for q in (1 / factor, factor)]
                for m1, m2, R in moves:
                    if field_.x[0] <= m1 and m2 <= field_.x[-1] and m2 - m1 >= budget.min_length:
                        evaluate(m1, m2, R, "range")
                if out.best is best:
                    break
    except _Spent as spent:
        out.stopped = f"runs spent ({budget.runs}) in the {spent.args[0]} step"
    return out


def fit_on_loads(search: TwoWaySearch) -> TwoWayModel | None:
    """The energy balance fitted to the load step's runs whose flag still flutters; None
    with fewer than two."""
    runs = search.load_runs
    if len(runs) < 2:
        return None
    return fit_two_way([r.one_way_W for r in runs], [r.outcome.power_W for r in runs],
                       [r.share for r in runs])  # fmt: skip


def model_optimum(
    field_: OneWayField, model: TwoWayModel, *, stride: int = 1, loads: int = 81
) -> tuple[float, float, float, float]:
    """The design ``(x1, x2, R, P2)`` of largest modelled two-way power over every pair
    of every ``stride``-th station and ``loads`` loads a pair, ``u = omega R C`` on a
    logarithmic grid over ``[1/20, 20]``."""
    idx = np.arange(0, field_.x.size, stride)
    i, j = np.triu_indices(idx.size, 1)
    i, j = idx[i], idx[j]
    u = np.geomspace(0.05, 20.0, loads)
    best = (-1.0, 0, 0, 0.0)
    for sl in np.array_split(np.arange(i.size), max(1, i.size // 4000)):
        C = field_.c * (field_.x[j[sl]] - field_.x[i[sl]])
        R = u[None, :] / (field_.spec.omega * C[:, None])
        D = field_.spec.difference(i[sl], j[sl])[:, :, None, :]  # (P, pairs, 1, K)
        P1 = mean_power(field_.spec, D, C[:, None], R, field_.theta)
        P2 = model.power(P1.ravel(), in_phase_share(R, C[:, None], field_.spec.omega).ravel())
        k = int(np.argmax(P2))
        if P2[k] > best[0]:
            a, b = np.unravel_index(k, P1.shape)
            best = (float(P2[k]), int(sl[a]), int(b), float(R[a, b]))
    p2, s, _, R = best
    return float(field_.x[i[s]]), float(field_.x[j[s]]), R, p2
