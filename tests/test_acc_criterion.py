"""ACC: Algorithms 1 and 2, averaged curvature, free optimum, strain-node baseline."""

import numpy as np
import pytest

import acc
from acc import modes

X_FLAG = np.linspace(0.12, 0.7, 581)  # paper: 0.120, 0.121, ..., 0.700


def loop_algorithm1(x, Q):
    """Paper Algorithm 1 as printed: x2 is the last station, strict '<' update."""
    alpha, x1 = 0.0, None
    for it in range(Q.shape[1]):
        for ix in range(len(x) - 1):
            value = abs(Q[-1, it] - Q[ix, it]) / (x[-1] - x[ix])
            if alpha < value:
                alpha, x1 = value, x[ix]
    return x1


def loop_algorithm2(x, Q, offset):
    """Paper Algorithm 2 as printed: the end station is ``offset`` stations further."""
    alpha, pair = 0.0, None
    for it in range(Q.shape[1]):
        for ix in range(len(x) - offset):
            value = abs(Q[ix + offset, it] - Q[ix, it]) / (x[ix + offset] - x[ix])
            if alpha < value:
                alpha, pair = value, (x[ix], x[ix + offset])
    return pair


def loop_free(x, Q, min_length):
    best, pair = -1.0, None
    for i in range(len(x)):
        for j in range(i + 1, len(x)):
            if x[j] - x[i] < min_length - 1e-12:
                continue
            value = np.max(np.abs(Q[j] - Q[i])) / (x[j] - x[i])
            if value > best:
                best, pair = value, (x[i], x[j])
    return pair


def flag_field(nt=40, seed=0):
    """Three flag modes out of phase: a moving deformed shape."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 0.25, nt)
    return t, modes.rotation_field(
        X_FLAG,
        t,
        clamp_x=0.12,
        length=0.58,
        amplitudes=rng.uniform(0.002, 0.02, 4),
        phases=rng.uniform(0, 2 * np.pi, 4),
        frequency=8.0,
    )


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_algorithm1_matches_the_double_loop_on_random_fields(seed):
    rng = np.random.default_rng(seed)
    x = np.sort(rng.uniform(0.0, 1.0, 60))
    Q = rng.standard_normal((60, 25))
    assert acc.algorithm1(x, Q, x[-1]) == loop_algorithm1(x, Q)


@pytest.mark.parametrize("seed", [0, 1])
def test_algorithm1_matches_the_double_loop_on_mode_fields(seed):
    _, Q = flag_field(nt=30, seed=seed)
    assert acc.algorithm1(X_FLAG, Q, 0.7) == loop_algorithm1(X_FLAG, Q)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_algorithm2_matches_the_double_loop_on_random_fields(seed):
    rng = np.random.default_rng(seed)
    x = np.linspace(0.0, 0.59, 60)
    Q = rng.standard_normal((60, 25))
    assert acc.algorithm2(x, Q, x[10] - x[0]) == loop_algorithm2(x, Q, 10)


def test_algorithm2_matches_the_double_loop_on_the_flag():
    _, Q = flag_field(nt=20, seed=3)
    got = acc.algorithm2(X_FLAG, Q, 0.1)
    assert got == loop_algorithm2(X_FLAG, Q, 100)
    assert got[1] - got[0] == pytest.approx(0.1, abs=1e-12)


def test_algorithm2_needs_stations_length_apart():
    Q = np.zeros((581, 3))
    with pytest.raises(ValueError, match=r"length: no two stations are 0\.1005 m apart"):
        acc.algorithm2(X_FLAG, Q, 0.1005)


def test_algorithm1_mode3_picks_the_tip_segment_past_the_last_node():
    # For mode 3 with x2 = L the averaged curvature is largest for x1 beyond the
    # second strain node 0.4965 L (the region of one sign of curvature near the tip
    # is where the mean curvature is largest)
    x = np.linspace(0.0, 1.0, 1001)
    Q = modes.mode_slope(x, 3)[:, None] * np.array([[1.0, -0.3]])
    x1 = acc.algorithm1(x, Q, 1.0)
    _, alpha = acc.tip_profile(x, Q, 1.0)
    assert x1 > 0.4965
    assert alpha.max() == pytest.approx(acc.averaged_curvature(x, Q, x1, 1.0), rel=1e-12)


def test_averaged_curvature_interpolates_between_stations():
    # a field linear in x between stations: its interpolation is exact
    x = np.array([0.0, 0.2, 0.5, 1.0])
    Q = np.array([[0.0, 0.0], [0.4, -0.2], [0.7, -0.5], [0.7, -0.9]])
    # Q(0.1) = (0.2, -0.1), Q(0.75) = (0.7, -0.7): differences (0.5, -0.6) over 0.65
    assert acc.averaged_curvature(x, Q, 0.1, 0.75) == pytest.approx(0.6 / 0.65, rel=1e-14)
    # on stations it is the plain difference
    assert acc.averaged_curvature(x, Q, 0.2, 1.0) == pytest.approx(0.7 / 0.8, rel=1e-14)


def test_averaged_curvatures_vectorised_equals_scalar():
    t, Q = flag_field()
    rng = np.random.default_rng(4)
    r = np.sort(rng.uniform(0.12, 0.7, (15, 2)), axis=1)
    many = acc.averaged_curvatures(X_FLAG, Q, r)
    one = [acc.averaged_curvature(X_FLAG, Q, a, b) for a, b in r]
    np.testing.assert_allclose(many, one, rtol=1e-14)


@pytest.mark.parametrize("min_length", [0.0, 0.07, 0.3])
def test_free_optimum_matches_the_double_loop(min_length):
    rng = np.random.default_rng(5)
    x = np.sort(rng.uniform(0.0, 0.6, 40))
    Q = rng.standard_normal((40, 15)).cumsum(axis=0) * 0.01
    assert acc.free_optimum(x, Q, min_length) == loop_free(x, Q, min_length)


def test_free_optimum_respects_min_length_on_the_flag():
    _, Q = flag_field(nt=16)
    x1, x2 = acc.free_optimum(X_FLAG, Q, 0.05)
    assert x2 - x1 >= 0.05 - 1e-12
    # without a lower bound it shrinks to a single station step (paper section 5)
    y1, y2 = acc.free_optimum(X_FLAG, Q, 0.0)
    assert y2 - y1 == pytest.approx(0.001, abs=1e-12)


def test_strain_node_baseline_reproduces_paper_section_3_5():
    x = np.linspace(0.0, 1.0, 1001)
    phase = np.array([[1.0, -1.0]])
    # mode 1: the largest rotation difference is full coverage
    Q1 = modes.mode_slope(x, 1)[:, None] * phase
    assert acc.strain_node_range(x, Q1, "rotation", x2=1.0) == (0.0, 1.0)
    assert acc.strain_node_range(x, Q1, "rotation") == (0.0, 1.0)
    # mode 3 with x2 = L: x1 = 0.4965 L, the second strain node
    Q3 = modes.mode_slope(x, 3)[:, None] * phase
    x1, x2 = acc.strain_node_range(x, Q3, "rotation", x2=1.0)
    assert x1 == pytest.approx(0.4965, abs=1e-3) and x2 == 1.0
    # the node rule ends on the same node
    n1, _ = acc.strain_node_range(x, Q3, "node", x2=1.0)
    assert n1 == pytest.approx(0.4965, abs=1e-3)


def test_node_baseline_with_fixed_length_avoids_nodes():
    x = np.linspace(0.0, 1.0, 1001)
    Q = modes.mode_slope(x, 4)[:, None] * np.array([[1.0, -1.0]])
    x1, x2 = acc.strain_node_range(x, Q, "node", length=0.2)
    nodes = modes.strain_nodes(4)
    assert not np.any((nodes > x1 + 1e-3) & (nodes < x2 - 1e-3))
    assert x2 - x1 == pytest.approx(0.2, abs=1e-9)


def test_node_segments_of_a_free_range():
    x = np.linspace(0.0, 1.0, 1001)
    Q = modes.mode_slope(x, 3)[:, None] * np.array([[1.0, -1.0]])
    x1, x2 = acc.strain_node_range(x, Q, "node")
    ends = np.concatenate(([0.0], modes.strain_nodes(3), [1.0]))
    # both ends are strain nodes or beam ends
    assert np.min(np.abs(ends - x1)) < 1e-3 and np.min(np.abs(ends - x2)) < 1e-3


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: acc.algorithm1(X_FLAG, np.zeros((2000, 581)), 0.7), "looks transposed"),
        (lambda: acc.algorithm1(X_FLAG[::-1], np.zeros((581, 3)), 0.7), "increase strictly"),
        (lambda: acc.algorithm1(X_FLAG, np.zeros((581, 3)), 0.8), "x2: must satisfy"),
        (lambda: acc.averaged_curvature(X_FLAG, np.zeros((581, 3)), 0.5, 0.3), "x1 < x2"),
        (lambda: acc.averaged_curvature(X_FLAG, np.zeros((581, 3)), 0.1, 0.3), "outside"),
        (lambda: acc.free_optimum(X_FLAG, np.zeros((581, 3)), 0.9), "min_length"),
        (lambda: acc.strain_node_range(X_FLAG, np.ones((581, 3)), "node"), "does not change"),
        (lambda: acc.strain_node_range(X_FLAG, np.zeros((581, 3)), "nodes"), "method"),
    ],
)
def test_errors_name_the_argument(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_nan_in_the_field_is_reported_with_its_place():
    Q = np.zeros((581, 4))
    Q[7, 2] = np.nan
    with pytest.raises(ValueError, match="station 7, time sample 2"):
        acc.algorithm1(X_FLAG, Q, 0.7)


@pytest.mark.parametrize("shape", [(30, 200), (200, 30)])
def test_dominant_shape_is_the_first_singular_vector(shape):
    rng = np.random.default_rng(6)
    x = np.linspace(0.0, 1.0, shape[0])
    Q = rng.standard_normal(shape) + 5.0 * np.outer(np.sin(3 * x), rng.standard_normal(shape[1]))
    u = np.linalg.svd(Q - Q.mean(axis=1, keepdims=True))[0][:, 0]
    got = acc.dominant_shape(x, Q)
    np.testing.assert_allclose(np.abs(got @ u), 1.0, rtol=1e-10)
    assert got[np.argmax(np.abs(got))] > 0


def test_tip_profile_divides_by_the_range_not_by_the_span_to_the_last_station():
    # Q(x, t) = x^2 sin(2 pi t), sampled at t = 1/4 where sin = 1: the averaged curvature
    # of [x1, x2] is (x2^2 - x1^2) / (x2 - x1) = x1 + x2, whatever the last station is
    x = np.linspace(0.12, 0.7, 59)
    t = np.linspace(0.0, 1.0, 101)
    Q = np.outer(x**2, np.sin(2 * np.pi * t))
    for k in (28, 43):  # stations 0.40 and 0.55, short of the tip at 0.7
        x2 = x[k]
        x1, alpha = acc.tip_profile(x, Q, x2)
        np.testing.assert_allclose(x1, x[:k])
        np.testing.assert_allclose(alpha, x1 + x2, rtol=1e-12)
        # the largest x1 + x2 has x1 on the station just below x2
        assert acc.algorithm1(x, Q, x2) == pytest.approx(x2 - 0.01)
    # an end between stations, interpolated linearly: x2 = 0.405 lies between 0.40 and
    # 0.41, where the interpolated x^2 is (0.40^2 + 0.41^2) / 2 = 0.16405
    x1, alpha = acc.tip_profile(x, Q, 0.405)
    np.testing.assert_allclose(alpha, (0.16405 - x1**2) / (0.405 - x1), rtol=1e-9)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda x, Q, t: acc.averaged_curvature(x, Q, 0.4, 0.4), r"\[x1, x2\].*x1 < x2"),
        (
            lambda x, Q, t: acc.averaged_curvatures(x, Q, [[0.3, 0.5], [0.4, 0.4]]),
            r"ranges\[1\]: needs x1 < x2",
        ),
        (
            lambda x, Q, t: acc.voltage(
                t, x, Q, 0.4, 0.4, acc.CircuitConstants(-5e-3, 2.6e-4, 5e4)
            ),
            r"\[x1, x2\]",
        ),
        (
            lambda x, Q, t: acc.voltages(
                t, x, Q, [[0.4, 0.4]], acc.CircuitConstants(-5e-3, 2.6e-4, 5e4)
            ),
            r"ranges\[0\]: needs x1 < x2",
        ),
        (
            lambda x, Q, t: acc.optimal_resistance(
                t, x, Q, 0.4, 0.4, acc.CircuitConstants(-5e-3, 2.6e-4, 1.0)
            ),
            r"\[x1, x2\].*x1 < x2",
        ),
        # C_p = c (x2 - x1) = 0 given directly
        (lambda x, Q, t: acc.one_way_voltage(t, Q[0], -5e-3, 0.0, 5e4), "C_p: must be positive"),
    ],
)
def test_an_electrode_of_no_length_is_refused_naming_the_argument(call, match):
    x = np.linspace(0.12, 0.7, 59)
    t = np.linspace(0.0, 1.0, 101)
    Q = np.outer(x, np.sin(2 * np.pi * 5 * t))
    with pytest.raises(ValueError, match=match):
        call(x, Q, t)
