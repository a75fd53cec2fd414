"""Generalized-alpha time integration (Chung & Hulbert 1993) for M a + C v + f(d) = g.

The balance is enforced at t_{n+1-alpha_f} with inertia at n+1-alpha_m:

    M a_{n+1-am} + C v_{n+1-af} + f_{n+1-af} = g_{n+1-af},    x_{n+1-a} = (1-a) x_{n+1} + a x_n

(internal and external forces averaged as forces), and Newmark's updates

    d_{n+1} = d_n + dt v_n + dt^2 ((1/2 - beta) a_n + beta a_{n+1})
    v_{n+1} = v_n + dt ((1 - gamma) a_n + gamma a_{n+1}).

For a user-set spectral radius rho_inf in [0, 1]: am = (2 rho - 1)/(rho + 1),
af = rho/(rho + 1), gamma = 1/2 - am + af, beta = (1 - am + af)^2 / 4, second-order
accurate, unconditionally stable for linear problems; rho_inf = 1 is the
non-dissipative trapezoidal rule.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["GeneralizedAlpha"]


@dataclass(frozen=True)
class GeneralizedAlpha:
    rho_inf: float

    @property
    def alpha_m(self) -> float:
        return (2.0 * self.rho_inf - 1.0) / (self.rho_inf + 1.0)

    @property
    def alpha_f(self) -> float:
        return self.rho_inf / (self.rho_inf + 1.0)

    @property
    def gamma(self) -> float:
        return 0.5 - self.alpha_m + self.alpha_f

    @property
    def beta(self) -> float:
        return 0.25 * (1.0 - self.alpha_m + self.alpha_f) ** 2

    def kinematics(self, dt, d0, v0, a0, d1):
        """Velocity and acceleration at n+1 from the new displacement ``d1``."""
        b, g = self.beta, self.gamma
        a1 = (d1 - d0 - dt * v0) / (b * dt * dt) - (0.5 / b - 1.0) * a0
        v1 = v0 + dt * ((1.0 - g) * a0 + g * a1)
        return v1, a1

    def coefficients(self, dt) -> tuple[float, float, float]:
        """(c_m, c_c, c_k): d(residual)/d(d_{n+1}) = c_m M + c_c C + c_k K."""
        b, g, am, af = self.beta, self.gamma, self.alpha_m, self.alpha_f
        return (1.0 - am) / (b * dt * dt), (1.0 - af) * g / (b * dt), 1.0 - af
