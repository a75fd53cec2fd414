"""The proven parallel optimum (acc.parallel_proof): its length programme and its design
against brute force over every design, its bound above the brute-force optimum, and a
field whose best design is known in closed form.
"""

import itertools

import numpy as np
import pytest

from acc.parallel_proof import length_programme, prove_parallel
from acc.periodic import limit_cycle_spectrum
from acc.wiring import design_power

F = 15.0
THETA, CPL = -5.0e-3, 2.6e-4


@pytest.mark.parametrize("N,gap", [(1, 1), (2, 1), (2, 3), (3, 2)])
def test_the_length_programme_finds_every_lengths_brute_force_best(N, gap):
    rng = np.random.default_rng(7 * N + gap)
    n = 10
    g = rng.normal(size=(2, n))
    M = length_programme(g, N, gap)
    pairs = [(i, j) for i in range(n) for j in range(i + 1, n)]
    for b in range(2):
        best = np.full(n, -np.inf)
        for m in range(1, N + 1):
            for segs in itertools.combinations(pairs, m):
                if any(s2[0] - s1[1] < gap for s1, s2 in zip(segs, segs[1:], strict=False)):
                    continue
                length = sum(j - i for i, j in segs)
                value = sum(abs(g[b, j] - g[b, i]) for i, j in segs)  # the best polarities
                best[length] = max(best[length], value)
        np.testing.assert_allclose(M[b, 1:], best[1:], atol=1e-12)


def _field(x, seed):
    """Three bending shapes, each with its own periodic, non-harmonic motion (three
    harmonics, random phases): the rotation field of a flutter cycle in miniature."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 4.0 / F, 1.0 / (F * 200))
    Q = np.zeros((x.size, t.size))
    for m in range(3):
        shape = 0.02 / (m + 1) * np.sin((m + 0.6) * np.pi * x * rng.uniform(0.8, 1.6))
        motion = sum(
            rng.normal() / k**1.5 * np.cos(2 * np.pi * k * F * t - rng.uniform(0, 2 * np.pi))
            for k in (1, 2, 3)
        )
        Q += shape[:, None] * motion[None, :]
    return limit_cycle_spectrum(t, x, Q, period=1.0 / F)


def _brute_parallel(spec, x, N, gap):
    best, arg = -np.inf, None
    for m in range(1, N + 1):
        E = np.array(
            [e for e in itertools.combinations(range(x.size), 2 * m)
             if all(e[2 * k + 2] - e[2 * k + 1] >= gap for k in range(m - 1))]
        )  # fmt: skip
        for s in itertools.product((1, -1), repeat=m):
            p, _ = design_power(
                spec, x, CPL, THETA, E[:, 0::2], E[:, 1::2], np.array(s)[None, :], "parallel"
            )
            q = int(np.argmax(p))
            if p[q] > best:
                best, arg = float(p[q]), E[q]
    return best, arg


@pytest.mark.parametrize("seed,N,gap", [(0, 2, 1), (1, 3, 1), (2, 3, 2), (3, 2, 2), (4, 3, 1)])
def test_the_proof_finds_the_brute_force_optimum_and_bounds_it(seed, N, gap):
    x = np.linspace(0.0, 1.0, 13)
    spec = _field(x, seed)
    best, ends = _brute_parallel(spec, x, N, gap)
    proof = prove_parallel(spec, x, CPL, THETA, N, gap, rtol=1e-3)
    # the bound holds for every design; the design is within the tolerance of it
    assert proof.upper_bound_W >= best * (1 - 1e-12)
    assert proof.power_W >= best * (1 - 1e-3)
    assert proof.gap_percent <= 0.1 + 1e-9
    a = np.array(proof.segments)
    p, _ = design_power(
        spec, x, CPL, THETA, a[None, :, 0], a[None, :, 1], a[None, :, 2], "parallel"
    )
    assert float(p[0]) == pytest.approx(proof.power_W, rel=1e-12)
    assert all(
        j2 - i2 >= 1 and i2 - j1 >= gap for (_, j1, _), (i2, j2, _) in zip(a, a[1:], strict=False)
    )


def test_a_tent_is_proven_best_split_at_its_peak_with_opposite_polarities():
    # psi rises to x = 1 and falls back: one range over both flanks cancels. Two
    # segments of opposite polarity over the whole beam but one gap step, in parallel:
    # the sources add to D = 0.02 (2 - 1/20) over L = 2 - 1/20, and the harmonic closed
    # form P = theta^2 w D^2 / (4 c L) is linear in L at a fixed slope: 2 P_flank (1 - 1/40)
    x = np.linspace(0.0, 2.0, 41)
    t = np.arange(0.0, 4.0 / F, 1.0 / (F * 200))
    Q = 0.02 * (1.0 - np.abs(x - 1.0))[:, None] * np.cos(2 * np.pi * F * t)[None, :]
    spec = limit_cycle_spectrum(t, x, Q, period=1.0 / F)
    proof = prove_parallel(spec, x, CPL, THETA, 2, 1, rtol=1e-3)
    flank = THETA**2 * 2 * np.pi * F * 0.02**2 / (4 * CPL)
    (i1, j1, s1), (i2, j2, s2) = proof.segments
    assert s1 == -s2 and j2 - i1 == 40 and i2 - j1 == 1
    assert proof.power_W == pytest.approx(2 * flank * (1 - 1 / 40), rel=2e-3)
    assert proof.gap_percent <= 0.1 + 1e-9


def test_unequal_stations_and_a_bad_N_are_refused():
    x = np.linspace(0.0, 1.0, 13)
    spec = _field(x, 0)
    with pytest.raises(ValueError, match="equally spaced"):
        prove_parallel(spec, x**2, CPL, THETA, 2, 1)
    with pytest.raises(ValueError, match="N: must be a positive integer"):
        prove_parallel(spec, x, CPL, THETA, 0, 1)
