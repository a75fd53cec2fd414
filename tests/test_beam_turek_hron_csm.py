"""The Turek-Hron flag as our beam against the benchmark's 2D-solid structure tests.

The flag (0.35 x 0.02 m, root on the cylinder) is a beam with the plane-strain modulus
E / (1 - nu^2), clamped at the root's centre. How close a beam comes to the 2D solid
(CSM1-3) is the structural part of the FSI benchmark's gap.
"""

import math

import numpy as np
import pytest
from reference import TUREK_HRON_CSM

from beam_solver.run import run_dynamic, run_static
from peh_scene import parse_scene

ROOT = 0.2 + math.sqrt(0.05**2 - 0.01**2)  # flag root on the cylinder, centre line
LENGTH = 0.6 - ROOT  # to point A


def flag(E: float, **extra):
    substrate = {"E": E / (1 - 0.4**2), "nu": 0.4, "rho": 1000.0, "thickness": 0.02}
    return parse_scene(
        {
            "beam": {
                "length": LENGTH,
                "clamp": [ROOT, 0.2],
                "elements": 70,
                "layers": {"substrate": substrate, "piezo": None},
            },
            "loads": {"gravity": [0.0, -2.0]},
            **extra,
        }
    )


@pytest.mark.parametrize("name", ["CSM1", "CSM2"])
def test_static_deflection_under_gravity(name):
    ref = TUREK_HRON_CSM[name]
    res = run_static(flag(ref["E"], static={"steps": 10}), progress=False)
    ux, uy = res.x[-1, -1] - 0.6, res.z[-1, -1] - 0.2
    # measured: CSM1 +1.2 % (ux), +0.7 % (uy); CSM2 +1.3 %, +0.8 %: the beam is a little
    # softer than the solid, whose root is clamped along the whole cylinder arc
    assert uy == pytest.approx(ref["uy"], rel=0.015)
    assert ux == pytest.approx(ref["ux"], rel=0.02)


def test_free_oscillation_under_sudden_gravity():
    ref = TUREK_HRON_CSM["CSM3"]
    res = run_dynamic(flag(ref["E"], time={"dt": 2e-3, "end": 4.0, "rho_inf": 1.0}), False)
    uy, ux, t = res.z[:, -1] - 0.2, res.x[:, -1] - 0.6, res.t
    mean, amp = 0.5 * (uy.max() + uy.min()), 0.5 * (uy.max() - uy.min())
    m = uy - mean
    up = np.flatnonzero((m[:-1] < 0) & (m[1:] >= 0))
    t_up = t[up] - m[up] * (t[up + 1] - t[up]) / (m[up + 1] - m[up])
    frequency = (t_up.size - 1) / (t_up[-1] - t_up[0])
    # measured: frequency -0.8 %, uy amplitude +0.3 %, uy mean +2.7 %, ux +3.6 % (the
    # benchmark's scheme damps a little: its oscillation does not come back to zero)
    assert frequency == pytest.approx(ref["frequency"], rel=0.015)
    assert amp == pytest.approx(ref["uy"][1], rel=0.01)
    assert mean == pytest.approx(ref["uy"][0], rel=0.04)
    assert 0.5 * (ux.max() - ux.min()) == pytest.approx(ref["ux"][1], rel=0.05)
