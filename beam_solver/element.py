"""Element kernels of the planar Simo-Reissner beam, evaluated for all elements at once.

Two-node elements with linear interpolation of the position r and the rotation psi,
integrated at the element midpoint (one-point reduced integration). The single
Gauss point removes shear locking: the element stays accurate at slenderness
1000+, and under a pure end moment it produces the regular polygon that closes
exactly, whatever the number of elements.

Strains at the midpoint (Simo & Vu-Quoc 1986, planar form), with the total angle
beta = direction + psi, tangent t(beta) = (cos, sin), normal n(beta) = (-sin, cos):

    Gamma1 = r' . t - 1      (axial)
    Gamma2 = r' . n          (shear)
    kappa  = psi'            (curvature)

Stress resultants N = EA Gamma1, V = GA Gamma2, M = EI kappa. Element DOFs are
q = (u1, w1, psi1, u2, w2, psi2).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .section import SectionProperties

__all__ = ["ElementSet", "Strains", "strains", "internal_forces", "tangent", "linear_stiffness"]

# d(theta_mid)/dq: the midpoint rotation is the mean of the nodal rotations.
_DTHETA = np.array([0.0, 0.0, 0.5, 0.0, 0.0, 0.5])
# d(kappa)/dq times h.
_DKAPPA = np.array([0.0, 0.0, -1.0, 0.0, 0.0, 1.0])


@dataclass(frozen=True)
class ElementSet:
    """Reference geometry of a straight mesh: node positions and element lengths."""

    X: np.ndarray  # (nn, 2) reference node positions (x, z), m
    h: np.ndarray  # (ne,) element lengths, m
    direction: float  # rad, undeformed axis angle

    @property
    def n_elements(self) -> int:
        return self.h.size


@dataclass(frozen=True)
class Strains:
    gamma1: np.ndarray  # (ne,) axial strain
    gamma2: np.ndarray  # (ne,) shear strain
    kappa: np.ndarray  # (ne,) curvature, 1/m
    t: np.ndarray  # (ne, 2) cross-section tangent
    n: np.ndarray  # (ne, 2) cross-section normal
    rho1: np.ndarray  # (ne,) r' . t
    rho2: np.ndarray  # (ne,) r' . n


def strains(el: ElementSet, d: np.ndarray) -> Strains:
    """Midpoint strains for nodal DOFs ``d`` (nn, 3) = (u, w, psi)."""
    # r' = t0 + u' with t0 the undeformed axis; strains are formed without the
    # cancellation of (t0 + u').t - 1 so that tiny loads keep full precision:
    # t0.t = cos(psi), t0.n = -sin(psi), cos(psi) - 1 = -2 sin^2(psi / 2).
    du = (d[1:, :2] - d[:-1, :2]) / el.h[:, None]
    psi = 0.5 * (d[1:, 2] + d[:-1, 2])
    beta = el.direction + psi
    c, s = np.cos(beta), np.sin(beta)
    t = np.stack([c, s], axis=1)
    n = np.stack([-s, c], axis=1)
    gamma1 = -2.0 * np.sin(0.5 * psi) ** 2 + np.einsum("ei,ei->e", du, t)
    gamma2 = -np.sin(psi) + np.einsum("ei,ei->e", du, n)
    kappa = (d[1:, 2] - d[:-1, 2]) / el.h
    return Strains(gamma1, gamma2, kappa, t, n, 1.0 + gamma1, gamma2)


def _position_gradient(vec: np.ndarray, h: np.ndarray) -> np.ndarray:
    """d(r' . vec)/dq for every element: (ne, 6) = (-vec/h, 0, vec/h, 0)."""
    g = np.zeros((h.size, 6))
    g[:, 0:2] = -vec / h[:, None]
    g[:, 3:5] = vec / h[:, None]
    return g


def _strain_operators(el: ElementSet, e: Strains) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """B rows: d(Gamma1)/dq, d(Gamma2)/dq, d(kappa)/dq, each (ne, 6)."""
    gt = _position_gradient(e.t, el.h)
    gn = _position_gradient(e.n, el.h)
    b1 = gt + e.rho2[:, None] * _DTHETA  # dGamma1 = dr'.t + (r'.n) dtheta
    b2 = gn - e.rho1[:, None] * _DTHETA  # dGamma2 = dr'.n - (r'.t) dtheta
    b3 = np.broadcast_to(_DKAPPA / el.h[:, None], gt.shape)
    return b1, b2, b3


def internal_forces(el: ElementSet, sec: SectionProperties, d: np.ndarray) -> np.ndarray:
    """Element internal force vectors (ne, 6): h (N B1 + V B2 + M B3)."""
    e = strains(el, d)
    b1, b2, b3 = _strain_operators(el, e)
    N = sec.EA * e.gamma1
    V = sec.GA * e.gamma2
    M = sec.EI * e.kappa
    return el.h[:, None] * (N[:, None] * b1 + V[:, None] * b2 + M[:, None] * b3)


def tangent(el: ElementSet, sec: SectionProperties, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Element internal forces (ne, 6) and consistent tangent matrices (ne, 6, 6)."""
    e = strains(el, d)
    b1, b2, b3 = _strain_operators(el, e)
    N = sec.EA * e.gamma1
    V = sec.GA * e.gamma2
    M = sec.EI * e.kappa
    h = el.h
    f = h[:, None] * (N[:, None] * b1 + V[:, None] * b2 + M[:, None] * b3)
    material = (
        sec.EA * np.einsum("ei,ej->eij", b1, b1)
        + sec.GA * np.einsum("ei,ej->eij", b2, b2)
        + sec.EI * np.einsum("ei,ej->eij", b3, b3)
    )
    # Second variations of the strains (the rotation of t and n with theta):
    #   D(dGamma1) = dr'.n Dth + Dr'.n dth - rho1 dth Dth
    #   D(dGamma2) = -dr'.t Dth - Dr'.t dth - rho2 dth Dth
    gt = _position_gradient(e.t, h)
    gn = _position_gradient(e.n, h)
    tt = np.outer(_DTHETA, _DTHETA)
    g1 = (
        np.einsum("ei,j->eij", gn, _DTHETA)
        + np.einsum("i,ej->eij", _DTHETA, gn)
        - e.rho1[:, None, None] * tt
    )
    g2 = (
        -np.einsum("ei,j->eij", gt, _DTHETA)
        - np.einsum("i,ej->eij", _DTHETA, gt)
        - e.rho2[:, None, None] * tt
    )
    geometric = N[:, None, None] * g1 + V[:, None, None] * g2
    return f, h[:, None, None] * (material + geometric)


def linear_stiffness(el: ElementSet, sec: SectionProperties) -> np.ndarray:
    """Element stiffness matrices (ne, 6, 6) of the linear theory (tangent at d = 0)."""
    zero = np.zeros((el.h.size + 1, 3))
    return tangent(el, sec, zero)[1]
