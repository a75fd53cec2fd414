"""Natural frequencies of the clamped bimorph against the Euler-Bernoulli closed form."""

import json
import subprocess
import sys

import numpy as np
import pytest
from reference import CANTILEVER_LAMBDA

from beam_solver import BeamModel, modes


def _euler_bernoulli_hz(model):
    s = model.section
    return CANTILEVER_LAMBDA**2 * np.sqrt(s.EI / (s.rhoA * model.length**4)) / (2 * np.pi)


def test_section_of_the_papers_bimorph(scene):
    s = BeamModel(scene()).section
    assert s.EI == pytest.approx(0.6965, rel=1e-4)
    assert s.EA == pytest.approx(3.42e7, rel=1e-6)
    assert s.rhoA == pytest.approx(2.4, rel=1e-6)
    assert s.rhoI == pytest.approx(7.0e-8, rel=1e-3)
    assert s.theta == pytest.approx(-12.54 * 4e-4)
    assert s.capacitance_per_length == pytest.approx(2 * 1.3281e-8 / 1e-4)


def test_first_five_frequencies(scene):
    model = BeamModel(scene(beam={"elements": 116}))
    got = modes(model, 5).frequencies_hz
    ref = _euler_bernoulli_hz(model)
    np.testing.assert_allclose(got, ref, rtol=2e-3)
    np.testing.assert_allclose(got[:4], [0.896, 5.62, 15.72, 30.81], rtol=2e-3)


def test_frequency_converges_at_second_order(scene):
    err = []
    for ne in (20, 40, 80):
        model = BeamModel(scene(beam={"elements": ne}))
        err.append(abs(modes(model, 3).frequencies_hz[2] / _euler_bernoulli_hz(model)[2] - 1))
    rates = np.log2(np.array(err[:-1]) / np.array(err[1:]))
    assert np.all(np.abs(rates - 2.0) < 0.25), rates


def test_modes_cli_prints_json(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("beam: {elements: 40}\n")
    out = subprocess.run(
        [sys.executable, "-m", "beam_solver", "modes", str(path), "--n", "3"],
        capture_output=True,
        text=True,
        check=True,
    )
    freqs = json.loads(out.stdout)["frequencies_hz"]
    assert len(freqs) == 3 and freqs[0] == pytest.approx(0.896, rel=2e-3)


@pytest.mark.parametrize("elements", [6, 116])
def test_lowest_mode_to_round_off(elements):
    """Mode 1 against inverse iteration on K0 x = w^2 M x (sparse LU of K, independent of
    the dense solve): the dense generalized solve alone was 1e-4 to 3e-4 off, from the
    ill-conditioned M (rotary inertia 7e-8 kg m)."""
    from scipy.sparse.linalg import splu

    from peh_scene import parse_scene

    model = BeamModel(parse_scene({"beam": {"elements": elements}}))
    free = model.free
    K = model.K0[free][:, free].tocsc()
    M = model.M[free][:, free].tocsc()
    lu = splu(K)
    x = np.ones(free.size)
    for _ in range(60):
        x = lu.solve(M @ x)
        x /= np.linalg.norm(x)
    f_ref = np.sqrt((x @ (K @ x)) / (x @ (M @ x))) / (2 * np.pi)
    m = modes(model, 3)
    assert m.frequencies_hz[0] == pytest.approx(f_ref, rel=1e-7)
    Mf = model.M.toarray()
    np.testing.assert_allclose(m.shapes @ Mf @ m.shapes.T, np.eye(3), atol=1e-8)
