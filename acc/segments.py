"""The best electrode of at most ``N`` segments, for each wiring, on the station grid.

``separate`` (every segment on its own best load) separates over the segments: its
best design is found exactly by dynamic programming over the stations, from the
matrix of every station pair's best power. The single-load wirings do not separate
(the load sees the segments' sum). For them the first harmonic's objective is
separated by two auxiliary variables, a phase and a scale, and each point of a grid
over those is solved exactly by the same dynamic programme; the grid's spacing
bounds how far the best candidate can lie below the optimum, and what the higher
harmonics can add is bounded segment by segment. Each wired design so carries a proven
upper bound on its wiring's optimum (:func:`best_wired`).

Segments are ordered, do not overlap, and are at least ``gap`` station steps apart
(:class:`acc.segment_problem.SegmentProblem`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .periodic import LimitCycleSpectrum, pair_power_matrix
from .segment_problem import SegmentProblem
from .wiring import WIRINGS, combine, design_power

__all__ = [
    "SegmentedDesign",
    "pair_power_matrix",
    "tail_matrix",
    "best_separate",
    "best_wired",
    "best_segments",
]


@dataclass(frozen=True)
class SegmentedDesign:
    """Segments ``[x1[n], x2[n]]`` with polarities, their wiring, load(s) and power.

    ``upper_bound_W`` is the proven bound on the best design of this wiring and ``N``
    (the power itself for ``separate``, whose optimum is exact on the grid).
    """

    wiring: str
    x1: tuple[float, ...]
    x2: tuple[float, ...]
    polarity: tuple[int, ...]
    R_Ohm: tuple[float, ...]
    power_W: float
    upper_bound_W: float

    @property
    def segments(self) -> int:
        return len(self.x1)

    @property
    def gap_percent(self) -> float:
        """How far below its proven bound the design may be, per cent."""
        return 100.0 * (1.0 - self.power_W / self.upper_bound_W)


def _dp(G: np.ndarray, N: int, gap: int):
    """Exact best sum of ``G[b, i_n, j_n]`` over ``m`` ordered segments ``i_n < j_n``
    with ``i_{n+1} - j_n >= gap``, for every ``m = 1 .. N`` and every batch ``b``.

    ``F[m][j]`` is the best ``m`` segments ending at or before station ``j``; the
    ``m``-th segment ``(i, j)`` adds ``G[i, j]`` to ``F[m-1][i - gap]``: a column maximum
    over one ``(n, n)`` array a batch. Returns ``[(values (B,), [segments] * B)]`` for
    ``m = 1 .. N`` (value ``-inf`` where ``m`` segments do not fit).
    """
    B, n, _ = G.shape
    F = np.zeros((B, n))  # no segment yet
    steps = []
    for m in range(N):
        before = np.full((B, n), -np.inf)  # best of the m earlier segments before start i
        if m == 0:
            before[:] = 0.0
        else:
            before[:, gap:] = F[:, : n - gap]
        total = before[:, :, None] + G  # (b, start i, end j)
        start = np.argmax(total, axis=1)
        end = np.take_along_axis(total, start[:, None, :], axis=1)[:, 0, :]
        F = np.maximum.accumulate(end, axis=1)
        steps.append((start, end, F[:, -1].copy()))
    out = []
    for m in range(1, N + 1):
        segs_b = []
        for b in range(B):
            segs, limit = [], n - 1  # the segment traced next ends at or before limit
            for start, end, _ in steps[:m][::-1]:
                j = int(np.argmax(end[b, : limit + 1]))
                segs.append((int(start[b, j]), j))
                limit = int(start[b, j]) - gap
            segs_b.append(segs[::-1])
        out.append((steps[m - 1][2], segs_b))
    return out


def _dp_values(G: np.ndarray, N: int, gap: int) -> np.ndarray:
    """:func:`_dp`'s best value over ``m = 1 .. N`` segments, per batch ``b``, without
    tracing the segments: ``(B,)``."""
    B, n, _ = G.shape
    best = np.full(B, -np.inf)
    F = None
    for m in range(N):
        if m == 0:
            end = G.max(axis=1)
        else:
            before = np.full((B, n), -np.inf)
            before[:, gap:] = F[:, : n - gap]
            end = (before[:, :, None] + G).max(axis=1)
        F = np.maximum.accumulate(end, axis=1)
        np.maximum(best, F[:, -1], out=best)
    return best


def best_separate(P: np.ndarray, N: int, gap: int) -> tuple[float, list[tuple[int, int]]]:
    """The best sum of pair values ``P[i, j]`` over at most ``N`` ordered segments with
    ``i_{n+1} - j_n >= gap``: the value and the segments (exact, :func:`_dp`)."""
    if int(N) != N or N < 1:
        raise ValueError(f"N: must be a positive integer, got {N!r}")
    results = [(float(v[0]), segs[0]) for v, segs in _dp(P[None], int(N), gap)]
    return max(results, key=lambda r: r[0])


def _wired_value(Z: np.ndarray, L: np.ndarray, s: np.ndarray, wiring: str) -> np.ndarray:
    """The single-harmonic objective of wired designs, ``|D|^2 / C`` of their equivalent
    source per unit ``c``: ``|sum s Z|^2 / sum L`` (parallel) or ``|sum s Z / L|^2 / sum
    1 / L`` (series); the power at the best load is ``theta^2 w / c`` times it. ``Z, L,
    s``: ``(..., N)``."""
    D, C = combine((s * Z)[..., None], L, wiring)
    return np.abs(D[..., 0]) ** 2 / C


def _mu_grid_factor(ratio: float) -> float:
    """The least share of ``S^2 / A`` that ``2 mu S - mu^2 A`` holds at the nearest point of
    a geometric grid of ``mu`` with this ratio."""
    return float(1.0 - (np.sqrt(ratio) - 1.0) ** 2)


def separated(A, L, valid, mu, wiring: str):
    """Each station pair's share of ``2 mu S - mu^2 A`` (``S^2 / A`` is its maximum over
    ``mu``): ``2 mu A_ij - mu^2 L_ij`` in parallel (``A = L``), ``(2 mu A_ij - mu^2) /
    L_ij`` in series (``A = sum 1 / L``, ``S = sum A_ij / L_ij``); ``-inf`` where
    ``valid`` is not (no segment). ``mu`` broadcasts (a batch on a leading axis)."""
    if wiring == "parallel":
        G = 2.0 * mu * A - mu * mu * L
    else:
        G = (2.0 * mu * A - mu * mu) / np.where(valid, L, 1.0)
    return np.where(valid, G, -np.inf)


def _grid_factor(phases: int, ratio: float) -> float:
    """The least share of the optimum that the nearest grid point's separated value holds."""
    return float(np.cos(0.5 * np.pi / phases) ** 2 * _mu_grid_factor(ratio))


def _phase_search(Z, x, N, gap, wiring, phases, ratio, mu_bounds, tail):
    """Candidates for the best wired design, and a bound on the full objective.

    Returns ``(candidates, bound)`` with ``optimum of the first harmonic plus the tail <=
    bound``: ``tail (n, n)`` bounds segment by segment what the rest of the objective
    (other harmonics, the periods' spread) adds to a design.

    ``|Z| = max over phi of Re(exp(-i phi) Z)`` and ``S^2 / A = max over mu of (2 mu S -
    mu^2 A)``. For fixed ``(phi, mu)`` the objective separates over segments (segment
    ``(i, j)`` with ``r = Re(exp(-i phi) Z)`` adds ``2 mu |r_j - r_i| - mu^2 L`` in
    parallel, that over ``L`` in series, polarity the sign of ``r_j - r_i``) and
    :func:`_dp` solves it exactly. At the grid point nearest the optimum's ``(phi*,
    mu*)`` the separated value is at least ``cos^2(dphi) (1 - (sqrt(ratio) - 1)^2)`` of
    the optimum, and every candidate's true value is at least its separated value. So
    for the optimum ``e``: ``H1(e) + T(e) <= (sum_n g(n) + f sum_n t(n)) / f`` at that
    grid point, which the same dynamic programme bounds with ``g + f t`` (``f`` the
    factor): the bound is the largest such value over the grid, over ``f``.
    """
    f = _grid_factor(len(phases), ratio)
    L = x[None, :] - x[:, None]
    valid = L > 0
    mus = np.geomspace(
        mu_bounds[0],
        mu_bounds[1],
        max(2, int(np.ceil(np.log(mu_bounds[1] / mu_bounds[0]) / np.log(ratio))) + 1),
    )
    found = set()
    bound = -np.inf
    for phi in phases:
        r = (np.exp(-1j * phi) * Z).real
        dR = r[None, :] - r[:, None]
        A = np.abs(dR)
        for batch in np.array_split(mus, max(1, mus.size // 8)):
            G = separated(A, L, valid, batch[:, None, None], wiring)
            for Gm, keep_bound in ((G, False), (G + f * tail[None], True)):
                for values, segs_b in _dp(Gm, N, gap):
                    if keep_bound:
                        bound = max(bound, float(values.max()) / f)
                    for segs in segs_b:
                        found.add(tuple((i, j, 1 if dR[i, j] >= 0 else -1) for i, j in segs))
    return sorted(found), max(bound, 0.0)


def tail_matrix(spec: LimitCycleSpectrum, x: np.ndarray) -> np.ndarray:
    """What the periods' spread and the higher harmonics can add to a single-load design,
    pair by pair (per unit ``theta^2 w / c``, each harmonic at its own best load): ``(n,
    n)``, 0 off the upper triangle. The same for every wiring and number of segments."""
    n = x.size
    C = spec.coefficients  # (P, n, K)
    i, j = np.triu_indices(n, 1)
    D = C[:, j] - C[:, i]  # (P, pairs, K)
    spread = np.mean(np.abs(D[:, :, 0] - D[:, :, 0].mean(axis=0)) ** 2, axis=0)
    k = np.arange(2, C.shape[2] + 1)
    higher = np.sum(k * np.mean(np.abs(D[:, :, 1:]) ** 2, axis=0), axis=-1)
    T = np.zeros((n, n))
    T[i, j] = (spread + higher) / (x[j] - x[i])
    return T


def best_wired(
    problem: SegmentProblem,
    wiring: str,
    *,
    phases: int = 32,
    ratio: float = 1.1,
    tail: np.ndarray | None = None,
):
    """Best single-load design of at most ``N`` segments, with a proven upper bound.

    Candidates come from :func:`_phase_search` on the first harmonic averaged over the
    periods; each is evaluated exactly (every harmonic and period, the best load). The
    optimum of the full power is bounded by ``theta^2 w / c`` times the first
    harmonic's bound plus what the rest can add: the periods' spread about their mean
    and the higher harmonics, each at its own best load (``max_u k^2 u / (1 + k^2 u^2)
    = k / 2``), bounded segment by segment by Cauchy-Schwarz (:mod:`acc.wiring`) and
    summed exactly by :func:`best_separate`.

    ``tail``: :func:`tail_matrix` of this spectrum, when already computed.

    Returns ``(ends (2 m,), polarities (m,), R, power, upper_bound)``.
    """
    if wiring not in WIRINGS[1:]:
        raise ValueError(f"wiring: must be 'parallel' or 'series', got {wiring!r}")
    spec, x, N, gap = problem.spec, problem.x, problem.N, problem.gap
    n = x.size
    C = spec.coefficients  # (P, n, K)
    Zbar = C[:, :, 0].mean(axis=0)
    i, j = np.triu_indices(n, 1)
    Lp = x[j] - x[i]
    single = np.abs(Zbar[j] - Zbar[i]) ** 2 / Lp  # N = 1 of both wirings
    V1 = float(single.max())
    slope = float(np.max(np.abs(np.diff(Zbar)) / np.diff(x)))
    tv = float(np.sum(np.abs(np.diff(Zbar))))
    lo = V1 / tv if wiring == "parallel" else V1 / (N * slope)
    T = tail_matrix(spec, x) if tail is None else tail
    cands, joint = _phase_search(
        Zbar, x, N, gap, wiring, np.arange(phases) * np.pi / phases, ratio, (lo, slope), T
    )
    factor = _grid_factor(phases, ratio)
    best = (-np.inf, None, None, None)
    V1_best = 0.0
    by_m: dict[int, list] = {}
    for cand in cands:
        by_m.setdefault(len(cand), []).append(cand)
    for m, group in by_m.items():
        arr = np.array(group)  # (g, m, 3)
        ii, jj, ss = arr[..., 0], arr[..., 1], arr[..., 2]
        V1_best = max(
            V1_best, float(np.max(_wired_value(Zbar[jj] - Zbar[ii], x[jj] - x[ii], ss, wiring)))
        )
        P, R = design_power(spec, x, problem.c, problem.theta, ii, jj, ss, wiring)
        k = int(np.argmax(P))
        if P[k] > best[0]:
            best = (float(P[k]), arr[k], float(np.asarray(R)[k]), m)
    Tm = np.where(T > 0, T, -np.inf)
    tail, _ = best_separate(Tm, N, gap)
    # two valid bounds: the first harmonic's and the tail's optima apart, or one
    # programme for both (the same design must serve both: tighter)
    bound = problem.theta**2 * spec.omega / problem.c * min(V1_best / factor + tail, joint)
    power, arr, R, _ = best
    ends = np.column_stack([arr[:, 0], arr[:, 1]]).ravel()
    return ends, arr[:, 2].astype(int), R, power, float(bound)


def best_segments(
    problem: SegmentProblem,
    *,
    pair_power: tuple[np.ndarray, np.ndarray] | None = None,
    tail: np.ndarray | None = None,
) -> dict[str, SegmentedDesign]:
    """The best design of at most ``problem.N`` segments of each wiring: ``{wiring:
    SegmentedDesign}``.

    Parameters
    ----------
    problem : SegmentProblem
        The limit cycle on equally spaced stations, the circuit constants, the segments.
    pair_power : (P, R), optional
        :func:`pair_power_matrix` of this spectrum, when already computed.
    tail : array, optional
        :func:`tail_matrix` of this spectrum, when already computed (it does not depend
        on ``N`` or the wiring).
    """
    spec, x = problem.spec, problem.x
    if pair_power is None:
        pair_power = pair_power_matrix(spec, x, problem.c, problem.theta)
    P, Rm = pair_power
    value, segs = best_separate(P, problem.N, problem.gap)
    i = [a for a, _ in segs]
    j = [b for _, b in segs]
    out = {
        "separate": SegmentedDesign(
            "separate",
            tuple(x[i]),
            tuple(x[j]),
            (1,) * len(segs),
            tuple(float(Rm[a, b]) for a, b in segs),
            value,
            value,
        )  # fmt: skip
    }
    tail = tail_matrix(spec, x) if tail is None else tail  # shared by both wirings
    for wiring in WIRINGS[1:]:
        ends, s, R, power, bound = best_wired(problem, wiring, tail=tail)
        out[wiring] = SegmentedDesign(
            wiring, tuple(x[ends[0::2]]), tuple(x[ends[1::2]]), tuple(int(v) for v in s),
            (R,), power, min(bound, value),
        )  # fmt: skip
    return out
