"""Static verification: small-load cantilever, roll-up under an end moment, elastica."""

import numpy as np
import pytest
from reference import elastica_tip

from beam_solver import BeamModel, solve_static


@pytest.mark.parametrize("theory", ["geometrically_exact", "linear"])
def test_small_tip_force_matches_timoshenko(scene, theory):
    # slenderness L/h = 0.58 / 5e-4 = 1160: the shear term is 1e-6 of the bending term,
    # so this also shows the element does not lock
    model = BeamModel(scene(beam={"elements": 116, "theory": theory}))
    sec = model.section
    P = 1e-4
    _, path, _ = solve_static(model, model.tip_load((0.0, P), 0.0), 1)
    exact = P * model.length**3 / (3 * sec.EI) + P * model.length / sec.GA
    assert path[-1][-2] == pytest.approx(exact, rel=1e-4)


def test_small_tip_force_converges_at_second_order(scene):
    errors = []
    for ne in (8, 16, 32):
        model = BeamModel(scene(beam={"elements": ne}))
        sec = model.section
        P = 1e-4
        _, path, _ = solve_static(model, model.tip_load((0.0, P), 0.0), 1)
        exact = P * model.length**3 / (3 * sec.EI) + P * model.length / sec.GA
        errors.append(abs(path[-1][-2] - exact) / exact)
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(np.abs(rates - 2.0) < 0.1), rates


@pytest.mark.parametrize("elements", [10, 116])
def test_roll_up_into_a_full_circle(scene, elements):
    model = BeamModel(scene(beam={"elements": elements, "direction": 0.3}))
    M = 2 * np.pi * model.section.EI / model.length
    _, path, _ = solve_static(model, model.tip_load((0.0, 0.0), M), 20)
    tip = model.positions(path[-1])[-1]
    assert np.linalg.norm(tip - model.elements.X[0]) < 1e-9 * model.length
    assert path[-1][-1] == pytest.approx(2 * np.pi, rel=1e-10)
    # halfway: a half circle, tip at distance 2 R = 2 L / pi from the clamp, psi = pi
    half = path[9]
    assert half[-1] == pytest.approx(np.pi, rel=1e-10)
    chord = np.linalg.norm(model.positions(half)[-1] - model.elements.X[0])
    polygon = model.length / elements / np.sin(np.pi / (2 * elements))  # inscribed polygon
    assert chord == pytest.approx(polygon, rel=1e-9)
    assert chord == pytest.approx(2 * model.length / np.pi, rel=2 / elements**2)


# Mattiasson (1981), Table 1: cantilever under a transverse dead tip load P,
# alpha = P L^2 / EI: (horizontal shortening / L, vertical deflection / L, tip rotation)
MATTIASSON = {1.0: (0.05643, 0.30172, 0.46135), 10.0: (0.55500, 0.81061, 1.43029)}


@pytest.mark.parametrize("alpha", sorted(MATTIASSON))
def test_large_deflection_elastica(scene, alpha):
    model = BeamModel(scene(beam={"elements": 116}))
    L = model.length
    P = alpha * model.section.EI / L**2
    _, path, _ = solve_static(model, model.tip_load((0.0, P), 0.0), 20)
    d = path[-1]
    got = (-d[-3] / L, d[-2] / L, d[-1])
    assert got == pytest.approx(MATTIASSON[alpha], abs=2e-5)
    # discretisation error of 116 elements is about 2e-5 in the tip rotation at alpha = 10
    assert got == pytest.approx(elastica_tip(alpha), abs=5e-5)


def test_linear_theory_is_linear(scene):
    model = BeamModel(scene(beam={"elements": 20, "theory": "linear"}))
    P = 0.5 * model.section.EI / model.length**2
    _, path, iters = solve_static(model, model.tip_load((0.0, P), 0.0), 2)
    # round-off amplified by cond(K) ~ EA L^2 / EI ~ 1e8 limits the agreement to ~1e-8
    np.testing.assert_allclose(path[1], 2 * path[0], rtol=1e-7, atol=1e-10 * np.abs(path).max())
    assert max(iters) == 1


def test_cli_static_run_writes_the_load_path(tmp_path):
    import subprocess
    import sys

    scene = tmp_path / "s.yaml"
    scene.write_text(
        "beam: {elements: 40}\nloads: {tip_moment: 7.5452389076734185}\nstatic: {steps: 5}\n"
        "output: {stations: 81}\n"
    )
    out = tmp_path / "out"
    subprocess.run(
        [sys.executable, "-m", "beam_solver", "run", str(scene), "--out", str(out), "--quiet"],
        check=True,
    )
    res = np.load(out / "beam.npz")
    assert res["psi"].shape == (5, 81) and res["x"].shape == (5, 81)
    np.testing.assert_allclose(res["t"], [0.2, 0.4, 0.6, 0.8, 1.0])
    # M = 2 pi EI / L rolls the beam up: psi grows linearly along it, 2 pi at the tip
    np.testing.assert_allclose(res["psi"][-1], 2 * np.pi * res["s"] / 0.58, rtol=1e-4, atol=1e-9)
    assert (out / "vtk/beam.pvd").exists()


def _thick_cantilever_tip(scene, layers, theory, width=0.2, length=0.5, elements=200, P=1.0):
    sc = scene(
        beam={
            "length": length,
            "width": width,
            "elements": elements,
            "theory": theory,
            "shear_correction": 5.0 / 6.0,
            "layers": layers,
        }
    )
    model = BeamModel(sc)
    _, path, _ = solve_static(model, model.tip_load((0.0, P), 0.0), 1)
    return path[-1][-2]


@pytest.mark.parametrize("theory", ["linear", "geometrically_exact"])
def test_thick_cantilever_has_the_timoshenko_shear_deflection(scene, theory):
    # L / h = 0.5 / 0.1 = 5: the shear term is 3.2 % of the bending one, so a lost
    # shear correction factor (GA = G A instead of k G A) moves the tip by 0.6 %
    E, nu, b, h, L, P, k = 7.0e10, 0.35, 0.2, 0.1, 0.5, 1.0, 5.0 / 6.0
    layer = {"E": E, "nu": nu, "rho": 2800.0, "thickness": h}
    EI = E * b * h**3 / 12.0
    GA = E / (2.0 * (1.0 + nu)) * b * h
    bending, shear = P * L**3 / (3.0 * EI), P * L / (k * GA)
    assert shear / bending == pytest.approx(0.0324, rel=1e-3)
    tip = _thick_cantilever_tip(scene, {"substrate": layer, "piezo": None}, theory)
    assert tip == pytest.approx(bending + shear, rel=2e-4)


def test_thick_bimorph_has_the_laminate_timoshenko_deflection(scene):
    # the paper's materials, every thickness scaled by 200: hS = 0.06, hP = 0.02 m,
    # L / h = 0.5 / 0.1 = 5; each layer adds its own k G_i b h_i to GA
    b, L, P, k = 0.2, 0.5, 1.0, 5.0 / 6.0
    Es, nus, hS = 7.0e10, 0.35, 0.06
    Ep, nup, hP = 6.6e10, 0.35, 0.02
    piezo = {"E": Ep, "nu": nup, "rho": 7800.0, "thickness": hP, "e31": -12.54}
    piezo["eps33"] = 1.3281e-8
    layers = {"substrate": {"E": Es, "nu": nus, "rho": 2800.0, "thickness": hS}, "piezo": piezo}
    zc = 0.5 * (hS + hP)  # piezo layer centre from the mid-plane
    EI = Es * b * hS**3 / 12.0 + 2.0 * Ep * b * (hP**3 / 12.0 + hP * zc**2)
    GA = Es / (2 * (1 + nus)) * b * hS + 2.0 * Ep / (2 * (1 + nup)) * b * hP
    exact = P * L**3 / (3.0 * EI) + P * L / (k * GA)
    assert _thick_cantilever_tip(scene, layers, "linear") == pytest.approx(exact, rel=2e-4)
