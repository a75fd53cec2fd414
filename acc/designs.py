"""Every design of one condition from its rotation field, one-way: the voltage optimum
at the study's load, the power optimum with its load, a power criterion, segmented
electrodes of each wiring, and the strain-node segmentation they are measured against.

The power criterion follows from :mod:`acc.periodic`: for a harmonic rotation
difference of amplitude ``A`` the best load gives ``P = theta^2 w A^2 / (4 c L)``, so the
power-optimal range maximises ``A^2 / (x2 - x1)``, where ACC maximises ``A / (x2 -
x1)`` (the open-circuit voltage). Like ACC it needs the rotation field only.
"""

from __future__ import annotations

import numpy as np

from .baseline import strain_nodes
from .optimum import exact_optimum
from .parallel_proof import prove_parallel
from .params import CircuitConstants
from .periodic import limit_cycle_spectrum, mean_power, pair_power_matrix
from .record import PsiRecord
from .segment_problem import SegmentProblem, gap_stations
from .segments import best_segments, tail_matrix
from .series_proof import prove_series
from .wiring import WIRINGS, design_power

__all__ = [
    "MIN_GAP",
    "PROVE",
    "power_criterion",
    "best_wired",
    "condition_designs",
    "pick_design",
    "prove_design",
]

#: the proof of each single-load wiring's optimum
PROVE = {"parallel": prove_parallel, "series": prove_series}

#: m, the least distance between neighbouring segments of a segmented design
MIN_GAP = 0.002


def pick_design(rows, design: str, wiring: str | None = None, segments: int | None = None):
    """The first row of :func:`condition_designs` (or its JSON) of that ``design``, and
    ``wiring`` and requested ``segments`` when given; None when there is none."""
    for r in rows:
        if r["design"] == design and (wiring is None or r["wiring"] == wiring):
            if segments is None or r.get("requested_segments") == segments:
                return r
    return None


def best_wired(rows, segments: int | None = None):
    """The segmented design of largest one-way power (at its own best load) on one load,
    parallel or series (:func:`pick_design` of each), of requested ``segments`` when
    given; the first of the two on a tie; None when there is neither."""
    wired = [pick_design(rows, "segmented", w, segments) for w in ("parallel", "series")]
    return max((w for w in wired if w), key=lambda r: r["power_W"], default=None)


def power_criterion(x, amplitude_pairs: np.ndarray) -> tuple[int, int]:
    """Station pair ``(i, j)`` maximising ``A_ij^2 / (x_j - x_i)`` over ``(n, n)``
    amplitudes (upper triangle)."""
    n = x.size
    i, j = np.triu_indices(n, 1)
    k = int(np.argmax(amplitude_pairs[i, j] ** 2 / (x[j] - x[i])))
    return int(i[k]), int(j[k])


def _amplitudes(rec: PsiRecord, period: float) -> np.ndarray:
    """``max_t |dpsi| - min_t``: half the peak-to-peak of every pair's rotation difference
    over the last period, ``(n, n)``."""
    w = rec.t >= rec.t[-1] - period
    Q = rec.Q[:, w]
    n = rec.x.size
    A = np.zeros((n, n))
    for i in range(n - 1):  # a row of pairs at a time: all at once would be (n, n, nt)
        d = Q[i + 1 :] - Q[i]
        A[i, i + 1 :] = 0.5 * (d.max(axis=1) - d.min(axis=1))
    return A


def _single_row(kind, x, i, j, R, P, P_opt, **extra):
    return {"design": kind, "segments": 1, "wiring": "single", "x1_m": [float(x[i])],
            "x2_m": [float(x[j])], "polarity": [1], "R_Ohm": [float(R)], "power_W": float(P),
            "of_power_optimum_percent": 100.0 * P / P_opt, **extra}  # fmt: skip


def prove_design(problem: SegmentProblem, wiring, x1, x2, polarity, rtol, log=None):
    """Prove the optimum of ``wiring`` and at most ``problem.N`` segments, starting from
    the design ``[x1[n], x2[n]]`` with ``polarity`` (m, on the stations ``problem.x``):
    :class:`acc.wired_proof.WiredProof`."""
    at = [int(np.argmin(np.abs(problem.x - v))) for v in [*x1, *x2]]
    start = tuple(zip(at[: len(x1)], at[len(x1) :], polarity, strict=True))
    return PROVE[wiring](problem, start=[start], rtol=rtol, log=log)


def _proven(problem: SegmentProblem, d, rtol):
    """The wired design ``d`` (:class:`acc.segments.SegmentedDesign`) replaced by its
    wiring's proven optimum when better, with the proven bound: ``(ends, polarity, R,
    power, bound, seconds)``."""
    proof = prove_design(problem, d.wiring, d.x1, d.x2, d.polarity, rtol)
    bound = min(proof.upper_bound_W, d.upper_bound_W)
    if proof.power_W > d.power_W:
        x = problem.x
        ends = [(x[i], x[j]) for i, j, _ in proof.segments]
        polarity = [s for _, _, s in proof.segments]
        return ends, polarity, proof.R_Ohm, proof.power_W, bound, proof.seconds
    ends = list(zip(d.x1, d.x2, strict=True))
    return ends, list(d.polarity), d.R_Ohm[0], d.power_W, bound, proof.seconds


def condition_designs(
    rec: PsiRecord,
    *,
    segments=(2, 3),
    min_gap: float = MIN_GAP,
    named=None,
    prove_rtol: float | None = None,
) -> list[dict]:
    """Rows, one a design, of one condition's limit cycle (see the module docstring).

    Every row has ``design, segments, wiring, x1_m, x2_m, polarity, R_Ohm, power_W,
    of_power_optimum_percent`` (lists: one entry a segment, one load for a single
    load); the voltage optimum adds ``peak_voltage_V``, the segmented designs
    ``upper_bound_W`` and ``gain_over_single_percent``. ``named``: ``{design: (x1, x2)}``
    ranges chosen elsewhere (the study's ACC choices), each at the record's load and on
    its own best. ``prove_rtol``: prove each wired design optimal within this share
    (:mod:`acc.parallel_proof`, :mod:`acc.series_proof`; minutes each); its row then
    carries the proven bound and ``proof_seconds``.
    """
    x, theta, c = rec.x, rec.theta, rec.c
    spec = limit_cycle_spectrum(rec.t, x, rec.Q)
    P, Rm = pair_power_matrix(spec, x, c, theta)
    iP, jP = np.unravel_index(int(np.argmax(P)), P.shape)
    P_opt = float(P[iP, jP])
    rows = [_single_row("power optimum", x, iP, jP, Rm[iP, jP], P_opt, P_opt)]
    eo = exact_optimum(rec.t, x, rec.Q, CircuitConstants(theta, c, rec.R), period=spec.period)
    iV, jV = (int(np.argmin(np.abs(x - v))) for v in eo.by_voltage)
    Pv_study = float(mean_power(spec, spec.difference(iV, jV), c * (x[jV] - x[iV]), rec.R, theta))
    rows.append(_single_row(
        "voltage optimum", x, iV, jV, rec.R, Pv_study, P_opt, peak_voltage_V=eo.peak_voltage,
        power_at_own_best_load_W=float(P[iV, jV]), own_best_load_Ohm=float(Rm[iV, jV]),
    ))  # fmt: skip
    for name, ends in (named or {}).items():
        i, j = (int(np.argmin(np.abs(x - v))) for v in ends)
        at = float(mean_power(spec, spec.difference(i, j), c * (x[j] - x[i]), rec.R, theta))
        rows.append(_single_row(
            name, x, i, j, rec.R, at, P_opt, power_at_own_best_load_W=float(P[i, j]),
            own_best_load_Ohm=float(Rm[i, j]),
        ))  # fmt: skip
    iC, jC = power_criterion(x, _amplitudes(rec, spec.period))
    rows.append(_single_row("power criterion", x, iC, jC, Rm[iC, jC], P[iC, jC], P_opt))
    tail = tail_matrix(spec, x)  # one for every N and wiring
    gap = gap_stations(x, min_gap)
    for N in segments:
        problem = SegmentProblem(spec, x, c, theta, N, gap)
        for wiring, d in best_segments(problem, pair_power=(P, Rm), tail=tail).items():
            row = {
                "design": "segmented", "segments": d.segments, "wiring": wiring,
                "x1_m": list(d.x1), "x2_m": list(d.x2), "polarity": list(d.polarity),
                "R_Ohm": list(d.R_Ohm), "power_W": d.power_W,
                "upper_bound_W": d.upper_bound_W,
            }  # fmt: skip
            if prove_rtol is not None and wiring in PROVE:
                ends, polarity, R, power, bound, seconds = _proven(problem, d, prove_rtol)
                row.update(segments=len(ends), x1_m=[float(a) for a, _ in ends],
                           x2_m=[float(b) for _, b in ends], polarity=[int(v) for v in polarity],
                           R_Ohm=[float(R)], power_W=power, upper_bound_W=bound,
                           proof_seconds=round(seconds, 1))  # fmt: skip
            rows.append({
                **row, "of_power_optimum_percent": 100.0 * row["power_W"] / P_opt,
                "requested_segments": int(N),
                "gain_over_single_percent": 100.0 * (row["power_W"] / P_opt - 1.0),
            })  # fmt: skip
    # the strain-node segmentation: node to node over the whole beam, each segment with
    # the polarity of its own strain (the sign of its first-harmonic rotation difference
    # against the first segment's)
    nodes = strain_nodes(x, rec.Q)
    edges = np.unique(
        # int: a field with no strain node gives an empty list, which would make it float
        np.array([0, *(int(np.argmin(np.abs(x - v))) for v in nodes), x.size - 1], dtype=int)
    )
    ii, jj = edges[:-1], edges[1:]
    Z = spec.coefficients[:, :, 0].mean(axis=0)
    dz = Z[jj] - Z[ii]
    s = np.where((dz * np.conj(dz[np.argmax(np.abs(dz))])).real >= 0, 1, -1)
    for wiring in WIRINGS:
        p, R = design_power(spec, x, c, theta, ii[None, :], jj[None, :], s[None, :], wiring)
        rows.append({
            "design": "strain nodes", "segments": int(ii.size), "wiring": wiring,
            "x1_m": x[ii].tolist(), "x2_m": x[jj].tolist(), "polarity": s.tolist(),
            "R_Ohm": np.atleast_1d(np.asarray(R)[0]).tolist(), "power_W": float(p[0]),
            "of_power_optimum_percent": 100.0 * float(p[0]) / P_opt,
        })  # fmt: skip
    return rows
