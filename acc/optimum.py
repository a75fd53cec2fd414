"""Electrode ranges judged by their one-way voltage and power: the truth ACC is tested on.

:func:`exact_optimum` solves the circuit of paper Eq. 6 exactly for every admissible
pair of stations and ranks them by the steady LCO peak voltage and by mean power.
:func:`optimal_resistance` finds the load that maximises the mean power of one range.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize_scalar

from peh_signals import NotLimitCycleError, lco_period, metrics_rows, steady_metrics

from ._checks import as_field, as_positive, as_range, as_stations, as_times, is_uniform
from .criterion import _offset_for_length
from .params import DEFAULT_STEADY, CircuitConstants, SteadyTest
from .stations import rows_at
from .voltage import (
    DEFAULT_MAX_BYTES,
    check_circuit,
    one_way_voltage,
    response,
    without_free_decay,
)

__all__ = ["ExactOptimum", "exact_optimum", "evaluate_pairs", "optimal_resistance"]


@dataclass(frozen=True)
class ExactOptimum:
    """Every admissible station pair with its steady one-way voltage and power.

    Attributes
    ----------
    by_voltage : (x1, x2), m
        The pair with the largest steady peak voltage.
    peak_voltage : float, V
    by_power : (x1, x2), m
        The pair with the largest mean power.
    mean_power : float, W
    period : float, s
        LCO period used for all pairs.
    x1, x2 : (npairs,) arrays, m
    peak, power : (npairs,) arrays, V and W (NaN where not steady)
    steady : (npairs,) bool array
    """

    by_voltage: tuple[float, float]
    peak_voltage: float
    by_power: tuple[float, float]
    mean_power: float
    period: float
    x1: np.ndarray
    x2: np.ndarray
    peak: np.ndarray
    power: np.ndarray
    steady: np.ndarray

    @property
    def n_unsteady(self) -> int:
        """Number of pairs whose voltage did not settle on a limit cycle."""
        return int(np.count_nonzero(~self.steady))


def _pairs(x: np.ndarray, min_length: float, x2, length) -> tuple[np.ndarray, np.ndarray]:
    """Station index pairs ``i < j`` allowed by the constraints, sorted by ``j - i``."""
    span = x[-1] - x[0]
    if not (0.0 <= min_length <= span):
        raise ValueError(
            f"min_length: must lie in [0, {span:.6g}] m (the station span), got {min_length!r}"
        )
    if x2 is not None and length is not None:
        raise ValueError("x2 and length: give at most one of the two constraints")
    if length is not None:
        i, j = _offset_for_length(x, as_positive(length, "length"))
        if i.size == 0:
            raise ValueError(f"length: no two stations are {length!r} m apart")
    elif x2 is not None:
        k = int(np.argmin(np.abs(x - float(x2))))
        if abs(x[k] - float(x2)) > 1e-6 * float(np.min(np.diff(x))) or k == 0:
            raise ValueError(f"x2: must be a station other than the first, got {x2!r}")
        i = np.arange(k)
        j = np.full(k, k)
    else:
        i, j = np.triu_indices(x.size, 1)
    keep = x[j] - x[i] >= min_length * (1.0 - 1e-12)
    i, j = i[keep], j[keep]
    order = np.argsort(j - i, kind="stable")
    return i[order], j[order]


def _pair_delta(Q: np.ndarray, i: np.ndarray, j: np.ndarray) -> np.ndarray:
    """``Q[j] - Q[i]``, from slices when the pairs are consecutive with one offset."""
    d = j - i
    if i.size > 1 and np.all(d == d[0]) and np.all(np.diff(i) == 1):
        return Q[j[0] : j[-1] + 1] - Q[i[0] : i[-1] + 1]
    return Q[j] - Q[i]


def _blocks(d: np.ndarray, max_rows: int):
    """Slices of at most ``max_rows`` pairs that do not split a run of equal offset ``d``
    unless the run itself is longer; short runs are merged into one slice."""
    edges = np.concatenate(([0], np.flatnonzero(np.diff(d)) + 1, [d.size]))
    start = 0
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        if b - a >= max_rows:
            if a > start:
                yield slice(start, a)
            for s0 in range(a, b, max_rows):
                yield slice(s0, min(b, s0 + max_rows))
            start = b
        elif b - start > max_rows:
            yield slice(start, a)
            start = a
    if start < d.size:
        yield slice(start, d.size)


def evaluate_pairs(
    t,
    x,
    Q,
    i,
    j,
    circuit: CircuitConstants,
    *,
    period: float,
    steady: SteadyTest = DEFAULT_STEADY,
    max_bytes: int = DEFAULT_MAX_BYTES,
):
    """Steady peak voltage and mean power of the station pairs ``(i[k], j[k])``.

    Blocks of pairs are processed in turn, so memory stays near ``max_bytes``
    whatever the number of pairs. Pairs sorted by ``j - i`` on equally spaced stations
    share ``C_p`` within a block and are filtered together. The arguments are
    trusted (checked by the public callers).

    Returns
    -------
    peak, power : (npairs,) arrays, V and W (NaN where not steady)
    settled : (npairs,) bool array, the pairs on their limit cycle
    """
    theta, c, R = circuit.theta, circuit.c, circuit.R
    n = i.size
    peak, power = np.full(n, np.nan), np.full(n, np.nan)
    settled = np.zeros(n, dtype=bool)
    uniform = is_uniform(t)
    max_rows = max(1, max_bytes // (Q.shape[1] * 8 * 8))  # about eight (rows, nt) arrays
    for sl in _blocks(j - i, max_rows):
        ii, jj = i[sl], j[sl]
        C_p = c * (x[jj] - x[ii])
        Rs = np.full(ii.size, R)
        phi = response(t, uniform, _pair_delta(Q, ii, jj), theta, C_p, Rs)
        phi = without_free_decay(t, phi, Rs * C_p, period)
        sm = metrics_rows(t, phi, R, period, steady.rtol, steady.min_periods)
        peak[sl], power[sl], settled[sl] = sm.peak, sm.mean_power, sm.steady
    return peak, power, settled


def exact_optimum(
    t,
    x,
    Q,
    circuit: CircuitConstants,
    min_length: float = 0.0,
    *,
    x2: float | None = None,
    length: float | None = None,
    period: float | None = None,
    steady: SteadyTest = DEFAULT_STEADY,
    max_bytes: int = DEFAULT_MAX_BYTES,
) -> ExactOptimum:
    """The best electrode range by one-way voltage and by power, over all station pairs.

    Parameters
    ----------
    t : (nt,) array, s
    x : (nx,) array, m
        Stations; both electrode ends are stations.
    Q : (nx, nt) array, rad
        Rotation field (paper layout).
    circuit : CircuitConstants
        theta (N m/V), capacitance per length c (F/m), load R (Ohm).
    min_length : float, m
        Shortest admissible electrode.
    x2 : float, m, optional
        Keep this end fixed (a station), as in the paper's study one.
    length : float, m, optional
        Only ranges of this length, as in the paper's study two.
    period : float, s, optional
        LCO period; detected from the whole field when not given.
    steady : SteadyTest
        When a range's voltage counts as on its limit cycle.
    max_bytes : int
        Memory bound of one block of pairs.

    Returns
    -------
    ExactOptimum

    Raises
    ------
    NotLimitCycleError
        When no admissible range reaches a limit cycle.
    """
    x = as_stations(x)
    Q = as_field(Q, x.size)
    t = as_times(t, Q.shape[1])
    theta, c, R = circuit.theta, circuit.c, circuit.R
    c = as_positive(c, "c")
    theta, _, Rv = check_circuit(theta, 1.0, R, 1)
    if np.ndim(R) != 0:
        raise ValueError(f"R: expected one load resistance, got shape {np.shape(R)}")
    i, j = _pairs(x, float(min_length), x2, length)
    T = lco_period(t, Q) if period is None else as_positive(period, "period")
    constants = CircuitConstants(float(theta), float(c), float(Rv[0]))
    peak, power, settled = evaluate_pairs(
        t, x, Q, i, j, constants, period=T, steady=steady, max_bytes=max_bytes
    )
    if not np.any(settled):
        raise NotLimitCycleError(
            f"none of the {i.size} ranges has reached a limit cycle (period {T:.5g} s, "
            f"rtol {steady.rtol}, {steady.min_periods} periods); record a longer time or "
            "loosen rtol"
        )
    kv = int(np.nanargmax(peak))
    kp = int(np.nanargmax(power))
    return ExactOptimum(
        by_voltage=(float(x[i[kv]]), float(x[j[kv]])),
        peak_voltage=float(peak[kv]),
        by_power=(float(x[i[kp]]), float(x[j[kp]])),
        mean_power=float(power[kp]),
        period=T,
        x1=x[i],
        x2=x[j],
        peak=peak,
        power=power,
        steady=settled,
    )


def optimal_resistance(
    t,
    x,
    Q,
    x1,
    x2,
    circuit: CircuitConstants,
    *,
    bounds: tuple[float, float] = (1.0, 1e9),
    grid: int = 49,
    period: float | None = None,
    steady: SteadyTest = DEFAULT_STEADY,
) -> float:
    """The load resistance that maximises the mean one-way power of ``[x1, x2]``.

    The mean power is evaluated on a logarithmic grid of ``grid`` values over
    ``bounds`` (all at once), then refined by Brent's method in ``log R`` between the
    neighbours of the best grid value.

    Parameters
    ----------
    t : (nt,) array, s
    x : (nx,) array, m
    Q : (nx, nt) array, rad
    x1, x2 : float, m
    circuit : CircuitConstants
        theta (N m/V) and capacitance per length c (F/m); its R is not used.
    bounds : (float, float), Ohm
        Search interval.
    grid : int
        Number of grid values (>= 5).
    period : float, s, optional
        LCO period; detected from the range's rotation difference when not given.
    steady : SteadyTest
        When the voltage counts as on its limit cycle.

    Returns
    -------
    float, Ohm

    Raises
    ------
    ValueError
        When the best power lies on a bound of the search interval.
    NotLimitCycleError
        When no load in the interval gives a limit cycle, or the best one borders a load
        that does not (a motion steady in displacement but not in rate, which small
        loads follow: the optimum is then not resolved).
    """
    theta, c = circuit.theta, circuit.c
    x = as_stations(x)
    Q = as_field(Q, x.size)
    t = as_times(t, Q.shape[1])
    x1, x2 = as_range(x, x1, x2, name="[x1, x2]")
    c = as_positive(c, "c")
    lo, hi = (as_positive(b, "bounds") for b in bounds)
    if not lo < hi:
        raise ValueError(f"bounds: need low < high, got {bounds!r}")
    if int(grid) != grid or grid < 5:
        raise ValueError(f"grid: must be an integer >= 5, got {grid!r}")
    dpsi = (rows_at(x, Q, [x2]) - rows_at(x, Q, [x1]))[0]
    C_p = c * (x2 - x1)
    T = lco_period(t, Q) if period is None else as_positive(period, "period")

    def powers(Rs: np.ndarray) -> np.ndarray:
        dpsis = np.broadcast_to(dpsi, (Rs.size, dpsi.size))
        phi = one_way_voltage(t, dpsis, theta, C_p, Rs, period=T)
        return steady_metrics(
            t, phi, Rs, period=T, rtol=steady.rtol, min_periods=steady.min_periods
        ).mean_power

    logs = np.linspace(math.log(lo), math.log(hi), int(grid))
    p = powers(np.exp(logs))
    if np.all(np.isnan(p)):
        raise NotLimitCycleError(
            f"[{x1:.6g}, {x2:.6g}] m: no load in [{lo:g}, {hi:g}] Ohm gives a limit cycle"
        )
    k = int(np.nanargmax(p))
    if k in (0, logs.size - 1):
        raise ValueError(
            f"bounds: the mean power is largest at the bound R = {math.exp(logs[k]):.4g} Ohm; "
            f"widen bounds={bounds!r}"
        )
    if np.isnan(p[k - 1]) or np.isnan(p[k + 1]):
        # the best steady load borders loads whose voltage is not steady: the power's
        # maximum may lie among those, so this one is an edge, not an optimum
        side = k - 1 if np.isnan(p[k - 1]) else k + 1
        raise NotLimitCycleError(
            f"[{x1:.6g}, {x2:.6g}] m: the best steady load, {math.exp(logs[k]):.4g} Ohm, "
            f"borders one whose voltage is not on a limit cycle ({math.exp(logs[side]):.4g} "
            f"Ohm): the optimal load is not resolved"
        )

    def loss(s: float) -> float:
        value = float(powers(np.array([math.exp(s)]))[0])
        return math.inf if math.isnan(value) else -value

    res = minimize_scalar(
        loss, bounds=(logs[k - 1], logs[k + 1]), method="bounded", options={"xatol": 1e-6}
    )
    return float(math.exp(res.x))
