"""Euler-Bernoulli cantilever (clamped-free) mode shapes.

With the dimensionless coordinate ``xbar = x / L`` the n-th mode shape is
(paper, footnote 2 of section 3.4)

    w(xbar) = cosh(lam xbar) - cos(lam xbar) - sigma (sinh(lam xbar) - sin(lam xbar)),
    sigma   = (sinh lam - sin lam) / (cosh lam + cos lam),

where ``lam`` is the n-th root of ``1 + cos(lam) cosh(lam) = 0``. This normalisation
gives ``|w(1)| = 2``. Derivatives below are taken with respect to ``xbar``; the
physical rotation of a mode with transverse amplitude ``a`` (m) is
``psi(x) = (a / L) w'(x / L)`` and its curvature ``(a / L**2) w''(x / L)``.

The paper's Table 1 "averaged curvature" is ``|w'(xbar2) - w'(xbar1)| / (xbar2 - xbar1)``
of this shape: slope and length both in normalised units, which is the physical
averaged curvature (1/m) of the mode scaled to ``a = L**2 / (1 m)``. No factor of
``L = 0.037 m`` appears; with one the numbers would be off by 27 times.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

__all__ = [
    "eigenvalue",
    "mode_shape",
    "mode_slope",
    "mode_curvature",
    "strain_nodes",
    "natural_frequency",
    "rotation_field",
]


def _check_mode(n) -> int:
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"n: mode number must be an integer >= 1, got {n!r}")
    return int(n)


def eigenvalue(n: int) -> float:
    """n-th root ``lam`` of ``1 + cos(lam) cosh(lam) = 0`` (dimensionless).

    The root lies within 0.31 of ``(n - 1/2) pi``; it is found by Brent's method on
    ``cos(lam) + 1/cosh(lam)``, which has the same roots and stays bounded.
    """
    n = _check_mode(n)
    guess = (n - 0.5) * math.pi
    return brentq(
        lambda lam: math.cos(lam) + 1.0 / math.cosh(lam),
        guess - 0.5,
        guess + 0.5,
        xtol=1e-15,
        rtol=4 * np.finfo(float).eps,
    )


def _sigma(lam: float) -> float:
    return (math.sinh(lam) - math.sin(lam)) / (math.cosh(lam) + math.cos(lam))


def mode_shape(xbar, n: int) -> np.ndarray:
    """Mode shape ``w(xbar)`` (dimensionless), ``xbar`` in [0, 1]."""
    lam = eigenvalue(n)
    s = _sigma(lam)
    z = lam * np.asarray(xbar, dtype=float)
    return np.cosh(z) - np.cos(z) - s * (np.sinh(z) - np.sin(z))


def mode_slope(xbar, n: int) -> np.ndarray:
    """``dw/dxbar`` of the n-th mode (dimensionless)."""
    lam = eigenvalue(n)
    s = _sigma(lam)
    z = lam * np.asarray(xbar, dtype=float)
    return lam * (np.sinh(z) + np.sin(z) - s * (np.cosh(z) - np.cos(z)))


def mode_curvature(xbar, n: int) -> np.ndarray:
    """``d2w/dxbar2`` of the n-th mode (dimensionless)."""
    lam = eigenvalue(n)
    s = _sigma(lam)
    z = lam * np.asarray(xbar, dtype=float)
    return lam**2 * (np.cosh(z) + np.cos(z) - s * (np.sinh(z) + np.sin(z)))


def strain_nodes(n: int) -> np.ndarray:
    """Strain nodes of the n-th mode: interior zeros of the curvature, as ``xbar``.

    The free end (``xbar = 1``) has zero curvature by its boundary condition and is
    not a strain node. Mode n has n - 1 strain nodes (paper Table 2).

    Returns
    -------
    (n - 1,) array, dimensionless
    """
    n = _check_mode(n)
    grid = np.linspace(0.0, 1.0, 200 * n + 1)[:-1]  # the free end excluded
    k = mode_curvature(grid, n)
    brackets = np.flatnonzero(np.sign(k[:-1]) * np.sign(k[1:]) < 0)
    roots = [
        brentq(lambda xb: float(mode_curvature(xb, n)), grid[i], grid[i + 1], xtol=1e-14)
        for i in brackets
    ]
    if len(roots) != n - 1:  # pragma: no cover - would mean the bracketing grid is too coarse
        raise RuntimeError(f"mode {n}: found {len(roots)} curvature zeros, expected {n - 1}")
    return np.asarray(roots)


def natural_frequency(n: int, EI: float, rhoA: float, length: float) -> float:
    """n-th natural frequency of a uniform cantilever, Hz.

    ``f_n = lam_n**2 / (2 pi L**2) * sqrt(EI / rhoA)`` with ``EI`` in N m^2, ``rhoA``
    in kg/m and ``length`` in m.
    """
    lam = eigenvalue(n)
    return lam**2 / (2.0 * math.pi * length**2) * math.sqrt(EI / rhoA)


def rotation_field(
    x,
    t,
    *,
    clamp_x: float,
    length: float,
    amplitudes,
    frequency: float,
    phases=None,
    rise_time: float = 0.0,
) -> np.ndarray:
    """Rotation field of cantilever modes oscillating at one frequency (a model LCO).

    ``psi(x, t) = e(t) sum_n (a_n / L) w_n'((x - clamp_x) / L) sin(2 pi f t + p_n)``
    with ``e(t) = 1 - exp(-t / rise_time)`` (``e = 1`` when ``rise_time`` is 0). Modes
    out of phase make the deformed shape, and so its strain nodes, move during a
    period, as in flutter.

    Parameters
    ----------
    x : (nx,) array, m
        Stations, inside ``[clamp_x, clamp_x + length]``.
    t : (nt,) array, s
    clamp_x, length : float, m
    amplitudes : (nm,) array, m
        ``a_n`` of modes 1..nm (the tip displacement of mode n alone is ``2 a_n``).
    frequency : float, Hz
    phases : (nm,) array, rad, optional
    rise_time : float, s

    Returns
    -------
    (nx, nt) array, rad
    """
    x = np.asarray(x, dtype=float)
    t = np.asarray(t, dtype=float)
    amps = np.atleast_1d(np.asarray(amplitudes, dtype=float))
    ph = np.zeros_like(amps) if phases is None else np.atleast_1d(np.asarray(phases, float))
    if ph.shape != amps.shape:
        raise ValueError(f"phases: expected {amps.size} values (one per amplitude), got {ph.size}")
    xbar = (x - clamp_x) / length
    if np.any(xbar < -1e-12) or np.any(xbar > 1 + 1e-12):
        raise ValueError(f"x: stations must lie on the beam [{clamp_x}, {clamp_x + length}] m")
    env = np.ones_like(t) if rise_time == 0.0 else -np.expm1(-t / rise_time)
    q = env[None, :] * np.sin(2.0 * np.pi * frequency * t[None, :] + ph[:, None])  # (nm, nt)
    shapes = np.stack([a / length * mode_slope(xbar, n) for n, a in enumerate(amps, 1)])
    return shapes.T @ q
