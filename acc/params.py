"""Circuit constants of paper Eq. 6, as numbers: acc reads no scene.

``theta = e31 b (hS + hP)`` (N m/V) and ``c = 2 b eps33 / hP`` (F/m) for a bimorph
in parallel connection; the beam solver computes them from the scene's layers and
stores them in its ``beam.npz`` (keys ``theta``, ``capacitance_per_length``,
``resistance``). With the paper's flag ``theta = -12.54 * 1 * (3e-4 + 1e-4) =
-5.016e-3`` and ``c = 2 * 1.3281e-8 / 1e-4 = 2.6562e-4``, ``R = 5e4`` Ohm.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["CircuitConstants", "SteadyTest", "DEFAULT_STEADY"]


@dataclass(frozen=True)
class CircuitConstants:
    """``theta`` (N m/V), ``c`` capacitance per electrode length (F/m), ``R`` (Ohm)."""

    theta: float
    c: float
    R: float


@dataclass(frozen=True)
class SteadyTest:
    """When a voltage is on its limit cycle: the peaks of its last ``min_periods`` periods
    agree within ``rtol`` (:func:`peh_signals.steady_metrics`)."""

    rtol: float = 0.02
    min_periods: int = 3


#: the limit-cycle test unless a caller names its own
DEFAULT_STEADY = SteadyTest()
