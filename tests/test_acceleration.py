"""Interface fixed-point acceleration: IQN-ILS, Aitken, constant relaxation.

Model problems for one coupling step, x~ = H(x):

- linear contraction        H(x) = A x + b, spectral radius of A 0.9;
- strong added mass         H(x) = -M x + b, M SPD with eigenvalues up to 5
  (spectral radius 5: plain and constantly relaxed iterations diverge);
- nonlinear                 H(x) = -M x + 0.1 sin(x) + b.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from beam_solver.coupling import (
    IQNILS,
    Accelerator,
    Aitken,
    ConstantRelaxation,
)

Map = Callable[[np.ndarray], np.ndarray]


# ---------------------------------------------------------------- problems
def spd(n: int, lo: float, hi: float, rng: np.random.Generator) -> np.ndarray:
    """Symmetric positive definite matrix with eigenvalues spread over [lo, hi]."""
    Q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    return (Q * np.linspace(lo, hi, n)) @ Q.T


def contraction(n: int, rho: float, rng: np.random.Generator) -> np.ndarray:
    """Non-symmetric matrix with spectral radius rho."""
    A = rng.standard_normal((n, n))
    return A * (rho / np.max(np.abs(np.linalg.eigvals(A))))


def linear_problem(kind: str, n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    A = contraction(n, 0.9, rng) if kind == "contraction" else -spd(n, 0.5, 5.0, rng)
    return A, rng.standard_normal(n)


def nonlinear_map(M: np.ndarray, b: np.ndarray) -> Map:
    return lambda x: -M @ x + 0.1 * np.sin(x) + b


def run_step(
    acc: Accelerator, H: Map, x0: np.ndarray, max_iterations: int = 200
) -> tuple[np.ndarray, bool, list[np.ndarray]]:
    """One time step as a coupling driver runs it; returns the iterates x_0, x_1, ..."""
    acc.start_step()
    x = np.array(x0, dtype=float)
    iterates = [x.copy()]
    done = False
    for _ in range(max_iterations):
        x_tilde = H(x)
        done = acc.converged(x, x_tilde)
        if done:
            break
        x = acc.update(x, x_tilde)
        iterates.append(x.copy())
    acc.end_step(done)
    return x, done, iterates


def assert_iterates_close(actual: list, desired: list, rtol: float) -> None:
    """Same number of iterates, each within rtol in the 2-norm."""
    assert len(actual) == len(desired)
    for k, (a, d) in enumerate(zip(actual, desired, strict=True)):
        error = np.linalg.norm(a - d)
        assert error <= rtol * np.linalg.norm(d), f"iterate {k}: |a - d| = {error:.2e}"


def drifting_loads(n: int, steps: int, seed: int) -> list[np.ndarray]:
    """b(t) changing slowly from step to step."""
    b0, b1, b2 = np.random.default_rng(seed).standard_normal((3, n))
    t = 0.05 * np.arange(steps)
    return [b0 + np.sin(tk) * b1 + 0.3 * np.cos(2.0 * tk) * b2 for tk in t]


# ------------------------------------------------------ linear: convergence
@pytest.mark.parametrize("kind", ["contraction", "added_mass"])
def test_iqnils_exact_within_n_plus_1_iterations(kind: str) -> None:
    # Linear H: IQN-ILS is equivalent to GMRES (Haelterman et al. 2009), so with no
    # column filtered the n columns after n + 1 evaluations span R^n and x_{n+1} is exact.
    n = 12
    A, b = linear_problem(kind, n, seed=1)
    x_exact = np.linalg.solve(np.eye(n) - A, b)
    acc = IQNILS(omega0=0.1, reuse=0, eps=1e-8, tol=1e-10)
    _, done, iterates = run_step(acc, lambda x: A @ x + b, np.zeros(n))
    assert done
    # premise of the bound: no column filtered but those beyond the n that fit
    assert acc.stats.columns_filtered <= max(0, acc.stats.iterations - 1 - n)
    errors = [np.linalg.norm(x - x_exact) / np.linalg.norm(x_exact) for x in iterates]
    first_exact = next(k for k, e in enumerate(errors) if e < 1e-9)
    assert first_exact <= n + 1
    assert acc.stats.iterations <= n + 2  # x_{n+1} is evaluated and accepted
    np.testing.assert_allclose(iterates[-1], x_exact, rtol=1e-9, atol=0)


@pytest.mark.parametrize("omega", [1.0, 0.5])
def test_constant_relaxation_diverges_with_strong_added_mass(omega: float) -> None:
    # I - omega (I + M) has eigenvalues down to 1 - 6 omega: |.| >= 2 for omega >= 0.5.
    n = 12
    A, b = linear_problem("added_mass", n, seed=1)
    acc = ConstantRelaxation(omega, tol=1e-10)
    _, done, _ = run_step(acc, lambda x: A @ x + b, np.zeros(n), max_iterations=40)
    norms = acc.stats.residual_norms
    assert not done
    assert norms[-1] > 1e6 * norms[0]


@pytest.mark.parametrize("kind", ["contraction", "added_mass"])
def test_aitken_converges_on_linear_problems(kind: str) -> None:
    # Measured: 25 iterations (added mass), 128 (contraction).
    n = 12
    A, b = linear_problem(kind, n, seed=1)
    x_exact = np.linalg.solve(np.eye(n) - A, b)
    acc = Aitken(omega0=0.1, omega_max=1.0, tol=1e-10)
    x, done, _ = run_step(acc, lambda x: A @ x + b, np.zeros(n), max_iterations=400)
    assert done
    np.testing.assert_allclose(x, x_exact, rtol=1e-8)


def test_aitken_step_start_and_irons_tuck_factor() -> None:
    n = 8
    A, b = linear_problem("added_mass", n, seed=3)
    H = lambda x: A @ x + b  # noqa: E731
    omega0 = 0.05
    acc = Aitken(omega0=omega0, omega_max=1.0, tol=1e-12)
    acc.start_step()
    x0 = np.zeros(n)
    x1 = acc.update(x0, H(x0))
    np.testing.assert_array_equal(x1, omega0 * H(x0))  # first iteration: omega0
    r0, r1 = H(x0) - x0, H(x1) - x1
    x2 = acc.update(x1, H(x1))
    omega1 = -omega0 * (r0 @ (r1 - r0)) / ((r1 - r0) @ (r1 - r0))
    assert abs(omega1) > omega0  # premise: the reset below matters
    assert acc.stats.omega == pytest.approx(omega1, rel=1e-12)
    np.testing.assert_allclose(x2, x1 + omega1 * r1, rtol=1e-12)
    acc.end_step(False)
    # the next step starts from sign(omega) min(omega0, |omega|)
    acc.start_step()
    acc.update(x0, H(x0))
    assert acc.stats.omega == np.copysign(omega0, omega1)


# ------------------------------------------------------------------- reuse
def test_reuse_of_past_steps_lowers_iteration_count() -> None:
    # Measured (n = 60, 30 steps, mean over steps 5..29): reuse 0: 21.6 iterations,
    # reuse 8: 3.4.
    n, steps = 60, 30
    M = spd(n, 0.1, 5.0, np.random.default_rng(2))
    mean = {}
    for reuse in (0, 8):
        acc = IQNILS(omega0=0.1, reuse=reuse, tol=1e-8)
        x = np.zeros(n)
        iterations = []
        for b in drifting_loads(n, steps, seed=2):
            x, done, _ = run_step(acc, lambda x, b=b: -M @ x + b, x)
            assert done
            iterations.append(acc.stats.iterations)
        mean[reuse] = float(np.mean(iterations[5:]))
    assert mean[0] > 15.0
    assert mean[8] < 0.3 * mean[0]


def test_reuse_window_and_unconverged_steps() -> None:
    n = 80
    A, _ = linear_problem("added_mass", n, seed=4)
    loads = drifting_loads(n, 6, seed=4)
    acc = IQNILS(omega0=0.1, reuse=2, eps=1e-10, tol=1e-6)
    added = []  # columns added per converged step
    x = np.zeros(n)
    for b in loads[:4]:
        x, done, _ = run_step(acc, lambda x, b=b: A @ x + b, x)
        assert done and acc.stats.columns_filtered == 0
        added.append(acc.stats.iterations - 1)
        assert acc.stats.columns_stored == sum(added[-2:])  # this step and the one before
    # an unconverged step leaves the reused columns as they were
    before = acc.stats.columns_stored
    run_step(acc, lambda x: A @ x + loads[4], x, max_iterations=3)
    assert acc.stats.converged is False
    assert acc.stats.columns_stored == before


def test_min_columns_relaxes_until_enough_columns() -> None:
    n = 10
    A, b = linear_problem("added_mass", n, seed=5)
    acc = IQNILS(omega0=0.2, reuse=0, min_columns=3)
    acc.start_step()
    x = np.zeros(n)
    for k in range(5):
        x_tilde = A @ x + b
        x_next = acc.update(x, x_tilde)
        if k < 3:
            assert acc.stats.omega == 0.2 and acc.stats.columns_used == 0
            np.testing.assert_allclose(x_next, x + 0.2 * (x_tilde - x))
        else:
            assert acc.stats.omega is None and acc.stats.columns_used == k
        x = x_next


# ------------------------------------------------------------------ filters
@pytest.mark.parametrize("filter_name", ["QR1", "QR2"])
def test_duplicate_columns_are_filtered(filter_name: str) -> None:
    rng = np.random.default_rng(6)
    n = 20
    pairs = [(rng.standard_normal(n), rng.standard_normal(n)) for _ in range(2)]
    acc = IQNILS(omega0=0.1, reuse=2, filter=filter_name)
    acc.start_step()
    for k in range(8):  # pairs 0, 1, 0, 1, ...: every column is +-(r_1 - r_0)
        x_next = acc.update(*pairs[k % 2])
        assert np.all(np.isfinite(x_next))
        assert acc.stats.columns_stored <= 1
    assert acc.stats.columns_filtered == 6  # 7 columns, the newest one kept
    acc.end_step(True)
    # the same again in a new step: the duplicates of the reused column go as well
    acc.start_step()
    for k in range(4):
        assert np.all(np.isfinite(acc.update(*pairs[k % 2])))
    assert acc.stats.columns_stored == 1
    assert acc.stats.columns_filtered == 3


def test_qr2_tests_the_column_that_moves_into_a_deleted_place() -> None:
    # Columns a = u + 0.05 p and b = u + 0.05 q (p, q, u orthonormal): b keeps
    # 0.05 sqrt(2) > eps of itself against a; the newest column u leaves a and then
    # b only 0.05 < eps: both must go, b after moving into the place of a.
    u, p, q = np.eye(5)[:3]
    a, b = u + 0.05 * p, u + 0.05 * q
    acc = IQNILS(eps=0.06)
    acc.start_step()
    residuals = np.cumsum([np.zeros(5), b, a, u], axis=0)  # columns b, then a, then u
    for r in residuals[:3]:
        acc.update(np.zeros(5), r)
    assert acc.stats.columns_stored == 2
    acc.converged(np.zeros(5), residuals[3])  # one filter pass, on insertion
    assert acc.stats.columns_stored == 1
    assert acc.stats.columns_filtered == 2


def test_zero_column_is_not_stored() -> None:
    rng = np.random.default_rng(7)
    n = 15
    x, x_tilde, shift = rng.standard_normal((3, n))
    acc = IQNILS()
    acc.start_step()
    acc.update(x, x_tilde)
    acc.update(x + shift, x_tilde + shift)  # same residual: V column 0, W column not
    assert acc.stats.columns_stored == 0
    assert acc.stats.columns_filtered == 1
    assert acc.stats.omega == acc.omega0  # no column: relaxation


def test_columns_never_exceed_unknowns() -> None:
    n = 3
    M = spd(n, 0.5, 5.0, np.random.default_rng(8))
    acc = IQNILS(omega0=0.1, reuse=8, eps=1e-6, tol=1e-12)
    x = np.zeros(n)
    for b in drifting_loads(n, 10, seed=8):
        x, done, _ = run_step(acc, nonlinear_map(M, b), x)
        assert done
        assert acc.stats.columns_stored <= n


class ReferenceIQNILS:
    """Plain IQN-ILS with QR2 filter: column lists, Gram-Schmidt, numpy lstsq."""

    def __init__(self, omega0: float, reuse: int, eps: float, tol: float) -> None:
        self.omega0, self.reuse, self.eps, self.tol = omega0, reuse, eps, tol
        self.past: list[list[tuple[np.ndarray, np.ndarray]]] = []  # newest step first

    def _filtered(self, groups: list[list[tuple[np.ndarray, np.ndarray]]]) -> list:
        kept, basis = [], []
        for group in groups:
            survivors = []
            for column in group:
                u = column[0].copy()
                for _ in range(2):
                    for q in basis:
                        u -= (q @ u) * q
                if kept and np.linalg.norm(u) < self.eps * np.linalg.norm(column[0]):
                    continue  # dropped for good, as in preCICE
                survivors.append(column)
                kept.append(column)
                basis.append(u / np.linalg.norm(u))
            group[:] = survivors
        return kept

    def run_step(self, H: Map, x0: np.ndarray) -> list[np.ndarray]:
        current: list[tuple[np.ndarray, np.ndarray]] = []
        x, previous, iterates, done = x0.copy(), None, [x0.copy()], False
        for _ in range(200):
            x_tilde = H(x)
            r = x_tilde - x
            if previous is not None:
                current.insert(0, (r - previous[0], x_tilde - previous[1]))
            previous = (r, x_tilde)
            if np.linalg.norm(r) <= self.tol * np.linalg.norm(x_tilde):
                done = True
                break
            kept = self._filtered([current, *self.past])
            if not kept:
                x = x + self.omega0 * r
            else:
                V = np.column_stack([v for v, _ in kept])
                W = np.column_stack([w for _, w in kept])
                x = x_tilde + W @ np.linalg.lstsq(V, -r, rcond=None)[0]
            iterates.append(x.copy())
        if done:
            self.past = [current, *self.past][: self.reuse]
        return iterates


def test_matches_reference_implementation() -> None:
    n = 40
    M = spd(n, 0.2, 5.0, np.random.default_rng(9))
    reference = ReferenceIQNILS(omega0=0.1, reuse=3, eps=1e-2, tol=1e-8)
    acc = IQNILS(omega0=0.1, reuse=3, eps=1e-2, tol=1e-8)
    x = np.zeros(n)
    filtered = 0
    for b in drifting_loads(n, 8, seed=9):
        H = nonlinear_map(M, b)
        expected = reference.run_step(H, x)
        x, done, iterates = run_step(acc, H, x)
        assert done
        filtered += acc.stats.columns_filtered
        # Measured up to 1e-7: lstsq (SVD) against QR of ill-conditioned secant columns.
        assert_iterates_close(iterates, expected, rtol=1e-6)
    assert filtered > 0  # the filter did act in this sequence


@pytest.mark.parametrize("filter_name", ["QR1", "QR2"])
def test_qr_update_and_recompute_agree(filter_name: str) -> None:
    # The least-squares problems of a Krylov-like column set are ill conditioned, so
    # the two factorisations differ by more than round-off: measured up to 1e-8
    # relative in the iterates with QR2. QR1 decisions near its limit then differ,
    # and with them the iteration paths; the converged solutions do not.
    n = 30
    M = spd(n, 0.2, 5.0, np.random.default_rng(10))
    eps = 1e-2 if filter_name == "QR2" else 1e-6
    runs: dict[str, list[list[np.ndarray]]] = {}
    for qr in ("update", "recompute"):
        acc = IQNILS(omega0=0.1, reuse=4, filter=filter_name, eps=eps, qr=qr, tol=1e-8)
        x, steps = np.zeros(n), []
        for b in drifting_loads(n, 8, seed=10):
            x, done, iterates = run_step(acc, nonlinear_map(M, b), x)
            assert done
            steps.append(iterates)
        runs[qr] = steps
    for updated, recomputed in zip(runs["update"], runs["recompute"], strict=True):
        assert_iterates_close(updated[-1:], recomputed[-1:], rtol=1e-7)
        if filter_name == "QR2":
            assert_iterates_close(updated, recomputed, rtol=1e-6)


# ---------------------------------------------------------------- nonlinear
@pytest.mark.parametrize("qr", ["update", "recompute"])
def test_nonlinear_problem_converges_to_1e_10(qr: str) -> None:
    n = 30
    M = spd(n, 0.5, 5.0, np.random.default_rng(11))
    b = np.random.default_rng(12).standard_normal(n)
    H = nonlinear_map(M, b)
    acc = IQNILS(omega0=0.1, reuse=0, qr=qr, tol=1e-10)
    x, done, _ = run_step(acc, H, np.zeros(n), max_iterations=100)
    assert done
    assert np.linalg.norm(H(x) - x) <= 1e-10 * np.linalg.norm(H(x))
    assert acc.stats.iterations < 60


# ------------------------------------------------------------ checkpointing
def make(kind: str) -> Accelerator:
    if kind == "IQN-ILS":
        return IQNILS(omega0=0.1, reuse=2, tol=1e-9)
    if kind == "Aitken":
        return Aitken(omega0=0.2, omega_max=1.0, tol=1e-9)
    return ConstantRelaxation(0.1, tol=1e-3)


@pytest.mark.parametrize("kind", ["IQN-ILS", "Aitken", "constant"])
@pytest.mark.parametrize("mid_step", [False, True])
def test_restored_accelerator_continues_bit_identically(
    kind: str, mid_step: bool, tmp_path
) -> None:
    n = 25
    M = spd(n, 0.2, 0.9, np.random.default_rng(13))  # spectral radius < 1 for relaxation
    loads = drifting_loads(n, 7, seed=13)
    acc = make(kind)
    x = np.zeros(n)
    for b in loads[:4]:
        x, _, _ = run_step(acc, nonlinear_map(M, b), x)
    H = nonlinear_map(M, loads[4])
    if mid_step:  # checkpoint after two iterations of step 4
        acc.start_step()
        for _ in range(2):
            x = acc.update(x, H(x))
    state = acc.state()
    np.savez(tmp_path / "acc.npz", **state)

    def finish(a: Accelerator, x: np.ndarray) -> list[np.ndarray]:
        out = []
        if mid_step:
            for _ in range(30):
                x_tilde = H(x)
                if a.converged(x, x_tilde):
                    break
                x = a.update(x, x_tilde)
                out.append(x)
            a.end_step(True)
        else:
            x, _, its = run_step(a, H, x)
            out += its
        for b in loads[5:]:
            x, _, its = run_step(a, nonlinear_map(M, b), x)
            out += its
        return out

    x_checkpoint = x.copy()
    uninterrupted = finish(acc, x)
    with np.load(tmp_path / "acc.npz", allow_pickle=False) as stored:
        from_file = Accelerator.from_state(dict(stored))
    from_memory = make(kind)
    from_memory.restore(state)  # `state` must not alias the original's arrays
    for restored in (from_file, from_memory):
        resumed = finish(restored, x_checkpoint)
        assert len(resumed) == len(uninterrupted)
        for a, b in zip(resumed, uninterrupted, strict=True):
            np.testing.assert_array_equal(a, b)
        assert restored.stats == acc.stats


def test_restore_rejects_other_kind_or_settings() -> None:
    state = IQNILS(reuse=8, eps=1e-2).state()
    with pytest.raises(ValueError, match="reuse: stored 8.*eps: stored 0.01"):
        IQNILS(reuse=4, eps=1e-3).restore(state)
    with pytest.raises(ValueError, match="'IQN-ILS' accelerator, not 'Aitken'"):
        Aitken().restore(state)


# ---------------------------------------------------- criterion and checks
def test_convergence_criterion_relative_with_absolute_floor() -> None:
    acc = IQNILS(tol=1e-5, atol=1e-12)
    acc.start_step()
    x_tilde = np.array([3.0, 4.0])  # norm 5
    assert acc.converged(x_tilde + np.array([0.0, 0.9 * 5e-5]), x_tilde)
    assert not acc.converged(x_tilde + np.array([0.0, 1.1 * 5e-5]), x_tilde)
    # x_tilde = 0: the relative test cannot pass, the floor decides
    assert acc.converged(np.full(2, 1e-13), np.zeros(2))
    assert not acc.converged(np.full(2, 1e-9), np.zeros(2))
    assert acc.stats.iterations == 4
    assert acc.stats.relative_residuals[-1] == np.inf


def test_same_pair_counts_once() -> None:
    acc = IQNILS()
    acc.start_step()
    x, x_tilde = np.zeros(4), np.ones(4)
    assert not acc.converged(x, x_tilde)
    first = acc.update(x, x_tilde)
    np.testing.assert_array_equal(acc.update(x, x_tilde), first)
    assert acc.stats.iterations == 1
    assert acc.stats.residual_norms == (2.0,)


def test_non_finite_input_names_the_iteration() -> None:
    acc = IQNILS()
    acc.start_step()
    acc.update(np.zeros(5), np.ones(5))
    acc.update(np.ones(5), 2.0 * np.ones(5))
    bad = np.ones(5)
    bad[3] = np.nan
    with pytest.raises(
        ValueError, match=r"x_tilde has 1 non-finite.*index 3.*iteration 2 of time step 0"
    ):
        acc.update(np.ones(5), bad)
    with pytest.raises(ValueError, match="x has 1 non-finite"):
        acc.converged(bad, np.ones(5))


def test_shape_changes_raise() -> None:
    acc = IQNILS()
    acc.start_step()
    acc.update(np.zeros(6), np.ones(6))
    with pytest.raises(ValueError, match=r"shape changed from \(6,\) to \(7,\)"):
        acc.update(np.zeros(7), np.ones(7))
    with pytest.raises(ValueError, match="x_tilde has shape"):
        acc.update(np.zeros(6), np.ones(5))
    acc.end_step(False)
    acc.start_step()  # the shape holds across steps
    with pytest.raises(ValueError, match="shape changed"):
        acc.converged(np.zeros((2, 3)), np.ones((2, 3)))


def test_interface_of_any_shape_is_one_vector() -> None:
    n = 12
    A, b = linear_problem("added_mass", n, seed=14)
    flat, shaped = IQNILS(reuse=0), IQNILS(reuse=0)
    flat.start_step()
    shaped.start_step()
    x = np.zeros(n)
    for _ in range(6):
        x_next = flat.update(x, A @ x + b)
        y = shaped.update(x.reshape(4, 3), (A @ x + b).reshape(4, 3))
        assert y.shape == (4, 3)
        np.testing.assert_array_equal(y.reshape(-1), x_next)
        x = x_next


def test_life_cycle_errors() -> None:
    acc = Aitken()
    with pytest.raises(RuntimeError, match="no time step is open"):
        acc.update(np.zeros(2), np.ones(2))
    acc.start_step()
    with pytest.raises(RuntimeError, match="time step 0 was not ended"):
        acc.start_step()
    acc.end_step(True)
    with pytest.raises(RuntimeError, match="no time step is open"):
        acc.end_step(True)


def test_invalid_settings_are_reported_together() -> None:
    with pytest.raises(ValueError) as info:
        IQNILS(omega0=-1.0, reuse=-2, filter="QR3", eps=2.0)  # type: ignore[arg-type]
    message = str(info.value)
    for name in ("omega0", "reuse", "filter", "eps"):
        assert name in message
