"""One-dimensional cell spacings for block edges, as blockMesh multi-grading segments.

A near-wall layer is defined by its first cell and its growth a cell; past the point
where the growing cells reach the size that fills the rest evenly, the cells stay that
size. A level that refines the mesh by ``s`` takes the growth's ``s``-th root and a first
cell such that ``s`` of its cells fill the coarse first cell, so its cells are the
coarse cells each cut in ``s`` (the family that Richardson extrapolation assumes).

A spacing is a list of :data:`Segment` ``(length fraction, cell fraction, expansion)``
entries, the form of blockMesh's ``simpleGrading`` with several segments on an edge;
expansion is the last over the first cell of the segment, along the edge.

Where the coarse level has too few cells for the layer (its cells cannot reach the even
core at the layer's growth), :func:`level_layer` takes the growth the coarse cells do
take, the one that fills the edge, as the family's: every level then cuts those coarse
cells, instead of filling the edge at a growth of its own.
"""

from __future__ import annotations

import math

from scipy.optimize import brentq

__all__ = [
    "Segment",
    "wall_layer",
    "two_ended",
    "from_first_cell",
    "reverse",
    "cell_sizes",
    "level_growth",
    "level_first_cell",
    "coarse_growth",
    "level_layer",
]

Segment = tuple[float, float, float]


def _layer_length(first: float, growth: float, n: int) -> float:
    if n <= 0:
        return 0.0
    if abs(growth - 1.0) < 1e-12:
        return first * n
    return first * (growth**n - 1.0) / (growth - 1.0)


def wall_layer(length: float, cells: int, first: float, growth: float) -> list[Segment]:
    """Cells growing by ``growth`` from ``first`` at the start, then even to the end.

    Where that many cells cannot reach the end at that growth (a mesh coarser than the
    layer was designed for), they grow at the rate that just fills the edge; where the
    first cell is no smaller than an even division, the cells are even.
    """
    if cells < 2 or first * cells >= length:
        return [(1.0, 1.0, 1.0)]
    if _layer_length(first, growth, cells) <= length:
        return from_first_cell(length, cells, first)
    # the largest layer whose last cell is still no larger than the even core after it
    n_layer = 1
    for n in range(1, cells):
        core = (length - _layer_length(first, growth, n)) / (cells - n)
        if first * growth ** (n - 1) <= core:
            n_layer = n
        else:
            break
    grown = _layer_length(first, growth, n_layer)
    segments: list[Segment] = [(grown / length, n_layer / cells, growth ** (n_layer - 1))]
    if n_layer < cells:
        segments.append((1.0 - grown / length, 1.0 - n_layer / cells, 1.0))
    return segments


def _solve_growth(length: float, cells: int, first: float) -> float:
    """The growth (above or below 1) whose ``cells`` cells from ``first`` fill ``length``."""
    if first * cells > length:  # shrinking cells
        lo, hi = 1e-6, 1.0 - 1e-12
    else:
        lo, hi = 1.0 + 1e-12, 2.0
        while _layer_length(first, hi, cells) < length:
            hi *= 2.0
    return brentq(lambda g: _layer_length(first, g, cells) - length, lo, hi, xtol=1e-14)


def from_first_cell(length: float, cells: int, first: float) -> list[Segment]:
    """One geometric segment whose first cell is ``first`` (growing or shrinking)."""
    if abs(first * cells - length) < 1e-12 * length:
        return [(1.0, 1.0, 1.0)]
    return [(1.0, 1.0, _solve_growth(length, cells, first) ** (cells - 1))]


def two_ended(length: float, cells: int, end: float, growth: float) -> list[Segment]:
    """Cells clustered to ``end`` at both ends of the edge, even in the middle."""
    half_cells = cells // 2
    first = wall_layer(0.5 * length, half_cells, end, growth)
    second = wall_layer(0.5 * length, cells - half_cells, end, growth)
    head = [(lf * 0.5, cf * half_cells / cells, e) for lf, cf, e in first]
    tail = [(lf * 0.5, cf * (cells - half_cells) / cells, e) for lf, cf, e in second]
    return head + reverse(tail)


def reverse(segments: list[Segment]) -> list[Segment]:
    """The same spacing walked from the other end."""
    return [(lf, cf, 1.0 / e) for lf, cf, e in reversed(segments)]


def cell_sizes(length: float, cells: int, segments: list[Segment]) -> list[float]:
    """Cell sizes along the edge, as blockMesh lays them (for checks and the lumped points).

    Each segment gets ``round(cell fraction * cells)`` cells (the fractions this module
    writes are exact) and its cells grow geometrically by its expansion.
    """
    sizes: list[float] = []
    for lf, cf, e in segments:
        n = round(cf * cells)
        seg = lf * length
        if n == 1:
            sizes.append(seg)
            continue
        r = e ** (1.0 / (n - 1))
        h0 = seg / n if abs(r - 1.0) < 1e-12 else seg * (r - 1.0) / (r**n - 1.0)
        sizes.extend(h0 * r**k for k in range(n))
    return sizes


def level_growth(growth: float, refinement: float) -> float:
    """The growth a cell at a level that refines the coarse cells by ``refinement``."""
    return math.exp(math.log(growth) / refinement)


def level_first_cell(first: float, growth: float, refinement: float) -> float:
    """The first cell at a level that refines the coarse cells by ``refinement``: the
    coarse first cell spread over ``refinement`` cells growing by :func:`level_growth`,
    so that the layer's coarse nodes are nodes of every level that doubles the cells."""
    g = level_growth(growth, refinement)
    return first * (g - 1.0) / (g**refinement - 1.0)


def coarse_growth(length: float, cells: int, first: float, growth: float) -> float:
    """The growth a cell of the coarse layer that :func:`wall_layer` lays: ``growth``
    where ``cells`` cells from ``first`` reach the even core, else the growth that just
    fills ``length`` (1: even cells, a first cell no smaller than an even division)."""
    if cells < 2 or first * cells >= length:
        return 1.0
    if _layer_length(first, growth, cells) > length:
        return growth
    return _solve_growth(length, cells, first)


def level_layer(
    length: float, coarse_cells: int, cells: int, first: float, growth: float, refinement: float
) -> list[Segment]:
    """The layer of an edge at a level of ``cells`` cells that refines the coarse level
    (``coarse_cells`` cells, first cell ``first``, ``growth``) by ``refinement``.

    The family's growth is the coarse layer's (:func:`coarse_growth`), so a coarse level
    too coarse for ``growth`` is refined as laid, not filled anew on each level: at twice
    the coarse cells every other node is a coarse node, and the first cell is
    :func:`level_first_cell` of that growth.
    """
    g = coarse_growth(length, coarse_cells, first, growth)
    if g == 1.0 or cells < 2:
        return [(1.0, 1.0, 1.0)]
    g_level = level_growth(g, refinement)
    h = level_first_cell(first, g, refinement)
    if abs(_layer_length(h, g_level, cells) - length) <= 1e-9 * length:
        return from_first_cell(length, cells, h)  # the coarse fill, cut: one segment
    return wall_layer(length, cells, h, g_level)
