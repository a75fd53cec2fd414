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


@dataclass(frozen=True)
class ElementSet:
    """Reference geometry of a straight mesh: node positions and element lengths."""

    X: np.ndarray  # (nn, 2) reference node positions (x, z), m
    h: np.ndarray  # (ne,) element lengths, m
    direction: float  # rad, undeformed axis angle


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
    dux = (d[1:, 0] - d[:-1, 0]) / el.h
    duz = (d[1:, 1] - d[:-1, 1]) / el.h
    psi = 0.5 * (d[1:, 2] + d[:-1, 2])
    beta = el.direction + psi
    c, s = np.cos(beta), np.sin(beta)
    gamma1 = -2.0 * np.sin(0.5 * psi) ** 2 + dux * c + duz * s
    gamma2 = -np.sin(psi) - dux * s + duz * c
    kappa = (d[1:, 2] - d[:-1, 2]) / el.h
    t = np.stack([c, s], axis=1)
    n = np.stack([-s, c], axis=1)
    return Strains(gamma1, gamma2, kappa, t, n, 1.0 + gamma1, gamma2)


def _strain_operator(el: ElementSet, e: Strains) -> np.ndarray:
    """B (ne, 3, 6): rows d(Gamma1)/dq, d(Gamma2)/dq, d(kappa)/dq.

    dGamma1 = dr'.t + (r'.n) dtheta,  dGamma2 = dr'.n - (r'.t) dtheta,
    with dr' = (dr2 - dr1) / h and dtheta = (dpsi1 + dpsi2) / 2.
    """
    ih = 1.0 / el.h
    c, s = e.t[:, 0] * ih, e.t[:, 1] * ih
    B = np.zeros((el.h.size, 3, 6))
    B[:, 0, 0], B[:, 0, 1], B[:, 0, 3], B[:, 0, 4] = -c, -s, c, s
    B[:, 0, 2] = B[:, 0, 5] = 0.5 * e.rho2
    B[:, 1, 0], B[:, 1, 1], B[:, 1, 3], B[:, 1, 4] = s, -c, -s, c
    B[:, 1, 2] = B[:, 1, 5] = -0.5 * e.rho1
    B[:, 2, 2], B[:, 2, 5] = -ih, ih
    return B


def _resultants(sec: SectionProperties, e: Strains) -> np.ndarray:
    """(N, V, M) per element, (ne, 3)."""
    return np.stack([sec.EA * e.gamma1, sec.GA * e.gamma2, sec.EI * e.kappa], axis=1)


def internal_forces(el: ElementSet, sec: SectionProperties, d: np.ndarray) -> np.ndarray:
    """Element internal force vectors (ne, 6): h B^T (N, V, M)."""
    e = strains(el, d)
    B = _strain_operator(el, e)
    S = _resultants(sec, e)
    return el.h[:, None] * np.matmul(S[:, None, :], B)[:, 0, :]


def tangent(el: ElementSet, sec: SectionProperties, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Element internal forces (ne, 6) and consistent tangent matrices (ne, 6, 6).

    K = h (B^T D B + G) with D = diag(EA, GA, EI) and the geometric part from the
    second variations of the strains (t and n turn with theta):
        D(dGamma1) = dr'.n Dth + Dr'.n dth - rho1 dth Dth
        D(dGamma2) = -dr'.t Dth - Dr'.t dth - rho2 dth Dth
    so G = w (x) dth + dth (x) w - (N rho1 + V rho2) dth (x) dth, w = N dr'.n/dq - V dr'.t/dq.
    """
    e = strains(el, d)
    B = _strain_operator(el, e)
    S = _resultants(sec, e)
    h = el.h
    f = h[:, None] * np.matmul(S[:, None, :], B)[:, 0, :]
    stiff = np.array([sec.EA, sec.GA, sec.EI])
    K = np.matmul(B.transpose(0, 2, 1) * stiff[None, None, :], B)
    N, V = S[:, 0], S[:, 1]
    ih = 1.0 / h
    # w has translation entries only: N n/h - V t/h (with signs for nodes 1 and 2)
    wx = (-N * e.n[:, 0] + V * e.t[:, 0]) * ih
    wz = (-N * e.n[:, 1] + V * e.t[:, 1]) * ih
    w = np.zeros((h.size, 6))
    w[:, 0], w[:, 1], w[:, 3], w[:, 4] = wx, wz, -wx, -wz
    # dth has 0.5 at the two rotation DOFs (2 and 5)
    for j in (2, 5):
        K[:, :, j] += 0.5 * w
        K[:, j, :] += 0.5 * w
    corner = -0.25 * (N * e.rho1 + V * e.rho2)
    K[:, 2, 2] += corner
    K[:, 2, 5] += corner
    K[:, 5, 2] += corner
    K[:, 5, 5] += corner
    return f, h[:, None, None] * K


def linear_stiffness(el: ElementSet, sec: SectionProperties) -> np.ndarray:
    """Element stiffness matrices (ne, 6, 6) of the linear theory (tangent at d = 0)."""
    zero = np.zeros((el.h.size + 1, 3))
    return tangent(el, sec, zero)[1]
