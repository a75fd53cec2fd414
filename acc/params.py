"""Circuit constants of paper Eq. 6 from a scene (the scene model holds the defaults).

``theta = e31 b (hS + hP)`` (N m/V) and ``c = 2 b eps33 / hP`` (F/m) for a bimorph
in parallel connection; with the paper's flag (the scene defaults)
``theta = -12.54 * 1 * (3e-4 + 1e-4) = -5.016e-3`` and
``c = 2 * 1.3281e-8 / 1e-4 = 2.6562e-4``, ``R = 5e4`` Ohm.
"""

from __future__ import annotations

from dataclasses import dataclass

from peh_scene import Beam, Circuit, Scene

__all__ = ["CircuitConstants", "circuit_constants", "default_clamp_x", "paper_constants"]


@dataclass(frozen=True)
class CircuitConstants:
    """``theta`` (N m/V), ``c`` capacitance per electrode length (F/m), ``R`` (Ohm)."""

    theta: float
    c: float
    R: float


def circuit_constants(beam: Beam, circuit: Circuit | None = None) -> CircuitConstants:
    """Circuit constants of a scene's beam and circuit (the circuit's default load if None)."""
    piezo = beam.layers.piezo
    if piezo is None:
        raise ValueError("beam.layers.piezo: a beam without piezoelectric layers has no circuit")
    h_s = beam.layers.substrate.thickness
    theta = piezo.e31 * beam.width * (h_s + piezo.thickness)
    c = 2.0 * beam.width * piezo.eps33 / piezo.thickness
    R = (circuit or Circuit()).resistance
    return CircuitConstants(theta=theta, c=c, R=R)


def paper_constants() -> CircuitConstants:
    """The constants of the paper's flag: those of the default scene."""
    scene = Scene()
    return circuit_constants(scene.beam, scene.circuit)


def default_clamp_x() -> float:
    """Axial coordinate of the default scene's clamp, m (paper: 0.12)."""
    return Beam().axial_origin
