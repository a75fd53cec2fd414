"""Segmented electrodes and their wirings, each reduced to one equivalent source.

A segment ``n`` on ``[x1_n, x2_n]`` with polarity ``s_n = +-1`` (which face is wired to
the positive terminal: the bimorph's charge changes sign where its strain does) is a
current source ``-s_n theta dpsi_n'`` in parallel with its capacitance ``C_n = c L_n``.

``separate``
    Every segment on its own load: ``N`` independent circuits of paper Eq. 6, the power
    summed (polarity does not matter).
``parallel``
    One load across all segments: the currents add across one capacitance,
    ``(sum C_n) phi' + phi / R = -theta sum s_n dpsi_n'``. Equivalent source
    ``D = sum s_n D_n``, ``C = sum C_n``.
``series``
    One load through all segments: each segment's voltage ``v_n`` obeys ``C_n v_n' =
    -s_n theta dpsi_n' - phi / R`` and ``phi = sum v_n``. Harmonic by harmonic this is a
    Thevenin source ``sum_n -theta s_n D_n / C_n`` behind ``1 / (i k w C_s)``, ``1 / C_s =
    sum 1 / C_n``: equivalent source ``D = C_s sum s_n D_n / C_n``, ``C = C_s``.

Either single load can harvest no more than the segments on their own loads: with
``R_n = R C / C_n`` (parallel) or ``R_n = R C_s / C_n`` (series) every segment has the
wired circuit's time constant, and Cauchy-Schwarz gives, harmonic by harmonic,
``|sum I_n|^2 / sum C_n <= sum |I_n|^2 / C_n`` and ``C_s |sum V_n|^2 <= sum C_n |V_n|^2``.
So the best ``separate`` power of a set of segments bounds both wirings from above
(:func:`acc.segments.best_segments` uses it as the bound of its search).
"""

from __future__ import annotations

import numpy as np

from .periodic import LimitCycleSpectrum, best_load, mean_power

__all__ = ["WIRINGS", "combine", "equivalent_source", "design_power"]

WIRINGS = ("separate", "parallel", "series")


def _check_wiring(wiring: str) -> None:
    if wiring not in WIRINGS:
        raise ValueError(f"wiring: must be one of {', '.join(WIRINGS)}, got {wiring!r}")


def combine(Dn, Cn, wiring: str):
    """The equivalent source ``(D, C)`` of signed segment sources ``Dn (..., N, K)`` with
    capacitances ``Cn (..., N)`` on one load (``parallel`` or ``series``)."""
    if wiring == "parallel":
        return Dn.sum(axis=-2), Cn.sum(axis=-1)
    Cs = 1.0 / np.sum(1.0 / Cn, axis=-1)
    return Cs[..., None] * np.sum(Dn / Cn[..., None], axis=-2), Cs


def equivalent_source(spec: LimitCycleSpectrum, x, c: float, i, j, s, wiring: str):
    """``(D, C)`` of one load wired to the segments ``(i, j, s)`` (station indices and
    polarities, shape ``(..., N)``): ``D (P, ..., K)`` rad, ``C (...)`` F."""
    _check_wiring(wiring)
    if wiring == "separate":
        raise ValueError("wiring: 'separate' has one load per segment, no single source")
    x = np.asarray(x, dtype=float)
    i, j = np.asarray(i), np.asarray(j)
    s = np.asarray(s, dtype=float)
    return combine(spec.difference(i, j) * s[..., None], c * (x[j] - x[i]), wiring)


def design_power(spec: LimitCycleSpectrum, x, c: float, theta: float, i, j, s, wiring: str, R=None):
    """Mean power of segmented designs ``(i, j, s)`` (shape ``(..., N)``), W.

    With ``R`` (Ohm; ``(..., N)`` for ``separate``, ``(...)`` otherwise) the power on
    those loads; without, on the best loads. Returns ``(P, R)``.
    """
    _check_wiring(wiring)
    x = np.asarray(x, dtype=float)
    i, j = np.asarray(i), np.asarray(j)
    if wiring == "separate":
        D = spec.difference(i, j)
        C = c * (x[j] - x[i])
        if R is None:
            R, P = best_load(spec, D, C, theta)
        else:
            P = mean_power(spec, D, C, R, theta)
        return P.sum(axis=-1), np.asarray(R)
    D, C = equivalent_source(spec, x, c, i, j, s, wiring)
    if R is None:
        R, P = best_load(spec, D, C, theta)
        return P, R
    return mean_power(spec, D, C, R, theta), np.asarray(R)
