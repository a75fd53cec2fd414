"""The one-way circuit on a limit cycle, solved exactly in the frequency domain.

On a limit cycle of period ``T`` (``w = 2 pi / T``) the rotation difference of an
electrode is periodic, ``dpsi(t) = sum_{k != 0} D_k exp(i k w t)`` with ``D_-k =
conj(D_k)``. The circuit of paper Eq. 6, ``C phi' + phi / R = -theta dpsi'``, is linear
and time-invariant, so its periodic state is, harmonic by harmonic,

    phi_k = -theta (i k w) R D_k / (1 + i k w R C),

and its mean power ``<phi^2> / R`` is

    P(R) = 2 theta^2 sum_{k >= 1} (k w)^2 R |D_k|^2 / (1 + (k w R C)^2).

No free decay is left to remove: this is the state the time integration
(:mod:`acc.voltage`) tends to. A recorded limit cycle repeats only within a tolerance,
so each of the last few whole periods is transformed on its own; powers are averaged
over them and peaks taken over them, as :func:`peh_signals.steady_metrics` does in
the time domain. With ``u = w R C``,

    P = (2 theta^2 w / C) G(u),   G(u) = sum_k k^2 |D_k|^2 u / (1 + k^2 u^2),

and every term of ``G`` peaks at ``u = 1 / k``, so the best load lies in ``u in [1/K,
1]``; a harmonic signal (``K = 1``) has its best load at ``R = 1 / (w C)``, where ``P =
theta^2 w A^2 / (4 C)`` for ``dpsi = A cos(w t)``.

Every design of this package (one electrode, segments on their own loads, in parallel,
in series) reduces to such an equivalent source ``(D, C)``: see :mod:`acc.wiring`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from peh_signals import lco_period

from ._checks import as_field, as_positive, as_stations, as_times

__all__ = [
    "LimitCycleSpectrum",
    "limit_cycle_spectrum",
    "mean_power",
    "best_load",
    "voltage_waveform",
    "peak_voltage",
    "log_grid_bound",
    "golden_max",
    "pair_power_matrix",
]

#: harmonics kept by default. The flag's rotation differences hold more than 99.7 % of
#: their k^2-weighted energy (the power at R -> 0) in the first 10 harmonics; what lies
#: beyond is mostly the small jump where the last period is continued periodically.
DEFAULT_HARMONICS = 16
#: samples of the resampled period (an FFT length), at least 2 K + 2
DEFAULT_SAMPLES = 128


@dataclass(frozen=True)
class LimitCycleSpectrum:
    """The Fourier coefficients of a rotation field over each of its last whole periods.

    Over period ``p``, ``psi(x, t) ~ psi_0(x) + 2 Re sum_k coefficients[p, :, k - 1]
    exp(i k w (t - t0[p]))``.

    Attributes
    ----------
    x : (nx,) array, m
    period : float, s
    t0 : (P,) array, s
        Start of each period, the last one last.
    coefficients : (P, nx, K) complex array, rad
    """

    x: np.ndarray
    period: float
    t0: np.ndarray
    coefficients: np.ndarray

    @property
    def omega(self) -> float:
        """Angular frequency of the limit cycle, rad/s."""
        return 2.0 * math.pi / self.period

    @property
    def harmonics(self) -> np.ndarray:
        """``1 .. K``."""
        return np.arange(1, self.coefficients.shape[-1] + 1)

    def difference(self, i, j) -> np.ndarray:
        """``D_k`` of the station pairs ``(i, j)`` in each period: ``(P, ..., K)``."""
        return self.coefficients[:, np.asarray(j)] - self.coefficients[:, np.asarray(i)]


def limit_cycle_spectrum(
    t,
    x,
    Q,
    *,
    period: float | None = None,
    periods: int = 3,
    harmonics: int = DEFAULT_HARMONICS,
    samples: int = DEFAULT_SAMPLES,
) -> LimitCycleSpectrum:
    """Fourier coefficients of each of the last whole periods of ``Q``.

    Each period ``[t[-1] - (p + 1) T, t[-1] - p T)`` is resampled onto ``samples``
    equal steps, linear between the record's samples (as :mod:`acc.voltage` takes
    it), and transformed.

    Parameters
    ----------
    t : (nt,) array, s
    x : (nx,) array, m
    Q : (nx, nt) array, rad
    period : float, s, optional
        Detected from the field (:func:`peh_signals.lco_period`) when not given.
    periods : int
        How many of the last whole periods (fewer when the record holds fewer; the
        steady test's ``min_periods`` by default).
    harmonics : int
        Number ``K`` of harmonics kept.
    samples : int
        FFT length, at least ``2 K + 2``.
    """
    x = as_stations(x)
    Q = as_field(Q, x.size)
    t = as_times(t, Q.shape[1])
    T = lco_period(t, Q) if period is None else as_positive(period, "period")
    if T > t[-1] - t[0]:
        raise ValueError(f"period: {T:.6g} s is longer than the record ({t[-1] - t[0]:.6g} s)")
    if int(harmonics) != harmonics or harmonics < 1:
        raise ValueError(f"harmonics: must be a positive integer, got {harmonics!r}")
    if int(samples) != samples or samples < 2 * harmonics + 2:
        raise ValueError(f"samples: must be an integer >= 2 harmonics + 2, got {samples!r}")
    if int(periods) != periods or periods < 1:
        raise ValueError(f"periods: must be a positive integer, got {periods!r}")
    n = min(int(periods), int(np.floor((t[-1] - t[0]) / T * (1.0 + 1e-12))))
    t0 = t[-1] - T * np.arange(n, 0, -1)
    tt = (t0[:, None] + T * np.arange(int(samples)) / int(samples)).ravel()
    # linear interpolation of every station at once: the samples bracketing each tt
    k = np.clip(np.searchsorted(t, tt, side="right") - 1, 0, t.size - 2)
    w = (tt - t[k]) / (t[k + 1] - t[k])
    q = (Q[:, k] * (1.0 - w) + Q[:, k + 1] * w).reshape(x.size, n, int(samples))
    F = np.fft.rfft(q, axis=2) / int(samples)
    return LimitCycleSpectrum(
        x=x, period=float(T), t0=t0, coefficients=np.moveaxis(F[:, :, 1 : harmonics + 1], 1, 0)
    )


def golden_max(f, lo: np.ndarray, hi: np.ndarray, h: float, xtol: float) -> np.ndarray:
    """Golden-section search for the maximum of ``f`` on each bracket ``[lo, hi]`` (of
    width at most ``2 h``) at once, to ``xtol``: the midpoints of the last brackets."""
    g = 0.5 * (math.sqrt(5.0) - 1.0)
    for _ in range(max(1, math.ceil(math.log(xtol / (2.0 * h)) / math.log(g)))):
        c1, c2 = hi - g * (hi - lo), lo + g * (hi - lo)
        left = f(c1) >= f(c2)  # the maximum lies in [lo, c2]
        hi = np.where(left, c2, hi)
        lo = np.where(left, lo, c1)
    return 0.5 * (lo + hi)


def _weights(D: np.ndarray) -> np.ndarray:
    """``k^2 |D_k|^2`` averaged over the periods (axis 0): the power is quadratic in
    ``D``, so this average gives the mean power over the periods."""
    k = np.arange(1, D.shape[-1] + 1)
    return k**2 * np.mean(D.real**2 + D.imag**2, axis=0)


def _G(a: np.ndarray, u: np.ndarray) -> np.ndarray:
    """``sum_k a_k u / (1 + k^2 u^2)`` for weights ``a (..., K)`` and ``u (...)``."""
    k2 = np.arange(1, a.shape[-1] + 1) ** 2
    u = np.asarray(u, dtype=float)[..., None]
    return np.sum(a * u / (1.0 + k2 * u * u), axis=-1)


def mean_power(spec: LimitCycleSpectrum, D, C, R, theta: float) -> np.ndarray:
    """Mean power ``<phi^2> / R`` (W) over the periods, of equivalent sources ``D (P, ...,
    K)`` of capacitance ``C (...)`` (F) on loads ``R (...)`` (Ohm); the shapes
    broadcast."""
    D = np.asarray(D)
    C = np.asarray(C, dtype=float)
    u = spec.omega * np.asarray(R, dtype=float) * C
    return 2.0 * theta**2 * spec.omega / C * _G(_weights(D), u)


def log_grid_bound(h: float) -> float:
    """How far the maximum over ``R`` of a power can lie above its best value on a
    logarithmic grid of step ``h`` (in ``ln R``): at most this factor.

    Each term of ``P(R)`` is ``c / cosh(ln R - s_k)`` with ``c >= 0`` (``u / (1 + u^2) =
    1 / (2 cosh ln u)``), so is a sum over conditions, and ``cosh(a) / cosh(b) <=
    exp(|a - b|)``: every such sum, and a minimum of such sums, rises by at most
    ``exp(h / 2)`` between a grid value and its nearest grid neighbour.
    """
    return math.exp(0.5 * h)


def best_load(
    spec: LimitCycleSpectrum, D, C, theta: float, *, grid: int = 33, xtol: float = 1e-9
) -> tuple[np.ndarray, np.ndarray]:
    """The load that maximises the mean power of each source, and that power.

    ``G(u)`` is evaluated on a logarithmic grid over ``u in [1/K, 1]`` (where its
    maximum lies), then refined by golden-section search in ``ln u`` between the
    neighbours of each source's best grid value, all sources at once.

    Parameters
    ----------
    D : (P, ..., K) complex array, rad
    C : (...) array, F
    theta : float, N m/V
    grid : int
        Grid values (>= 3).
    xtol : float
        Tolerance in ``ln u``.

    Returns
    -------
    R : (...) array, Ohm
    P : (...) array, W
    """
    D = np.asarray(D)
    C = np.broadcast_to(np.asarray(C, dtype=float), D.shape[1:-1])
    a = _weights(D)
    K = D.shape[-1]
    s = np.linspace(math.log(1.0 / K) - 0.1, 0.1, max(int(grid), 3))
    h = s[1] - s[0]
    vals = np.stack([_G(a, np.exp(si)) for si in s], axis=-1)
    kbest = np.argmax(vals, axis=-1)
    lo = s[0] + h * np.maximum(kbest - 1, 0)
    hi = s[0] + h * np.minimum(kbest + 1, s.size - 1)
    u = np.exp(golden_max(lambda sv: _G(a, np.exp(sv)), lo, hi, h, xtol))
    P = 2.0 * theta**2 * spec.omega / C * _G(a, u)
    return u / (spec.omega * C), P


def voltage_waveform(spec: LimitCycleSpectrum, D, C, R, theta: float, samples: int = 256):
    """The periodic voltage over each period from its ``t0``: ``(P, ..., samples)`` V."""
    D = np.asarray(D)
    kw = spec.harmonics * spec.omega
    R = np.asarray(R, dtype=float)[..., None]
    C = np.asarray(C, dtype=float)[..., None]
    phi_k = -theta * 1j * kw * R * D / (1.0 + 1j * kw * R * C)
    full = np.zeros(D.shape[:-1] + (samples // 2 + 1,), dtype=complex)
    full[..., 1 : D.shape[-1] + 1] = phi_k
    return np.fft.irfft(full, n=samples, axis=-1) * samples


def peak_voltage(spec: LimitCycleSpectrum, D, C, R, theta: float, samples: int = 256):
    """``max |phi|`` of the periodic voltage over its periods, V (``(...)``)."""
    return np.max(np.abs(voltage_waveform(spec, D, C, R, theta, samples)), axis=(0, -1))


def pair_power_matrix(spec: LimitCycleSpectrum, x, c: float, theta: float):
    """Best power ``P[i, j]`` (W) and its load ``R[i, j]`` (Ohm) of every station pair
    ``i < j``; ``-inf`` and NaN elsewhere."""
    x = np.asarray(x, dtype=float)
    n = x.size
    i, j = np.triu_indices(n, 1)
    P = np.full((n, n), -np.inf)
    Rm = np.full((n, n), np.nan)
    for sl in np.array_split(np.arange(i.size), max(1, i.size // 20000)):
        R, p = best_load(spec, spec.difference(i[sl], j[sl]), c * (x[j[sl]] - x[i[sl]]), theta)
        P[i[sl], j[sl]], Rm[i[sl], j[sl]] = p, R
    return P, Rm
