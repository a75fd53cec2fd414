"""The flag's near-wall layer (openfoam_cases.geometry.spacing, fluid.layer): cell sizes as
blockMesh lays them from the segments, checked against the layer's definition, and the
levels as one family (each level's cells the coarse cells cut in about sqrt 2)."""

import numpy as np
import pytest

from openfoam_cases.geometry import MESH_LEVELS, spacing
from openfoam_cases.geometry.channel import ChannelLayer, channel

cell_sizes, wall_layer, two_ended = spacing.cell_sizes, spacing.wall_layer, spacing.two_ended
reverse, from_first_cell = spacing.reverse, spacing.from_first_cell
level_growth, level_first_cell = spacing.level_growth, spacing.level_first_cell


def test_a_layer_grows_from_its_first_cell_then_stays_even():
    # the default study's half-height at the coarse level: 0.3 m in 24 cells, 2 mm, 1.15
    h = np.array(cell_sizes(0.3, 24, wall_layer(0.3, 24, 2e-3, 1.15)))
    assert h.size == 24 and h.sum() == pytest.approx(0.3, rel=1e-12)
    assert h[0] == pytest.approx(2e-3, rel=1e-9)
    ratios = h[1:] / h[:-1]
    grown = np.flatnonzero(np.abs(ratios - 1.15) < 1e-9)
    # 1.15 a cell up to the even core, no jump larger than the growth, no shrinking
    assert grown.size >= 15 and np.all(ratios <= 1.15 + 1e-9) and np.all(ratios >= 1 - 1e-9)
    core = h[grown[-1] + 2 :]
    assert np.allclose(core, core[0]) and h[grown[-1] + 1] <= core[0] * (1 + 1e-9)


def test_a_mesh_too_coarse_for_the_growth_fills_at_the_growth_that_fits():
    # 6 cells from 8 mm cannot reach 0.3 m at 1.15: they grow at the rate that fills it
    h = np.array(cell_sizes(0.3, 6, wall_layer(0.3, 6, 8e-3, 1.15)))
    assert h.sum() == pytest.approx(0.3, rel=1e-9) and h[0] == pytest.approx(8e-3, rel=1e-6)
    r = h[1:] / h[:-1]
    assert np.allclose(r, r[0]) and r[0] > 1.15
    # a first cell no smaller than an even division: even cells
    assert cell_sizes(0.3, 6, wall_layer(0.3, 6, 0.06, 1.15)) == pytest.approx([0.05] * 6)


def test_two_ended_clusters_both_ends_and_reverse_walks_back():
    h = np.array(cell_sizes(0.58, 40, two_ended(0.58, 40, 4e-3, 1.15)))
    assert h.sum() == pytest.approx(0.58, rel=1e-12)
    assert h[0] == pytest.approx(4e-3, rel=1e-9) and h[-1] == pytest.approx(4e-3, rel=1e-9)
    assert np.allclose(h, h[::-1]) and h[20] > 4 * h[0]
    down = from_first_cell(1.3, 40, 4e-3)
    back = np.array(cell_sizes(1.3, 40, reverse(down)))
    assert back[-1] == pytest.approx(4e-3, rel=1e-6) and back.sum() == pytest.approx(1.3)


def test_every_level_cuts_the_coarse_cells():
    """Richardson's family: a level that refines by s puts s of its cells in each coarse
    cell, so the layer's nodes at the coarse level are nodes of fine (s = 2), and finer
    (s = 2 sqrt 2) holds 2 sqrt 2 cells a coarse cell."""
    coarse = np.cumsum([0.0, *cell_sizes(0.3, 24, wall_layer(0.3, 24, 2e-3, 1.15))])
    n_layer = 15  # the coarse layer's grown cells (the rest is the even core)
    for level, cells in (("fine", 48), ("finer", 68)):
        s = MESH_LEVELS[level]
        g = level_growth(1.15, s)
        first = level_first_cell(2e-3, 1.15, s)
        nodes = np.cumsum([0.0, *cell_sizes(0.3, cells, wall_layer(0.3, cells, first, g))])
        assert first * (g**s - 1) / (g - 1) == pytest.approx(2e-3, rel=1e-12)
        if level == "fine":  # every other node is a coarse node
            assert nodes[: 2 * n_layer : 2] == pytest.approx(coarse[:n_layer], rel=1e-9)
        else:  # the layer's thickness in cells scales with the level
            k = np.searchsorted(nodes, coarse[n_layer])
            assert k == pytest.approx(s * n_layer, abs=1.5)


def test_the_channels_layer_keeps_the_cell_count_and_moves_the_lumped_points_to_faces():
    plain = channel((0.12, 0.3), 0.58, -0.38, 2.0, 0.0, 0.6)
    layered = channel((0.12, 0.3), 0.58, -0.38, 2.0, 0.0, 0.6, layer=ChannelLayer(2e-3, 1.15, 4e-3))
    assert layered.mesh.n_cells == plain.mesh.n_cells == 4416
    faces = np.asarray(layered.beam_faces)
    assert faces[0] == 0 and faces[-1] == pytest.approx(0.58) and faces.size == 41
    assert faces[1] == pytest.approx(4e-3, rel=1e-9)
    # blockMesh's segments: fractions that sum to one, cell fractions exact for 24 cells
    below, above = layered.mesh.blocks[1].grading[1], layered.mesh.blocks[4].grading[1]
    for seg in (below, above):
        assert sum(f for f, _, _ in seg) == pytest.approx(1.0)
        assert all(abs(c * 24 - round(c * 24)) < 1e-9 for _, c, _ in seg)
    assert below == reverse(above)


def test_a_coarse_level_too_coarse_for_the_layer_is_refined_as_laid():
    """Turek-Hron's rows beside the flag: 90 mm in 6 coarse cells cannot hold a 2 mm first
    cell growing by 1.15 (it would need 10.3 mm), so the coarse cells grow at the rate that
    fills the edge, and level_layer cuts those cells on every level: coarse nodes are
    fine's (12 cells) and finest's (24). Filling each level anew at its own growth, as
    wall_layer alone does, would not."""
    length, first = 0.09, 2e-3
    coarse_h = np.array(cell_sizes(length, 6, spacing.level_layer(length, 6, 6, first, 1.15, 1.0)))
    r = coarse_h[1:] / coarse_h[:-1]
    assert coarse_h[0] == pytest.approx(first, rel=1e-9) and coarse_h.sum() == pytest.approx(length)
    assert np.allclose(r, r[0]) and r[0] > 1.8  # 2 (g^6 - 1) / (g - 1) = 90 at g = 1.84
    assert spacing.coarse_growth(length, 6, first, 1.15) == pytest.approx(r[0], rel=1e-9)
    coarse = np.cumsum([0.0, *coarse_h])
    for cells, s in ((12, 2.0), (24, 4.0)):
        segs = spacing.level_layer(length, 6, cells, first, 1.15, s)
        nodes = np.cumsum([0.0, *cell_sizes(length, cells, segs)])
        assert nodes[:: int(s)] == pytest.approx(coarse, abs=1e-12)
        assert nodes[1] == pytest.approx(level_first_cell(first, r[0], s), rel=1e-9)
        anew = wall_layer(length, cells, level_first_cell(first, 1.15, s), level_growth(1.15, s))
        anew_nodes = np.cumsum([0.0, *cell_sizes(length, cells, anew)])
        assert np.abs(anew_nodes[:: int(s)] - coarse).max() > 1e-3
    # where the coarse layer reaches its core, the channel's layer: the same segments
    for s, cells in ((1.0, 24), (2.0, 48)):
        ours = spacing.level_layer(0.3, 24, cells, first, 1.15, s)
        assert ours == wall_layer(
            0.3, cells, level_first_cell(first, 1.15, s), level_growth(1.15, s)
        )
    # a first cell no smaller than an even coarse cell: even on every level
    assert spacing.level_layer(length, 6, 12, 0.02, 1.15, 2.0) == [(1.0, 1.0, 1.0)]


def test_turek_hron_layer_at_the_same_cells_and_its_faces_along_the_flag():
    from openfoam_cases.geometry.turek_hron import turek_hron

    root = (0.05**2 - 0.01**2) ** 0.5
    clamp, length = (0.2 + root, 0.2), 0.4 - root
    plain = turek_hron(clamp, length)
    layered = turek_hron(clamp, length, layer=ChannelLayer(2e-3))
    assert layered.mesh.n_cells == plain.mesh.n_cells == 2096
    assert plain.beam_faces is None  # even lumped points, as before
    faces = np.asarray(layered.beam_faces)
    # 8 radial cells from the root to the box (0.1 - root), then 16 even to the tip
    assert faces.size == 8 + 16 + 1 and faces[-1] == pytest.approx(length)
    assert faces[1] == pytest.approx(2e-3, rel=1e-9)
    assert faces[8] == pytest.approx(0.1 - root) and np.diff(faces[8:]) == pytest.approx(0.3 / 16)
    with pytest.raises(ValueError, match="one of layer and wall_grading"):
        turek_hron(clamp, length, wall_grading=4.0, layer=ChannelLayer(2e-3))
