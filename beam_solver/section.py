"""Laminate cross-section: stiffness, inertia and piezoelectric constants per unit length.

The bimorph is symmetric: substrate of thickness hS in the middle, one piezo layer
of thickness hP on each side, all of width b. Moduli are the beam moduli of each
layer (E; a plane-strain model passes E / (1 - nu^2) in the scene).
"""

from __future__ import annotations

from dataclasses import dataclass

from peh_scene import Beam

__all__ = ["SectionProperties", "laminate"]


@dataclass(frozen=True)
class SectionProperties:
    EA: float  # N, axial stiffness
    GA: float  # N, shear stiffness with shear correction
    EI: float  # N m^2, bending stiffness
    rhoA: float  # kg/m, mass per length
    rhoI: float  # kg m, rotary inertia per length
    theta: float = 0.0  # N m / V, electromechanical coupling e31 b (hS + hP)
    capacitance_per_length: float = 0.0  # F/m, 2 b eps33 / hP (two layers in parallel)


def laminate(beam: Beam) -> SectionProperties:
    """Section properties of the scene's beam (paper sec. 2.3 and 4.1).

    Layer i of thickness h_i centred at distance z_i from the mid-plane contributes
    E_i b h_i to EA and E_i b (h_i^3 / 12 + h_i z_i^2) to EI (parallel axis theorem).
    """
    b = beam.width
    k = beam.shear_correction
    sub = beam.layers.substrate
    hS = sub.thickness
    EA = sub.E * b * hS
    EI = sub.E * b * hS**3 / 12.0
    GA = k * sub.E / (2.0 * (1.0 + sub.nu)) * b * hS
    rhoA = sub.rho * b * hS
    rhoI = sub.rho * b * hS**3 / 12.0
    theta = 0.0
    cap = 0.0
    pz = beam.layers.piezo
    if pz is not None:
        hP = pz.thickness
        zc = 0.5 * (hS + hP)  # distance of each piezo layer's centre from the mid-plane
        second_moment = hP**3 / 12.0 + hP * zc**2
        EA += 2.0 * pz.E * b * hP
        EI += 2.0 * pz.E * b * second_moment
        GA += 2.0 * k * pz.E / (2.0 * (1.0 + pz.nu)) * b * hP
        rhoA += 2.0 * pz.rho * b * hP
        rhoI += 2.0 * pz.rho * b * second_moment
        theta = pz.e31 * b * (hS + hP)  # paper Eq. 6
        cap = 2.0 * b * pz.eps33 / hP  # paper Eq. 6: C_p = cap * (x2 - x1)
    return SectionProperties(EA, GA, EI, rhoA, rhoI, theta, cap)
