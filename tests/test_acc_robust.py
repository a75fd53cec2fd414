"""One design for every condition, against conditions whose common optimum is known.

psi(x, t) = k h_a(x) sin(w t) with h_a rising linearly to x = a and flat beyond: the
harmonic power of [x1, x2] at its best load is theta^2 w (delta psi)^2 / (4 C_p), with
C_p proportional to x2 - x1, so on [0, x] it goes as x for x <= a and as a^2 / x beyond.
Two such conditions (a1 < a2): the worst case is best at [0, a1] (condition 2 then
loses 1 - a1 / a2), the mean at [0, a2]; each condition alone is best at [0, a], at the
load 1 / (w C_p) (continuous: exact).
"""

import numpy as np
import pytest

from acc import PsiRecord
from acc.robust import robust_design

X0, L = 0.12, 0.58
X = np.linspace(X0, X0 + L, 59)  # every 0.01 m
F = 20.0
T = np.arange(0.0, 0.5, 1.0 / (F * 200))  # linear between samples: amplitude -0.01 %
THETA, C = -0.005, 2.0e-6  # N m/V, F/m


def _record(a: float) -> PsiRecord:
    shape = np.minimum(X - X0, a) / L
    Q = 0.2 * shape[:, None] * np.sin(2 * np.pi * F * T)[None, :]
    return PsiRecord(path=f"a={a}", t=T, x=X, Q=Q, x_source="axial", theta=THETA, c=C, R=5e4)


def _rows(goal, rows, objective="power"):
    return [r for r in rows if r["goal"] == goal and r["objective"] == objective]


def test_the_worst_case_and_the_mean_choose_the_known_ranges():
    a1, a2 = 0.18, 0.36  # grid steps of 0.02 m
    rows = robust_design({"short": _record(a1), "long": _record(a2)})
    worst, mean = _rows("worst_case", rows), _rows("mean", rows)
    assert (worst[0]["x1_m"], worst[0]["x2_m"]) == pytest.approx((X0, X0 + a1))
    assert (mean[0]["x1_m"], mean[0]["x2_m"]) == pytest.approx((X0, X0 + a2))
    loss = {r["condition"]: r["loss_percent"] for r in worst}
    assert loss["short"] == pytest.approx(0.0, abs=1e-6)
    assert loss["long"] == pytest.approx(100 * (1 - a1 / a2), abs=0.05)
    # the load is continuous: the chosen range's best, 1 / (w C_p)
    assert worst[0]["R_Ohm"] == pytest.approx(1.0 / (2 * np.pi * F * C * a1), rel=2e-4)
    assert mean[0]["R_Ohm"] == pytest.approx(1.0 / (2 * np.pi * F * C * a2), rel=2e-4)
    # and the power the closed form gives: theta^2 w (0.2 a / L)^2 / (4 C a)
    own = {r["condition"]: r["own_best"] for r in worst}
    w = 2 * np.pi * F
    for name, a in (("short", a1), ("long", a2)):
        assert own[name] == pytest.approx(THETA**2 * w * (0.2 * a / L) ** 2 / (4 * C * a), rel=1e-3)


def test_one_condition_is_its_own_robust_design_and_a_still_one_is_left_out():
    still = _record(0.3)
    still.Q[:] = 0.0  # no motion: no limit cycle, no condition to serve
    rows = robust_design({"only": _record(0.24), "still": still})
    assert {r["condition"] for r in rows} == {"only"}
    assert all(r["loss_percent"] == pytest.approx(0.0, abs=1e-9) for r in rows)
    power = _rows("worst_case", rows)
    assert (power[0]["x1_m"], power[0]["x2_m"]) == pytest.approx((X0, X0 + 0.24))
    assert {r["objective"] for r in rows} == {"power", "voltage"}
    assert robust_design({}) == []
