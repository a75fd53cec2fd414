"""acc.two_way_search on a harmonic rotation field whose one-way and two-way powers are
written here in closed form (not from acc's code): the one-way power of a harmonic
rotation difference ``A cos(w t + phi)`` on ``R`` is ``theta^2 w^2 R A^2 / (2 (1 +
u^2))``, ``u = w R C``; the "two-way runs" are an energy balance written out below."""

import math

import numpy as np
import pytest

from acc.periodic import limit_cycle_spectrum
from acc.two_way_search import (
    OneWayField,
    SearchBudget,
    TwoWayOutcome,
    fit_on_loads,
    model_optimum,
    search_two_way,
)

F_HZ, THETA, C_PER_M = 20.0, 2.0e-3, 4.0e-7
OMEGA = 2 * math.pi * F_HZ
X = np.linspace(0.12, 0.70, 117)  # 5 mm stations


def amplitude(x):
    """The complex rotation amplitude Psi(x) of psi = Re(Psi exp(i w t)): a bending
    shape and a travelling part in quadrature, so that long ranges cancel charge."""
    s = (x - X[0]) / (X[-1] - X[0])
    return 0.3 * s**2 + 0.08j * np.sin(3 * math.pi * s)


def one_way_truth(x1, x2, R):
    A = np.abs(amplitude(np.asarray(x2)) - amplitude(np.asarray(x1)))
    u = OMEGA * R * C_PER_M * (x2 - x1)
    return THETA**2 * OMEGA**2 * R * A**2 / (2 * (1 + u**2)), u * u / (1 + u * u)


class Truth:
    """Two-way runs: P2 = P1 (1 - P1 / Pc - sigma g), the flutter dead where that is
    <= 0. Records every design asked for and the run it was to start from."""

    def __init__(self, capacity, sigma):
        self.capacity, self.sigma, self.calls = capacity, sigma, []

    def power(self, x1, x2, R):
        p1, g = one_way_truth(x1, x2, R)
        return np.maximum(p1 * (1 - p1 / self.capacity - self.sigma * g), 0.0)

    def __call__(self, name, x1, x2, R, warm):
        self.calls.append((name, x1, x2, R, warm))
        p = float(self.power(x1, x2, R))
        return TwoWayOutcome(p, True, 0.05 if p > 0 else 0.0, F_HZ if p > 0 else None)


@pytest.fixture(scope="module")
def field():
    t = np.linspace(0.0, 8 / F_HZ, 8 * 64 + 1)
    Q = np.real(amplitude(X)[:, None] * np.exp(1j * OMEGA * t)[None, :])
    return OneWayField(limit_cycle_spectrum(t, X, Q), X, C_PER_M, THETA)


def brute(power, stride=1, loads=400):
    """The best (x1, x2, R, P) over every station pair and a fine log grid of loads."""
    i, j = np.triu_indices(X.size, 1)
    keep = (i % stride == 0) & (j % stride == 0)
    x1, x2 = X[i[keep]], X[j[keep]]
    R = np.geomspace(1e1, 1e7, loads)
    P = power(x1[:, None], x2[:, None], R[None, :])
    a, b = np.unravel_index(int(np.argmax(P)), P.shape)
    return x1[a], x2[a], R[b], P[a, b]


def test_the_one_way_power_is_the_harmonic_closed_form(field):
    # 0.1 %: the spectrum's period comes from the sampled signal (a factor would be 100 %)
    for x1, x2, R in [(0.12, 0.70, 1e4), (0.3, 0.55, 3e5), (0.5, 0.7, 2e3)]:
        assert field.power(x1, x2, R) == pytest.approx(one_way_truth(x1, x2, R)[0], rel=2e-3)


def test_the_short_list_starts_at_the_one_way_optimum_and_keeps_apart(field):
    short = field.short_list(3, 0.02)
    x1, x2, R, P = brute(lambda a, b, r: one_way_truth(a, b, r)[0])
    assert short[0][:2] == pytest.approx((x1, x2), abs=1e-9)
    assert short[0][3] == pytest.approx(P, rel=2e-3)
    assert short[0][2] == pytest.approx(R, rel=0.02)  # the brute grid's step is 3.5 %
    assert len(short) == 3
    for k, (a1, a2, *_) in enumerate(short):
        for b1, b2, *_ in short[:k]:
            assert max(abs(a1 - b1), abs(a2 - b2)) >= 0.02 - 1e-12
    assert [s[3] for s in short] == sorted((s[3] for s in short), reverse=True)


@pytest.mark.parametrize(("capacity_share", "sigma"), [(4.0, 0.2), (1.2, 0.4)])
def test_the_search_finds_the_two_way_optimum(field, capacity_share, sigma):
    """Within 1 % of the brute-force optimum, ends within 10 mm. With the capacity at
    1.2x the one-way optimum's power the two-way optimum is another range than the
    one-way one, which only the range step finds."""
    p1max = field.short_list(1, 0.02)[0][3]
    truth = Truth(capacity_share * p1max, sigma)
    found = search_two_way(field, truth, SearchBudget(runs=40))
    x1, x2, R, P = brute(truth.power)
    best = found.best
    assert best.outcome.power_W == pytest.approx(P, rel=0.01)
    assert abs(best.x1_m - x1) <= 0.010 and abs(best.x2_m - x2) <= 0.010
    assert found.stopped == "done"
    if capacity_share < 2:  # the optimum moved: one-way's best is not two-way's
        one_way = found.short_list[0]
        assert truth.power(*one_way[:3]) < 0.97 * P


def test_the_energy_balance_is_recovered_and_its_optimum_is_the_truths(field):
    p1max = field.short_list(1, 0.02)[0][3]
    truth = Truth(1.5 * p1max, 0.3)
    found = search_two_way(field, truth, SearchBudget(runs=12))
    model = fit_on_loads(found)
    # acc's one-way power is 0.1 % off the closed form (the sampled period)
    assert model.capacity_W == pytest.approx(truth.capacity, rel=5e-3)
    assert model.stiffening == pytest.approx(0.3, abs=5e-3)
    x1, x2, R, P = model_optimum(field, model, stride=2)
    bx1, bx2, bR, bP = brute(truth.power, stride=2)
    assert (x1, x2) == pytest.approx((bx1, bx2), abs=1e-9)
    assert P == pytest.approx(bP, rel=3e-3)  # the load grids differ: 81 against 400
    assert R == pytest.approx(bR, rel=0.2)


def test_the_budget_holds_no_design_runs_twice_and_warm_starts_are_nearest(field):
    truth = Truth(2.0 * field.short_list(1, 0.02)[0][3], 0.2)
    found = search_two_way(
        field,
        truth,
        SearchBudget(runs=7, steps=(0.01, 0.005, 0.0025), load_factors=(1.3, 1.2, 1.1)),
    )
    assert len(found.runs) == len(truth.calls) == 7
    assert found.stopped.startswith("runs spent (7) in the ")
    designs = {(r.x1_m, r.x2_m, round(math.log(r.R_Ohm), 4)) for r in found.runs}
    assert len(designs) == 7
    assert truth.calls[0][4] is None
    for k, (_, x1, x2, R, warm) in enumerate(truth.calls[1:], start=1):
        earlier = found.runs[:k]
        cost = [(abs(r.x1_m - x1) + abs(r.x2_m - x2)) / 0.58 + abs(math.log10(R / r.R_Ohm))
                for r in earlier]  # fmt: skip
        assert warm is earlier[int(np.argmin(cost))]
    assert [r.stage for r in found.runs[:4]] == ["load"] * 4


def test_a_flutter_that_dies_everywhere_ends_the_search_with_no_best(field):
    truth = Truth(1e-12, 0.0)
    found = search_two_way(field, truth, SearchBudget(runs=20))
    assert found.best is None
    assert all(r.stage in ("load", "candidate") for r in found.runs)
    assert all(r.warm_from is None for r in found.runs)  # no dead run is a source
    assert fit_on_loads(found) is None


@pytest.mark.parametrize(("name", "value"), [("runs", 0), ("load_span", 1.0),
                                             ("load_rtol", 1.0), ("steps", ()),
                                             ("load_factors", (1.2,)), ("segment_runs", -1),
                                             ("wired_runs", -1), ("wired_runs", 1.5),
                                             ("wired_runs", True)])  # fmt: skip
def test_a_bad_budget_names_its_field(name, value):
    with pytest.raises(ValueError, match=name):
        SearchBudget(**{name: value})
