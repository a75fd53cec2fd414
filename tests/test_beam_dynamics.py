"""Time integration: energy behaviour of generalized-alpha on the geometrically exact beam."""

import numpy as np
import pytest

from beam_solver import BeamModel, DynamicBeam, modes
from beam_solver.initial import initial_displacement
from peh_scene import Initial


def _free_vibration(scene, elements, rho_inf, tip, periods, steps_per_period, theory=None):
    beam = {"elements": elements}
    if theory:
        beam["theory"] = theory
    model = BeamModel(scene(beam=beam))
    period = 1.0 / modes(model, 1).frequencies_hz[0]
    dt = period / steps_per_period
    dyn = DynamicBeam(model, rho_inf, tolerance=1e-10, max_iterations=30)
    d0 = initial_displacement(model, Initial(mode=1, tip_displacement=tip))
    zero = np.zeros(model.n_dofs)
    dyn.start(0.0, d0, zero, zero)
    energy = [sum(dyn.energy().values())]
    tip_rot = [dyn.state.d[-1]]
    for _ in range(periods):
        for _ in range(steps_per_period):
            dyn.advance(dt, zero)
        energy.append(sum(dyn.energy().values()))
        tip_rot.append(dyn.state.d[-1])
    return np.array(energy), np.array(tip_rot), dyn


@pytest.mark.parametrize("theory", ["geometrically_exact", "linear"])
def test_energy_is_kept_without_dissipation(scene, theory):
    energy, _, _ = _free_vibration(scene, 6, 1.0, 1e-4, 1000, 16, theory)
    drift = np.abs(energy / energy[0] - 1.0).max()
    assert drift < 1e-6, drift


def test_numerical_dissipation_only_removes_energy(scene):
    energy, _, _ = _free_vibration(scene, 8, 0.6, 1e-3, 100, 16)
    assert np.all(np.diff(energy) <= 1e-12 * energy[0])
    # a real loss at omega dt = 2 pi / 16, not round-off
    assert energy[-1] < 0.99 * energy[0]


def test_large_amplitude_free_vibration_stays_bounded(scene):
    energy, tip_rot, dyn = _free_vibration(scene, 12, 0.8, 0.4, 100, 40)
    assert tip_rot[0] > 1.0  # tip rotation above 1 rad
    assert np.all(np.isfinite(energy))
    assert energy.max() <= energy[0] * (1 + 1e-3)
    assert energy[-1] > 0.5 * energy[0]  # mode 1 is resolved: little numerical loss
    assert max(dyn.stats.history) < 15
