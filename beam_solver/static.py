"""Static equilibrium f(d) = lambda g under load stepping, Newton at each increment.

An increment whose Newton iteration fails is retried in halves (up to
``MAX_CUTS`` times) before the solve gives up, so a user's ``static.steps`` is
the output resolution, not a robustness knob.
"""

from __future__ import annotations

import numpy as np

from .assembly import increment_ratio, solve_banded
from .dynamics import NewtonError
from .model import BeamModel

__all__ = ["solve_static", "MAX_CUTS"]

MAX_CUTS = 8


def _newton(model, d, g, tolerance, max_iterations):
    """Newton from ``d`` for f(d) = g; returns (d, iterations) or (None, residual)."""
    d = d.copy()
    ref = max(float(np.linalg.norm(g[3:])), 1e-30)
    res = np.inf
    for it in range(1, max_iterations + 1):
        f, kb = model.internal(d)
        r = f - g
        res = float(np.linalg.norm(r[3:])) / ref
        if res <= tolerance:
            return d, it - 1
        dd = solve_banded(kb[:, 3:], -r[3:])
        if not np.all(np.isfinite(dd)):
            return None, np.inf
        d[3:] += dd
        if not model.geometrically_exact:  # linear theory: one solve is exact
            return d, it
        if increment_ratio(dd, d[3:], model.length) <= tolerance:
            return d, it
    return None, res


def solve_static(
    model: BeamModel,
    load: np.ndarray,
    steps: int,
    tolerance: float = 1e-10,
    max_iterations: int = 30,
    d0: np.ndarray | None = None,
    progress=None,
) -> tuple[np.ndarray, np.ndarray, list[int]]:
    """Equilibrium path under ``load`` (n_dofs,) applied in ``steps`` equal increments.

    Returns load factors (steps,), DOFs (steps, n_dofs) at each increment, and the
    Newton iterations of each increment. Raises :class:`NewtonError` with the
    increment, the residual reached and what to try when Newton fails.
    """
    d = np.zeros(model.n_dofs) if d0 is None else np.array(d0, dtype=float)
    factors = np.arange(1, steps + 1) / steps
    path = np.empty((steps, model.n_dofs))
    iterations = []
    lf_done = 0.0
    for k, lf in enumerate(factors):
        total = 0
        while lf_done < lf:
            span = lf - lf_done
            for _cut in range(MAX_CUTS + 1):
                trial, info = _newton(model, d, (lf_done + span) * load, tolerance, max_iterations)
                if trial is not None:
                    break
                span *= 0.5
            else:
                raise NewtonError(
                    f"static increment {k + 1}/{steps} (load factor {lf_done + span:.4g}): "
                    f"Newton did not converge in {max_iterations} iterations even after "
                    f"{MAX_CUTS} halvings of the increment, relative residual {info:.3e} > "
                    f"{tolerance:.1e}. Try more static.steps or more newton.max_iterations."
                )
            d = trial
            lf_done = lf if span == lf - lf_done else lf_done + span
            total += info
        path[k] = d
        iterations.append(total)
        if progress is not None:
            progress.update(1)
    return factors, path, iterations
