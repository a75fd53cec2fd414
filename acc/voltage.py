"""One-way voltage of an electrode from the rotation field (paper Eq. 6).

For an electrode on ``[x1, x2]`` of a bimorph in parallel connection,

    C_p dphi/dt + phi / R = -theta d(dpsi)/dt,   dpsi = psi(x2, t) - psi(x1, t),
    C_p = c (x2 - x1),                           phi(t0) = 0,

with ``theta = e31 b (hS + hP)`` (N m/V, may be negative) and ``c = 2 b eps33 / hP``
(F/m). "One-way" means the voltage is computed from a given motion; its moment does
not act back on the beam.

Taking ``dpsi`` linear between samples, the equation is solved exactly on each step
``h = t[k+1] - t[k]`` (exponential integrator). With ``tau = R C_p`` and
``a = exp(-h / tau)``:

    phi[k+1] = a phi[k] - (theta / C_p) g(h / tau) (dpsi[k+1] - dpsi[k]),
    g(z) = (1 - exp(-z)) / z,

which tends to the open circuit ``phi = -theta (dpsi - dpsi[0]) / C_p`` as R -> inf
and to ``phi = -R theta d(dpsi)/dt`` as R -> 0. The recursion is a first-order linear
filter: with equal steps it runs as ``scipy.signal.lfilter`` over all ranges that share
``C_p`` and ``R`` at once; with unequal steps as a parallel prefix scan over time.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.signal import lfilter

from ._checks import as_field, as_range, as_ranges, as_rows, as_stations, as_times, is_uniform
from .params import CircuitConstants
from .stations import delta_rows, row_chunks

__all__ = [
    "one_way_voltage",
    "voltage",
    "voltages",
    "check_circuit",
    "response",
    "without_free_decay",
]

#: memory allowed for the temporary arrays of one block of rows, bytes
DEFAULT_MAX_BYTES = 64 * 2**20


def _g(z: np.ndarray) -> np.ndarray:
    """``(1 - exp(-z)) / z`` with its limit 1 at ``z = 0``."""
    z = np.asarray(z, dtype=float)
    small = z < 1e-12
    zs = np.where(small, 1.0, z)
    return np.where(small, 1.0 - 0.5 * z, -np.expm1(-zs) / zs)


def check_circuit(theta, C_p, R, nrows: int) -> tuple[float, np.ndarray, np.ndarray]:
    """Validate circuit parameters; return ``theta`` and ``C_p``, ``R`` as ``(nrows,)`` arrays.

    ``C_p`` (F) must be positive and finite, ``R`` (Ohm) positive (``inf``: open circuit),
    ``theta`` (N m/V) finite and non-zero. ``C_p`` and ``R`` are scalars or one per row.
    """
    try:
        theta = float(theta)
    except (TypeError, ValueError):
        raise ValueError(f"theta: expected a number in N m/V, got {theta!r}") from None
    if not math.isfinite(theta) or theta == 0.0:
        raise ValueError(f"theta: must be finite and non-zero (N m/V), got {theta!r}")
    out = []
    for name, val, allow_inf in (("C_p", C_p, False), ("R", R, True)):
        arr = np.asarray(val, dtype=float)
        if arr.ndim > 1 or (arr.ndim == 1 and arr.size != nrows):
            raise ValueError(f"{name}: expected a scalar or {nrows} values, got shape {arr.shape}")
        arr = np.broadcast_to(arr, (nrows,))
        bad = np.isnan(arr) | (arr <= 0.0) | (np.isinf(arr) & (not allow_inf))
        if np.any(bad):
            k = int(np.flatnonzero(bad)[0])
            rule = "positive (inf: open circuit)" if allow_inf else "positive and finite"
            raise ValueError(f"{name}: must be {rule}, got {arr[k]!r} (entry {k})")
        out.append(arr)
    return theta, out[0], out[1]


def _uniform_response(h: float, dpsi: np.ndarray, theta: float, C_p, R) -> np.ndarray:
    """Exact recursion with one step ``h``: one ``lfilter`` per distinct ``(C_p, R)``.

    The filter state starts at ``beta * dpsi[0]`` so that ``phi[0] = 0`` without
    subtracting ``dpsi[0]`` from the whole signal.
    """
    keys = np.column_stack([np.round(np.log(C_p), 11), np.round(np.log(R), 11)])
    if np.all(keys == keys[0]):
        groups = [(0, slice(None))]
    else:
        _, first, inverse, counts = np.unique(
            keys, axis=0, return_index=True, return_inverse=True, return_counts=True
        )
        members = np.split(np.argsort(inverse.ravel(), kind="stable"), np.cumsum(counts)[:-1])
        groups = list(zip(first.tolist(), members, strict=True))
    phi = None
    for k, rows in groups:
        z = h / (R[k] * C_p[k])
        a = math.exp(-z)
        beta = theta / C_p[k] * float(_g(z))
        block = dpsi[rows]
        out, _ = lfilter([-beta, beta], [1.0, -a], block, axis=1, zi=beta * block[:, :1])
        if isinstance(rows, slice):
            return out
        if phi is None:
            phi = np.empty_like(dpsi)
        phi[rows] = out
    return phi


def _scan_response(t: np.ndarray, dpsi: np.ndarray, theta: float, C_p, R) -> np.ndarray:
    """Exact recursion with unequal steps: Hillis-Steele prefix scan of affine maps.

    Step k maps ``phi -> a[k] phi + u[k]``; after ``ceil(log2(nt))`` doublings each
    element holds the composition of all steps up to it, applied to ``phi[0] = 0``.
    """
    h = np.diff(t)
    tau = (R * C_p)[:, None]
    z = h[None, :] / tau
    A = np.exp(-z)
    B = -(theta / C_p)[:, None] * _g(z) * np.diff(dpsi, axis=1)
    m = B.shape[1]
    s = 1
    while s < m:
        B[:, s:] = A[:, s:] * B[:, :-s] + B[:, s:]
        A[:, s:] = A[:, s:] * A[:, :-s]
        s *= 2
    phi = np.zeros_like(dpsi)
    phi[:, 1:] = B
    return phi


def response(
    t: np.ndarray, uniform: bool, dpsi: np.ndarray, theta: float, C_p: np.ndarray, R: np.ndarray
) -> np.ndarray:
    """Unchecked kernel of :func:`one_way_voltage` for one block of rows ``(nr, nt)``."""
    if uniform:
        return _uniform_response((t[-1] - t[0]) / (t.size - 1), dpsi, theta, C_p, R)
    return _scan_response(t, dpsi, theta, C_p, R)


def one_way_voltage(
    t, delta_psi, theta, C_p, R, *, period: float | None = None, max_bytes: int = DEFAULT_MAX_BYTES
):
    """Exact one-way voltage for a given rotation difference (paper Eq. 6).

    Parameters
    ----------
    t : (nt,) array, s
        Sample times, strictly increasing.
    delta_psi : (nt,) or (nr, nt) array, rad
        ``psi(x2, t) - psi(x1, t)`` of one or ``nr`` electrodes, linear between samples.
    theta : float, N m/V
        Coupling ``e31 b (hS + hP)``.
    C_p : float or (nr,) array, F
        Electrode capacitance ``c (x2 - x1)``.
    R : float or (nr,) array, Ohm
        Load resistance; ``inf`` gives the open circuit.
    period : float, s, optional
        The limit cycle's period: the circuit's free decay is removed
        (:func:`without_free_decay`), leaving the limit-cycle voltage.
    max_bytes : int
        Memory bound for the temporaries of one block of rows.

    Returns
    -------
    phi : array shaped like ``delta_psi``, V
        With ``phi[..., 0] = 0`` (without ``period``).
    """
    one = np.ndim(delta_psi) == 1
    t, d2 = as_rows(t, delta_psi, "delta_psi")
    theta, C_p, R = check_circuit(theta, C_p, R, d2.shape[0])
    uniform = is_uniform(t)
    # the scan holds about four arrays of a block, the filter about two
    row_bytes = d2.shape[1] * 8 * (2 if uniform else 4)
    phi = np.empty_like(d2)
    for sl in row_chunks(d2.shape[0], row_bytes, max_bytes):
        phi[sl] = response(t, uniform, d2[sl], theta, C_p[sl], R[sl])
    if period is not None:
        phi = without_free_decay(t, phi, R * C_p, period)
    return phi[0] if one else phi


def voltages(
    t,
    x,
    Q,
    ranges,
    circuit: CircuitConstants,
    *,
    period: float | None = None,
    max_bytes: int = DEFAULT_MAX_BYTES,
) -> np.ndarray:
    """One-way voltages of many electrode ranges at once.

    Parameters
    ----------
    t : (nt,) array, s
    x : (nx,) array, m
        Stations, strictly increasing.
    Q : (nx, nt) array, rad
        Rotation field psi (paper layout), linear in x between stations.
    ranges : (nr, 2) array, m
        Electrode ends ``[x1, x2]``.
    circuit : CircuitConstants
        ``theta`` (N m/V), capacitance per electrode length ``c`` (F/m, ``C_p = c (x2 -
        x1)``), the load ``R`` (Ohm; a float, or one per range)
    period : float, s, optional
        The limit cycle's period: each voltage without its circuit's free decay.

    Returns
    -------
    (nr, nt) array, V
    """
    x = as_stations(x)
    Q = as_field(Q, x.size)
    t = as_times(t, Q.shape[1])
    r = as_ranges(x, ranges)
    theta, c, R = circuit.theta, np.asarray(circuit.c, dtype=float), circuit.R
    if c.ndim != 0 or not math.isfinite(float(c)) or float(c) <= 0.0:
        raise ValueError(
            f"c: capacitance per length must be a positive finite scalar (F/m), got {c!r}"
        )
    theta, C_p, R = check_circuit(theta, float(c) * (r[:, 1] - r[:, 0]), R, r.shape[0])
    out = np.empty((r.shape[0], t.size))
    for sl in row_chunks(r.shape[0], t.size * 8 * 6, max_bytes):
        out[sl] = one_way_voltage(
            t, delta_rows(x, Q, r[sl]), theta, C_p[sl], R[sl], period=period, max_bytes=max_bytes
        )
    return out


def voltage(t, x, Q, x1, x2, circuit: CircuitConstants) -> np.ndarray:
    """One-way voltage of the electrode ``[x1, x2]``.

    Parameters
    ----------
    t : (nt,) array, s
    x : (nx,) array, m
    Q : (nx, nt) array, rad
    x1, x2 : float, m
        Electrode ends; between stations psi is interpolated linearly.
    circuit : CircuitConstants
        ``theta`` (N m/V), ``c`` (F/m), ``R`` (Ohm)

    Returns
    -------
    (nt,) array, V
    """
    x = as_stations(x)
    x1, x2 = as_range(x, x1, x2, name="[x1, x2]")
    return voltages(t, x, Q, [[x1, x2]], circuit)[0]


#: the free decay is removed only where it lasts into the last period: more than this
#: fraction of it left there. One that has died out is left alone: fitted on what remains,
#: it would be extrapolated back by exp((t_w - t) / tau) onto the earlier periods.
_LASTING_DECAY = 0.05


def without_free_decay(t, phi, tau, period: float) -> np.ndarray:
    """The limit-cycle part of one-way voltages that started at ``phi(t0) = 0``.

    The circuit's response is its periodic part plus a free decay ``c exp(-(t - t0) /
    tau)``, ``tau = R C_p``. On a limit cycle the drive ``-theta d(dpsi)/dt`` has zero mean
    over a period, so the periodic part has zero mean too: ``c`` is what leaves the last
    whole period with zero mean. A record that starts mid-cycle (a warm start) begins
    with ``dpsi(t0) != 0``, and with ``tau`` of seconds against periods of tens of ms
    its decay would stay in every steady period (a peak off by per cent, and a steady
    test that fails). Rows whose decay has died out before the last period (less than 5 %
    of it left) are returned as they are.

    Parameters
    ----------
    t : (nt,) array, s
    phi : (nr, nt) array, V
    tau : float or (nr,) array, s (``inf``: open circuit)
    period : s

    Returns
    -------
    (nr, nt) array, V
    """
    t = np.asarray(t, dtype=float)
    phi = np.asarray(phi, dtype=float)
    tau = np.broadcast_to(np.asarray(tau, dtype=float), phi.shape[:1])
    w = t >= t[-1] - period
    lasting = np.exp(-(t[w][0] - t[0]) / tau) > _LASTING_DECAY
    if not np.any(lasting):
        return phi
    span = t[w][-1] - t[w][0]
    out = phi.copy()
    decay = np.exp(-(t[None, :] - t[0]) / tau[lasting, None])
    mean_phi = np.trapezoid(phi[lasting][:, w], t[w], axis=1) / span
    mean_decay = np.trapezoid(decay[:, w], t[w], axis=1) / span
    out[lasting] -= (mean_phi / mean_decay)[:, None] * decay
    return out
