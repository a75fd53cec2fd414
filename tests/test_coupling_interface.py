"""The lumped-point interface: zone-mean rotations and the moments they carry back."""

import numpy as np
import pytest

from beam_solver import BeamModel
from beam_solver.coupling import InterfaceMap
from beam_solver.record import Recorder
from beam_solver.static import solve_static


@pytest.fixture
def model(scene):
    return BeamModel(scene(beam={"elements": 70}))


def test_zone_rotation_is_the_mean_over_the_zone(model):
    s = np.linspace(0.0, model.length, 11)
    iface = InterfaceMap(model, s, rotation="zone")
    d = np.zeros(model.n_dofs)
    d[2::3] = 0.3
    np.testing.assert_allclose(iface.Spsi @ d, 0.3, rtol=1e-14)
    # psi linear in s: the mean over [a, b] is psi at the zone's centre
    d[2::3] = 2.0 * model.s_nodes
    h = s[1] - s[0]
    centres = np.concatenate([[h / 4], s[1:-1], [model.length - h / 4]])
    np.testing.assert_allclose(iface.Spsi @ d, 2.0 * centres, rtol=1e-12)


def test_maps_are_work_conjugate(model):
    rng = np.random.default_rng(3)
    s = np.sort(np.concatenate([[0.0, model.length], rng.uniform(0, model.length, 7)]))
    for rotation in ("zone", "node"):
        iface = InterfaceMap(model, s, rotation=rotation)
        d = rng.normal(size=model.n_dofs)
        f, m = rng.normal(size=(s.size, 2)), rng.normal(size=s.size)
        points, angles = iface.motion(iface.vector(d))
        work = model.scene.beam.width * (np.sum(f * (points - iface.rest)) + m @ angles)
        assert iface.loads(f, m) @ d == pytest.approx(work, rel=1e-12)


@pytest.mark.parametrize("rotation, bound", [("zone", 0.01), ("node", None)])
def test_distributed_couple_bends_the_beam_smoothly(model, rotation, bound):
    """Cantilever under a uniform couple m per metre, lumped into 11 zones as the fluid
    reports it: M(s) = m (L - s). Zone rotations spread each zone's moment over it and
    recover the linear bending moment; point rotations load 11 nodes and make a
    staircase of it, off by up to m h / 2 (h / (2 L) = 5 % of the root moment)."""
    L, b = model.length, model.scene.beam.width
    s = np.linspace(0.0, L, 11)
    ends = np.concatenate([[0.0], 0.5 * (s[1:] + s[:-1]), [L]])
    ei = model.section.EI
    m = 1e-4 * ei / L**2  # small: linear response
    iface = InterfaceMap(model, s, rotation=rotation)
    g = iface.loads(np.zeros((s.size, 2)), m * np.diff(ends) / b)
    _, path, _ = solve_static(model, g, 1)
    psi = path[-1, 2::3]
    kappa = np.diff(psi) / np.diff(model.s_nodes)
    mid = 0.5 * (model.s_nodes[1:] + model.s_nodes[:-1])
    error = np.max(np.abs(kappa - m * (L - mid) / ei)) / (m * L / ei)
    if bound is not None:
        assert error < bound
    else:
        assert 0.04 < error < 0.06


def test_short_wave_rotation_sees_a_zig_zag_not_a_smooth_bend(model):
    rec = Recorder(model, 11)
    h = model.length / (model.n_nodes - 1)
    d = np.zeros(model.n_dofs)
    d[2::3] = 3.0 * model.s_nodes**2  # smooth: departure a h^2 at every interior node
    rec.add(0.0, d, 0.0)
    zig = d.copy()
    zig[2::3] += 1e-3 * (-1.0) ** np.arange(model.n_nodes)  # + a zig-zag of 1e-3 rad
    rec.add(0.1, zig, 0.0)
    rec.add(0.2, d, 0.0)
    out = rec.short_wave_rotation()
    assert out["at_s"] == 0.1
    assert out["max_rad"] == pytest.approx(3.0 * h**2 + 2e-3, rel=1e-9)
    smooth = Recorder(model, 11)
    smooth.add(0.0, d, 0.0)
    assert smooth.short_wave_rotation()["max_rad"] == pytest.approx(3.0 * h**2, rel=1e-9)
