"""One-way voltage from a beam_solver record against the solver's own circuit.

A short base-excited bimorph (0.1 m, first mode near 30 Hz) is driven at 3 Hz, far
below resonance, so its motion is quasi-static. Two runs: ``one_way`` (the
piezoelectric moment does not act on the beam) and ``two_way``.

* For either run, ``acc.voltage`` on the recorded psi solves the same circuit
  (paper Eq. 6) as the solver, so it must reproduce the recorded voltage.
* Quasi-statically, the two-way moment ``theta phi`` on the electrode adds
  ``theta phi L_e / EI`` to the rotation difference, and the harmonic circuit gives
  ``phi = -theta dpsi i w R / (1 + i w tau)``, ``tau = R c L_e``. Hence
  ``dpsi_two = dpsi_one / (1 + k i w tau / (1 + i w tau))`` with ``k = theta^2 / (c EI)``
  (13.6 % for the paper's laminate): the two-way voltage is smaller by that factor,
  whatever the electrode position.
"""

import math
import subprocess
import sys

import numpy as np
import pytest

import acc

pytestmark = pytest.mark.slow

yaml = pytest.importorskip("yaml")

ELECTRODE = (0.13, 0.18)  # 1 cm and 6 cm from the clamp at x = 0.12: nodes and stations
R_LOAD = 5e3  # Ohm: w tau = 1.25 at 3 Hz, so resistive and capacitive parts both matter
FREQ = 3.0  # Hz


def scene(coupling: str) -> dict:
    return {
        "beam": {"length": 0.1, "elements": 20, "damping": {"beta": 5e-4}},
        "circuit": {"electrode": list(ELECTRODE), "resistance": R_LOAD, "coupling": coupling},
        "loads": {"base_acceleration": {"amplitude": 10.0, "frequency": FREQ}},
        "time": {"dt": 1e-3, "end": 2.0},
        "output": {"stations": 21},
    }


def run_solver(tmp_path, coupling: str) -> dict:
    from peh_scene import parse_scene

    parse_scene(scene(coupling))  # the scene itself must be valid
    path = tmp_path / f"{coupling}.yaml"
    path.write_text(yaml.safe_dump(scene(coupling)))
    out = tmp_path / coupling
    proc = subprocess.run(
        [sys.executable, "-m", "beam_solver", "run", str(path), "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=1800,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    with np.load(out / "beam.npz") as npz:
        return {k: npz[k] for k in npz.files}


@pytest.fixture(scope="module")
def records(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("beam_solver")
    return {c: run_solver(tmp, c) for c in ("one_way", "two_way")}


def constants(rec):
    # the solver stores the circuit constants of a scene with a circuit
    return float(rec["theta"]), float(rec["capacitance_per_length"]), float(rec["resistance"])


def stations(rec):
    if "axial" in rec:
        return rec["axial"]
    return 0.12 + rec["s"]


@pytest.mark.parametrize("coupling", ["one_way", "two_way"])
def test_voltage_from_the_record_matches_the_solver_circuit(records, coupling):
    rec = records[coupling]
    theta, c, R = constants(rec)
    assert R == R_LOAD
    phi = acc.voltage(
        rec["t"], stations(rec), rec["psi"].T, *ELECTRODE, acc.CircuitConstants(theta, c, R)
    )
    v = rec["voltage"]
    # both solve Eq. 6; they differ by the solver's time discretisation, O((w dt)^2)
    np.testing.assert_allclose(phi, v, rtol=0, atol=1e-3 * np.max(np.abs(v)))


def test_two_way_voltage_is_reduced_by_the_predicted_coupling(records):
    from peh_scene import Beam

    layers = Beam().layers
    hs, hp = layers.substrate.thickness, layers.piezo.thickness
    EI = (
        layers.substrate.E * hs**3 / 12
        + layers.piezo.E * 2 * ((hs / 2 + hp) ** 3 - (hs / 2) ** 3) / 3
    )
    assert EI == pytest.approx(0.6965, rel=1e-3)  # DESIGN's laminate value
    theta, c, R = constants(records["one_way"])
    w = 2 * math.pi * FREQ
    tau = R * c * (ELECTRODE[1] - ELECTRODE[0])
    k = theta**2 / (c * EI)
    predicted = 1.0 / abs(1.0 + k * 1j * w * tau / (1.0 + 1j * w * tau))
    peaks = {}
    for coupling, rec in records.items():
        peaks[coupling] = acc.steady_peak(rec["t"], rec["voltage"], period=1.0 / FREQ, rtol=5e-3)
    ratio = peaks["two_way"] / peaks["one_way"]
    # predicted 0.922; no coupling would give 1, the open-circuit limit 0.880; inertia
    # and damping at (f / f1)^2 = 1 % shift it by about k / 100
    assert predicted == pytest.approx(0.9216, abs=1e-3)
    assert ratio == pytest.approx(predicted, abs=0.005)
