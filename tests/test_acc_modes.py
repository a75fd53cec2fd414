"""Euler-Bernoulli cantilever modes against the paper's Tables 1 and 2 and the laminate data."""

import numpy as np
import pytest

import acc
from acc import modes

# paper Table 1: PZT1 [0, 4.8] mm, PZT2 [5.0, 18.3] mm, PZT3 [18.5, 37.0] mm, full [0, 37] mm
SEGMENTS_MM = [(0.0, 4.8), (5.0, 18.3), (18.5, 37.0), (0.0, 37.0)]
TABLE1 = {
    1: [6.40, 4.04, 0.85, 2.75],
    2: [30.45, 13.28, 17.31, 9.56],
    3: [61.49, 53.09, 53.60, 15.70],
}
# paper Table 2: strain nodes of modes 2-5, x / L
TABLE2 = {
    2: [0.2165],
    3: [0.1323, 0.4965],
    4: [0.0944, 0.3559, 0.6417],
    5: [0.0735, 0.2768, 0.5001, 0.7212],
}


def test_eigenvalues_match_the_paper_footnote():
    # footnote 2: lambda = 1.875104, 4.694091, 7.854757
    got = [modes.eigenvalue(n) for n in (1, 2, 3)]
    np.testing.assert_allclose(got, [1.875104, 4.694091, 7.854757], atol=1e-6)
    for n in range(1, 8):
        lam = modes.eigenvalue(n)
        assert abs(1.0 + np.cos(lam) * np.cosh(lam)) < 1e-9 * np.cosh(lam)


def test_mode_shape_normalisation_and_boundary_conditions():
    for n in range(1, 6):
        assert modes.mode_shape(0.0, n) == pytest.approx(0.0, abs=1e-14)
        assert modes.mode_slope(0.0, n) == pytest.approx(0.0, abs=1e-12)
        assert abs(modes.mode_shape(1.0, n)) == pytest.approx(2.0, rel=1e-9)
        assert modes.mode_curvature(1.0, n) == pytest.approx(0.0, abs=1e-7 * n**2)


def test_derivatives_are_consistent_with_finite_differences():
    xb = np.linspace(0.05, 0.95, 19)
    h = 1e-5
    for n in (1, 3, 5):
        fd_slope = (modes.mode_shape(xb + h, n) - modes.mode_shape(xb - h, n)) / (2 * h)
        fd_curv = (modes.mode_slope(xb + h, n) - modes.mode_slope(xb - h, n)) / (2 * h)
        slope, curv = modes.mode_slope(xb, n), modes.mode_curvature(xb, n)
        # central differences: truncation error ~ h^2 lam^2 / 6 relative, plus round-off
        np.testing.assert_allclose(slope, fd_slope, atol=1e-6 * np.max(np.abs(slope)))
        np.testing.assert_allclose(curv, fd_curv, atol=1e-6 * np.max(np.abs(curv)))


@pytest.mark.parametrize("mode", [1, 2, 3])
def test_table1_averaged_curvature_within_one_percent(mode):
    # Stations every 0.1 mm of normalised length; the Table 1 value is the slope
    # difference of the normalised shape over the normalised length (see acc.modes).
    L_mm = 37.0
    xbar = np.linspace(0.0, 1.0, 371)
    slope = modes.mode_slope(xbar, mode)
    Q = np.column_stack([slope, -0.5 * slope])  # two instants: max |.| is the first
    got = [acc.averaged_curvature(xbar, Q, a / L_mm, b / L_mm) for a, b in SEGMENTS_MM]
    np.testing.assert_allclose(got, TABLE1[mode], rtol=0.01)


def test_table1_ends_between_stations_are_interpolated():
    # 4.8/37 and 18.3/37 are not stations of a 1 mm grid; a coarse grid with linear
    # interpolation still lands within 1 % for the smooth mode-1 slope
    xbar = np.linspace(0.0, 1.0, 38)
    Q = modes.mode_slope(xbar, 1)[:, None] * np.array([[1.0, -1.0]])
    got = [acc.averaged_curvature(xbar, Q, a / 37.0, b / 37.0) for a, b in SEGMENTS_MM]
    np.testing.assert_allclose(got, TABLE1[1], rtol=0.01)


@pytest.mark.parametrize("mode", [2, 3, 4, 5])
def test_table2_strain_nodes(mode):
    np.testing.assert_allclose(modes.strain_nodes(mode), TABLE2[mode], atol=1e-3)


@pytest.mark.parametrize("mode", [1, 2, 3, 4, 5])
def test_table2_strain_nodes_from_a_sampled_field(mode):
    # the field-based nodes (dominant shape, curvature zeros) on the flag's 581 stations
    x = np.linspace(0.12, 0.7, 581)
    t = np.linspace(0.0, 1.0, 200)
    amps = np.zeros(mode)
    amps[-1] = 0.01
    Q = modes.rotation_field(x, t, clamp_x=0.12, length=0.58, amplitudes=amps, frequency=3.0)
    nodes = (acc.strain_nodes(x, Q) - 0.12) / 0.58
    np.testing.assert_allclose(nodes, TABLE2.get(mode, []), atol=1e-3)


def test_natural_frequencies_of_the_laminate():
    # DESIGN: EI = 0.6965 N m^2, rhoA = 2.4 kg/m, L = 0.58 m -> 0.896, 5.62, 15.72, 30.81 Hz
    got = [modes.natural_frequency(n, 0.6965, 2.4, 0.58) for n in (1, 2, 3, 4)]
    np.testing.assert_allclose(got, [0.896, 5.62, 15.72, 30.81], rtol=2e-3)


def test_rotation_field_is_the_modal_slope_over_length():
    x = np.linspace(0.12, 0.7, 30)
    t = np.array([0.0, 0.0625, 0.125])
    Q = modes.rotation_field(x, t, clamp_x=0.12, length=0.58, amplitudes=[0.02], frequency=4.0)
    expected = 0.02 / 0.58 * modes.mode_slope((x - 0.12) / 0.58, 1)
    np.testing.assert_allclose(Q[:, 1], expected, rtol=1e-12)  # sin(pi/2) = 1
    np.testing.assert_allclose(Q[:, 0], 0.0, atol=1e-15)


def test_bad_mode_number_is_refused():
    with pytest.raises(ValueError, match="n: mode number"):
        modes.eigenvalue(0)
    with pytest.raises(ValueError, match="phases"):
        modes.rotation_field(
            [0.0, 1.0],
            [0.0],
            clamp_x=0.0,
            length=1.0,
            amplitudes=[1, 2],
            frequency=1.0,
            phases=[0.0],
        )
