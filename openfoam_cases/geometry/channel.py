"""Default domain: a 2D channel with the beam as a zero-thickness baffle on its axis.

Our choice (the paper gives no fluid domain). Uniform inlet on the left, zero-pressure
outlet on the right, no-slip walls at the bottom and top; the beam runs from the clamp
to the tip along +x and is cut into the mesh as two wall patches sharing points,
``flapTop`` (fluid above) and ``flapBottom`` (fluid below). Six blocks::

    y_top    +--------+-----------------+------------------+
             |   0    |        1        |        2         |
    y_beam   +--------+=================+------------------+   (==== the beam)
             |   3    |        4        |        5         |
    y_bottom +--------+-----------------+------------------+
           x_inlet  x_clamp          x_tip              x_outlet

Cells are uniform along the beam and graded geometrically towards it in the other
blocks. The coarse level has 40 cells along the beam and 4416 cells in all; each level
multiplies the cells per direction by sqrt(2) (``MESH_LEVELS``).

With a ``thickness`` above zero the beam is a thin plate instead: a row of cells as thick
as the plate runs upstream and downstream of it, and the plate's two ends are half
circles, so no cell corner sits at a sharp edge. The tip is at clamp + (length, 0); the
round leading edge reaches ``thickness / 2`` upstream of the clamp and is the fixed wall
``flapRoot``; the beam patches are ``flapTop``, ``flapBottom`` and ``flapTip``::

    y_top    +--------+-----------------+------------------+
             |   0    |        1        |        2         |
    y_beam+h +--------(=================)------------------+
             |   3    |     (plate)     |        4         |
    y_beam-h +--------(=================)------------------+
             |   5    |        6        |        7         |
    y_bottom +--------+-----------------+------------------+
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import accumulate

from .base import Baffle, Block, BlockMesh2D, Geometry, Patch
from .spacing import (
    Segment,
    cell_sizes,
    from_first_cell,
    level_first_cell,
    level_growth,
    reverse,
    two_ended,
)
from .spacing import wall_layer as _wall_layer

__all__ = ["channel", "ChannelLayer", "COARSE_CELLS", "PLATE_CELLS"]

#: Coarse-level cell counts: upstream, along the beam, downstream, each half-height.
COARSE_CELLS = {"upstream": 12, "beam": 40, "downstream": 40, "half_height": 24}

#: Coarse-level cells across the plate's thickness in the rows before and behind it.
PLATE_CELLS = 2

#: Expansion ratios (largest cell / cell next to the beam) of the graded blocks.
GRADING = {"upstream": 4.0, "downstream": 4.0, "transverse": 3.0}


@dataclass(frozen=True)
class ChannelLayer:
    """The near-wall layer of the flag, in coarse-level lengths (spacing.level_first_cell).

    The Turek-Hron geometry takes the same layer (``turek_hron``: there also on the
    cylinder, and ``end_cell`` at the tip only).

    Attributes
    ----------
    first_cell : height of the cell on the flag's faces, m
    growth : height ratio of neighbouring cells in the layer, until they reach the even
        size that fills the rest of the half-height
    end_cell : length of the cells at the clamp and the tip along the beam, m, growing by
        ``growth`` to the middle (None: even along the beam); the columns upstream and
        downstream start from the beam's end cells, so the near wake is as fine as the tip
    """

    first_cell: float
    growth: float = 1.15
    end_cell: float | None = None


Grading = float | list[Segment]


def _cells(key: str, refinement: float) -> int:
    """Cells of a block direction at ``refinement`` (at least two)."""
    return max(2, round(COARSE_CELLS[key] * refinement))


def _columns(
    x_edges: tuple[float, float, float, float],
    refinement: float,
    layer: ChannelLayer | None,
) -> tuple[tuple[int, int, int], tuple[Grading, Grading, Grading], list[float]]:
    """Cells and grading of the upstream, beam and downstream columns, and the beam's cells."""
    nx = tuple(_cells(k, refinement) for k in ("upstream", "beam", "downstream"))
    up, length, down = (x_edges[i + 1] - x_edges[i] for i in range(3))
    if layer is None:
        gx: tuple[Grading, Grading, Grading] = (
            1.0 / GRADING["upstream"],
            1.0,
            GRADING["downstream"],
        )
        return nx, gx, [length / nx[1]] * nx[1]
    growth = level_growth(layer.growth, refinement)
    if layer.end_cell is None:
        along: Grading = [(1.0, 1.0, 1.0)]
    else:
        end = level_first_cell(layer.end_cell, layer.growth, refinement)
        along = two_ended(length, nx[1], end, growth)
    beam_cells = cell_sizes(length, nx[1], along)
    # the columns beside the beam start from its end cells and grow away from it
    upstream = reverse(from_first_cell(up, nx[0], beam_cells[0]))
    downstream = from_first_cell(down, nx[2], beam_cells[-1])
    return nx, (upstream, along, downstream), beam_cells


def _rows(
    half_height: tuple[float, float], refinement: float, layer: ChannelLayer | None
) -> tuple[int, Grading, Grading]:
    """Cells a half-height and the grading of the rows below and above the flag."""
    ny = _cells("half_height", refinement)
    if layer is None:
        return ny, 1.0 / GRADING["transverse"], GRADING["transverse"]
    growth = level_growth(layer.growth, refinement)
    first = level_first_cell(layer.first_cell, layer.growth, refinement)
    below = _wall_layer(half_height[0], ny, first, growth)
    above = _wall_layer(half_height[1], ny, first, growth)
    return ny, reverse(below), above


def _stations(cells: list[float]) -> tuple[float, ...]:
    """Arc lengths from the clamp of the fluid faces' edges along the beam."""
    return tuple(float(s) for s in accumulate(cells, initial=0.0))


def channel(
    clamp: tuple[float, float],
    length: float,
    x_inlet: float,
    x_outlet: float,
    y_bottom: float,
    y_top: float,
    refinement: float = 1.0,
    depth: float = 0.01,
    thickness: float = 0.0,
    layer: ChannelLayer | None = None,
) -> Geometry:
    """The channel around a beam lying along +x.

    Parameters
    ----------
    clamp : (x, y) of the clamped end, m
    length : beam length, m (the tip is at clamp + (length, 0))
    x_inlet, x_outlet, y_bottom, y_top : channel bounds, m
    refinement : cells per direction relative to the coarse level (1, sqrt 2, 2, ...)
    depth : extrusion thickness in z, m
    thickness : 0 for a zero-thickness baffle, else the plate's thickness, m
    layer : the flag's near-wall layer (None: the blocks graded by ``GRADING``)

    Raises
    ------
    ValueError
        When the beam does not lie strictly inside the channel, or the layer does not fit.
    """
    xc, yc = clamp
    xt = xc + length
    problems = []
    if not x_inlet < xc:
        problems.append(f"x_inlet={x_inlet} must lie upstream of the clamp x={xc}")
    if not xt < x_outlet:
        problems.append(f"x_outlet={x_outlet} must lie downstream of the tip x={xt:g}")
    if not y_bottom < yc < y_top:
        problems.append(
            f"the beam at y={yc} must lie between y_bottom={y_bottom} and y_top={y_top}"
        )
    if thickness < 0.0 or thickness >= 0.2 * length:
        problems.append(
            f"thickness={thickness} must lie in [0, {0.2 * length:g}) m (a fifth of the length)"
        )
    elif not (y_bottom < yc - 0.5 * thickness and yc + 0.5 * thickness < y_top):
        problems.append(f"a plate {thickness} m thick does not fit between the walls")
    if problems:
        raise ValueError("channel: " + "; ".join(problems))
    if thickness > 0.0:
        return _channel_with_plate(
            clamp,
            length,
            x_inlet,
            x_outlet,
            y_bottom,
            y_top,
            refinement,
            depth,
            thickness,
            layer,
        )

    xs = (x_inlet, xc, xt, x_outlet)
    ys = (y_bottom, yc, y_top)
    mesh = BlockMesh2D(depth=depth)
    v = [[mesh.add_vertex(x, y) for x in xs] for y in ys]  # v[j][i]
    nx, gx, beam_cells = _columns(xs, refinement, layer)
    ny, *gy = _rows((yc - y_bottom, y_top - yc), refinement, layer)
    for j in range(2):
        for i in range(3):
            corners = (v[j][i], v[j][i + 1], v[j + 1][i + 1], v[j + 1][i])
            mesh.blocks.append(Block(corners, (nx[i], ny), (gx[i], gy[j])))
    mesh.patches = [
        Patch("inlet", "patch", ((v[2][0], v[1][0]), (v[1][0], v[0][0]))),
        Patch("outlet", "patch", ((v[0][3], v[1][3]), (v[1][3], v[2][3]))),
        Patch("bottom", "wall", tuple((v[0][i], v[0][i + 1]) for i in range(3))),
        Patch("top", "wall", tuple((v[2][i + 1], v[2][i]) for i in range(3))),
    ]
    mesh.baffles = [Baffle((xc, yc), (xt, yc), upper="flapTop", lower="flapBottom")]
    return Geometry(
        name="channel",
        mesh=mesh,
        inlet="inlet",
        outlet="outlet",
        walls=("bottom", "top"),
        beam_patches=("flapTop", "flapBottom"),
        cells_along_beam=nx[1],
        beam_faces=_stations(beam_cells),
        description=(
            f"channel x [{x_inlet:g}, {x_outlet:g}] y [{y_bottom:g}, {y_top:g}] m, "
            f"baffle beam ({xc:g}, {yc:g}) -> ({xt:g}, {yc:g}) m, {mesh.n_cells} cells"
        ),
    )


def _channel_with_plate(
    clamp: tuple[float, float],
    length: float,
    x_inlet: float,
    x_outlet: float,
    y_bottom: float,
    y_top: float,
    refinement: float,
    depth: float,
    thickness: float,
    layer: ChannelLayer | None,
) -> Geometry:
    """The channel around a plate of ``thickness`` with half-circle ends (module docstring)."""
    xc, yc = clamp
    h = 0.5 * thickness
    xt = xc + length

    # the flat faces run from the clamp to where the tip's half circle starts
    xs = (x_inlet, xc, xt - h, x_outlet)
    ys = (y_bottom, yc - h, yc + h, y_top)
    mesh = BlockMesh2D(depth=depth)
    v = [[mesh.add_vertex(x, y) for x in xs] for y in ys]  # v[j][i]
    nx, gx, beam_cells = _columns(xs, refinement, layer)
    half, below, above = _rows((yc - h - y_bottom, y_top - yc - h), refinement, layer)
    ny = (half, max(1, round(PLATE_CELLS * refinement)), half)
    gy = (below, 1.0, above)
    for j in range(3):
        for i in range(3):
            if (i, j) == (1, 1):
                continue  # the plate
            corners = (v[j][i], v[j][i + 1], v[j + 1][i + 1], v[j + 1][i])
            mesh.blocks.append(Block(corners, (nx[i], ny[j]), (gx[i], gy[j])))
    # half circles: the edges bulge into the rows before and behind the plate
    mesh.arcs = [((v[1][1], v[2][1]), (xc - h, yc)), ((v[1][2], v[2][2]), (xt, yc))]
    mesh.patches = [
        Patch("inlet", "patch", tuple((v[j + 1][0], v[j][0]) for j in range(3))),
        Patch("outlet", "patch", tuple((v[j][3], v[j + 1][3]) for j in range(3))),
        Patch("bottom", "wall", tuple((v[0][i], v[0][i + 1]) for i in range(3))),
        Patch("top", "wall", tuple((v[3][i + 1], v[3][i]) for i in range(3))),
        Patch("flapRoot", "wall", ((v[1][1], v[2][1]),)),
        Patch("flapTop", "wall", ((v[2][1], v[2][2]),)),
        Patch("flapBottom", "wall", ((v[1][2], v[1][1]),)),
        Patch("flapTip", "wall", ((v[2][2], v[1][2]),)),
    ]
    return Geometry(
        name="channel",
        mesh=mesh,
        inlet="inlet",
        outlet="outlet",
        walls=("bottom", "top", "flapRoot"),
        beam_patches=("flapTop", "flapBottom", "flapTip"),
        cells_along_beam=nx[1],
        beam_faces=_stations(beam_cells),
        description=(
            f"channel x [{x_inlet:g}, {x_outlet:g}] y [{y_bottom:g}, {y_top:g}] m, "
            f"plate beam {thickness:g} m thick with round ends ({xc:g}, {yc:g}) -> "
            f"({xt:g}, {yc:g}) m, {mesh.n_cells} cells"
        ),
    )
