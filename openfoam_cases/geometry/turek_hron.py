"""The Turek-Hron FSI benchmark domain: a rigid cylinder with a thin flag behind it.

Turek & Hron (2006): channel 2.5 x 0.41 m, cylinder of radius 0.05 m centred 0.2 m from
the inlet and 0.2 m from the bottom wall, flag 0.35 x 0.02 m attached to the cylinder's
downstream side, parabolic inlet profile of the given mean speed. Here the flag is the
beam: its root is the scene's clamp and its length the beam length, and the cylinder and
channel are placed around it in the benchmark's proportions (with the clamp at
(0.2 + sqrt(0.05^2 - 0.01^2), 0.2) and length 0.35 + 0.05 - sqrt(0.05^2 - 0.01^2) the
domain is the benchmark's exactly). The flag's three faces are the beam patches
``flagTop``, ``flagBottom`` and ``flagTip``; the cylinder is the fixed wall ``cylinder``.

Blocks: an O-grid ring of five blocks around the cylinder inside a square box (the flag
root cuts the ring on the right), then a structured channel around the box and the flag::

    +------+--------+-----------+-------------------+
    |      |        |           |                   |
    +------+--------+-----------+-------------------+
    |      | ring   |           |                   |
    |      |  ( )====================  flag         |
    |      |        |           |                   |
    +------+--------+-----------+-------------------+
    |      |        |           |                   |
    +------+--------+-----------+-------------------+

The cells at the walls: even by default, or graded by one factor (``wall_grading``), or a
designed near-wall layer (``layer``, a first cell and a growth in coarse-level lengths, as
the channel's; :func:`_layer_spacings`). The layer grows from the flag's faces in the
rows beside it (and on into the wake, blending to even cells at the outlet), radially
from the cylinder in the ring, and along the arc from the flag root in the two ring
blocks beside the flag, whose box edges are those rows' edges. The coarse level is too
coarse for a layer that reaches an even core (6 cells over the 90 mm beside the flag), so
its cells grow at the rate that fills each edge and every level cuts them
(``spacing.level_layer``): the coarse nodes are nodes of fine and finest.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from itertools import accumulate

from .base import Block, BlockMesh2D, Edges, Geometry, Patch
from .channel import ChannelLayer
from .spacing import Segment, cell_sizes, from_first_cell, level_layer, reverse

__all__ = ["turek_hron", "RADIUS", "THICKNESS", "REFERENCE", "REFERENCE_2006"]

#: The benchmark's answer today: u_y of point A (the flag tip) as mean, amplitude (m) and
#: frequency (Hz), from Featflow's tables (FSI2 level 4, dt 0.0005 s; FSI3 level 4+0, dt
#: 0.00025 s), as solids4foam's verification README
#: (tutorials/fluidSolidInteraction/HronTurek/verification) quotes them, with an
#: uncertainty of about 1-2 %. They supersede REFERENCE_2006.
REFERENCE = {
    "fsi2": {"mean_m": 1.30e-3, "amplitude_m": 81.6e-3, "frequency_hz": 1.93, "dt_s": 5.0e-4},
    "fsi3": {"mean_m": 1.47e-3, "amplitude_m": 34.99e-3, "frequency_hz": 5.46, "dt_s": 2.5e-4},
}
#: Turek & Hron (2006), Tables 12 (FSI2) and 13 (FSI3), finest level: kept as history.
REFERENCE_2006 = {
    "fsi2": {"mean_m": 1.23e-3, "amplitude_m": 80.6e-3, "frequency_hz": 2.0},
    "fsi3": {"mean_m": 1.48e-3, "amplitude_m": 34.38e-3, "frequency_hz": 5.3},
}

RADIUS = 0.05  #: cylinder radius, m
THICKNESS = 0.02  #: flag thickness, m
BOX = 0.1  #: half-width of the square box around the cylinder, m
UPSTREAM, DOWNSTREAM = 0.2, 2.3  #: channel ends from the cylinder centre, m
BELOW, ABOVE = 0.2, 0.21  #: channel walls from the cylinder centre, m

#: Coarse-level cells: quarter arc, flag-side arc, flag thickness, radial, along the flag
#: (box to tip), wake, below, above, upstream of the box.
COARSE = {"q": 12, "r": 6, "t": 2, "rad": 8, "f": 16, "w": 40, "b": 6, "a": 6, "u": 6}

Grading = float | list[Segment] | Edges


def turek_hron(
    clamp: tuple[float, float],
    length: float,
    refinement: float = 1.0,
    depth: float = 0.01,
    wall_grading: float = 1.0,
    layer: ChannelLayer | None = None,
) -> Geometry:
    """The benchmark domain around a flag from ``clamp`` (its root on the cylinder) along +x.

    Parameters
    ----------
    clamp : (x, y) of the flag root on the cylinder surface, m
    length : flag length from the root to the tip, m
    refinement : cells per direction relative to the coarse level
    depth : extrusion thickness in z, m
    wall_grading : size of the outermost over the wall cell, radially around the cylinder
        and normal to the flag up to the box (1: uniform); the same cell count resolves
        the boundary layers that shed the vortices
    layer : a designed near-wall layer instead of ``wall_grading`` (coarse-level lengths,
        as the channel's; None: ``wall_grading``): see :func:`_layer_spacings`

    Raises
    ------
    ValueError
        When the flag does not reach beyond the box around the cylinder, or both
        ``layer`` and a ``wall_grading`` are given.
    """
    if layer is not None and wall_grading != 1.0:
        raise ValueError(
            f"give one of layer and wall_grading (got wall_grading={wall_grading:g} and "
            "a layer): both set the cells at the walls"
        )
    h = THICKNESS / 2
    root = math.sqrt(RADIUS**2 - h**2)
    cx, cy = clamp[0] - root, clamp[1]
    x_tip = clamp[0] + length
    if not x_tip > cx + BOX + 0.01:
        raise ValueError(
            f"the flag tip x={x_tip:g} must lie beyond the box around the cylinder "
            f"(x > {cx + BOX + 0.01:g}); beam.length={length} is too short"
        )

    def n(key: str) -> int:
        return max(1, round(COARSE[key] * refinement))

    m = BlockMesh2D(depth=depth)
    V = m.add_vertex

    def on_circle(deg: float) -> tuple[float, float]:
        a = math.radians(deg)
        return (cx + RADIUS * math.cos(a), cy + RADIUS * math.sin(a))

    def arc_mid(deg0: float, deg1: float) -> tuple[float, float]:
        return on_circle(0.5 * (deg0 + deg1))

    ang = math.degrees(math.asin(h / RADIUS))
    # cylinder points
    c_at = V(*on_circle(ang))  # flag root, top
    c45, c135, c225, c315 = (V(*on_circle(d)) for d in (45, 135, 225, 315))
    c_ab = V(*on_circle(-ang))  # flag root, bottom
    # box points
    x0, x1 = cx - BOX, cx + BOX
    y0, y1 = cy - BOX, cy + BOX
    b_ll, b_lr, b_ur, b_ul = V(x0, y0), V(x1, y0), V(x1, y1), V(x0, y1)
    b_rt, b_rb = V(x1, cy + h), V(x1, cy - h)
    x_out = cx + DOWNSTREAM
    sp = _layer_spacings(layer, refinement, n, x_tip - x1, x_out - x_tip, BOX - root, ang)
    # ring blocks (radial direction = second index: cylinder -> box)
    G = float(wall_grading)
    # (arc ends), (box ends), arc angles, cell key, grading along the arc: the two blocks
    # beside the flag have their small cells at the flag, like the channel rows beside it
    # (their box edges are those rows' edges)
    ring = [
        ((c45, c135), (b_ur, b_ul), 45, 135, "q", 1.0),
        ((c135, c225), (b_ul, b_ll), 135, 225, "q", 1.0),
        ((c225, c315), (b_ll, b_lr), 225, 315, "q", 1.0),
        ((c315, c_ab), (b_lr, b_rb), 315, 360 - ang, "r", G),
        ((c_at, c45), (b_rt, b_ur), ang, 45, "r", 1.0 / G),
    ]
    flag_side = {c_at, c_ab}
    for (a0, a1), (o0, o1), d0, d1, key, g_arc in ring:
        if sp is None:
            grading: tuple[Grading, Grading] = (g_arc, G)
        else:
            # radially the layer from the cylinder on each radial edge (a1 -> o1 first);
            # along the arc the flag-side blocks' layer from the flag root
            radial = Edges(*(sp.flag_radial if c in flag_side else sp.radial for c in (a1, a0)))
            along: Grading = 1.0
            if key == "r":
                at_start = a1 == c_ab  # the lower block starts at the flag, the upper ends
                arc, box = sp.root_arc, sp.row
                along = Edges(*(q if at_start else reverse(q) for q in (arc, box)))
            grading = (along, radial)
        m.blocks.append(Block((a1, a0, o0, o1), (n(key), n("rad")), grading))
        m.arcs.append(((a0, a1), arc_mid(d0, d1)))
    # channel grid outside the box
    xs = [cx - UPSTREAM, x0, x1, x_tip, x_out]
    ys = [cy - BELOW, y0, cy - h, cy + h, y1, cy + ABOVE]
    grid: dict[tuple[int, int], int] = {
        (1, 1): b_ll, (2, 1): b_lr, (2, 2): b_rb, (2, 3): b_rt, (2, 4): b_ur, (1, 4): b_ul,
    }  # fmt: skip

    def g(i: int, j: int) -> int:
        if (i, j) not in grid:
            grid[(i, j)] = V(xs[i], ys[j])
        return grid[(i, j)]

    # columns: upstream, box, box to tip, wake; rows: below, y0..-h, flag, +h..y1, above
    nx = [n("u"), n("q"), n("f"), n("w")]
    ny = [n("b"), n("r"), n("t"), n("r"), n("a")]
    wake = 4.0  # expansion ratio along the wake
    if sp is None:
        gy_row: dict[int, Grading] = {1: 1.0 / G, 3: G}  # beside the flag: small at the flag
        gy_wake = gy_row
        gx_flag, gx_wake = 1.0, wake
    else:
        gy_row = {1: reverse(sp.row), 3: sp.row}
        # the wake's rows start from the layer at the tip and end even at the outlet
        gy_wake = {j: Edges(q, 1.0) for j, q in gy_row.items()}
        gx_flag = 1.0 if sp.along is None else sp.along
        gx_wake = wake if sp.wake is None else sp.wake

    def block(
        i0: int, j0: int, i1: int, j1: int, cells: tuple[int, int], gx: Grading = 1.0
    ) -> None:
        corners = (g(i0, j0), g(i1, j0), g(i1, j1), g(i0, j1))
        rows = gy_wake if i0 == 3 else gy_row
        gy = rows.get(j0, 1.0) if j1 == j0 + 1 else 1.0
        m.blocks.append(Block(corners, cells, (gx, gy)))

    block(0, 0, 1, 1, (nx[0], ny[0]))
    block(0, 1, 1, 4, (nx[0], n("q")))  # left of the box, over its whole height
    block(0, 4, 1, 5, (nx[0], ny[4]))
    block(1, 0, 2, 1, (nx[1], ny[0]))  # below and above the box
    block(1, 4, 2, 5, (nx[1], ny[4]))
    for j in (0, 1, 3, 4):  # beside the flag (row 2 is the flag)
        block(2, j, 3, j + 1, (nx[2], ny[j]), gx_flag)
    for j in range(5):
        block(3, j, 4, j + 1, (nx[3], ny[j]), gx_wake)
    # patches (edges with the domain on their left)
    inlet = [(g(0, 5), g(0, 4)), (g(0, 4), g(0, 1)), (g(0, 1), g(0, 0))]
    outlet = [(g(4, j), g(4, j + 1)) for j in range(5)]
    bottom = [(g(i, 0), g(i + 1, 0)) for i in range(4)]
    top = [(g(i + 1, 5), g(i, 5)) for i in range(4)]
    cylinder = [(c135, c45), (c225, c135), (c315, c225), (c_ab, c315), (c45, c_at)]
    flag_top = [(g(3, 3), g(2, 3)), (b_rt, c_at)]
    flag_bottom = [(c_ab, b_rb), (g(2, 2), g(3, 2))]
    flag_tip = [(g(3, 2), g(3, 3))]
    m.patches = [
        Patch("inlet", "patch", tuple(inlet)),
        Patch("outlet", "patch", tuple(outlet)),
        Patch("bottom", "wall", tuple(bottom)),
        Patch("top", "wall", tuple(top)),
        Patch("cylinder", "wall", tuple(cylinder)),
        Patch("flagTop", "wall", tuple(flag_top)),
        Patch("flagBottom", "wall", tuple(flag_bottom)),
        Patch("flagTip", "wall", tuple(flag_tip)),
    ]
    faces = None
    layered = ""
    if sp is not None:
        assert layer is not None
        # the flag's faces: the ring's radial edge from the root to the box, then the column
        cells = [
            *cell_sizes(BOX - root, n("rad"), sp.flag_radial),
            *cell_sizes(x_tip - x1, n("f"), [(1.0, 1.0, 1.0)] if sp.along is None else sp.along),
        ]
        faces = tuple(float(v) for v in accumulate(cells, initial=0.0))
        layered = f", flag layer {1e3 * layer.first_cell:.3g} mm (coarse) by {layer.growth:g}"
        if layer.end_cell is not None:
            layered += f", tip cells {1e3 * layer.end_cell:.3g} mm"
    return Geometry(
        name="turek_hron",
        mesh=m,
        inlet="inlet",
        outlet="outlet",
        walls=("bottom", "top", "cylinder"),
        beam_patches=("flagTop", "flagBottom", "flagTip"),
        cells_along_beam=n("f") + n("rad"),
        beam_faces=faces,
        description=(
            f"Turek-Hron: cylinder r={RADIUS} at ({cx:.4g}, {cy:.4g}) m, flag {length:.4g} x "
            f"{THICKNESS} m, channel {UPSTREAM + DOWNSTREAM:g} x {BELOW + ABOVE:g} m, "
            f"{m.n_cells} cells{layered}"
        ),
        inlet_profile="parabolic",
    )


@dataclass(frozen=True)
class _Spacings:
    """The layer's edges at one level, each walked from its wall (segments)."""

    row: list[Segment]  # beside the flag, flag face -> box edge (rows 1 and 3)
    radial: list[Segment]  # ring, cylinder -> box corner (45, 135, 225, 315 degrees)
    flag_radial: list[Segment]  # ring, flag root -> box along the flag's faces
    root_arc: list[Segment]  # cylinder, flag root -> 45 / 315 degrees
    along: list[Segment] | None  # box -> tip (end_cell; None: even)
    wake: list[Segment] | None  # tip -> outlet (end_cell; None: the fixed expansion)


def _layer_spacings(
    layer: ChannelLayer | None,
    refinement: float,
    n: Callable[[str], int],
    flag_column: float,
    wake: float,
    flag_radial: float,
    root_deg: float,
) -> _Spacings | None:
    """The near-wall layer's spacings (None: no layer).

    Every edge at a wall takes :func:`spacing.level_layer`: the layer's first cell and
    growth on the coarse level's cells of that edge, refined by ``refinement``. Beside the
    flag (rows 1 and 3, ``n("r")`` cells over the 90 mm from the flag face to the box
    edge) the cells grow from the flag; the ring's radial edges (``n("rad")``) grow from
    the cylinder, the ones along the flag's faces from its root; the two ring blocks
    beside the flag grow along the arc from the flag root, on their box edges as the rows
    they join (the same edge) and on the cylinder with the same first cell over the
    shorter arc. With ``end_cell`` the column beside the flag (box to tip, ``n("f")``)
    ends at the tip in cells of ``end_cell`` and the wake starts from the tip's cell.

    blockMesh blends the spacing inside a block from its two edges' length fractions: the
    quarter blocks' radial lines are shorter at 90, 180 and 270 degrees than at the
    corners (0.05 m against 0.091 m), so the cylinder's first cell there is 0.55 of the
    layer's (and so are the other cells of those lines); along the flag's faces and at the
    block corners it is the layer's.
    """
    if layer is None:
        return None

    def lay(edge: float, key: str, first: float) -> list[Segment]:
        return level_layer(edge, COARSE[key], n(key), first, layer.growth, refinement)

    first = layer.first_cell
    along = wake_x = None
    if layer.end_cell is not None:
        along = reverse(lay(flag_column, "f", layer.end_cell))
        tip = cell_sizes(flag_column, n("f"), along)[-1]
        wake_x = from_first_cell(wake, n("w"), tip)
    return _Spacings(
        row=lay(BOX - THICKNESS / 2, "r", first),
        radial=lay(BOX * math.sqrt(2.0) - RADIUS, "rad", first),
        flag_radial=lay(flag_radial, "rad", first),
        root_arc=lay(RADIUS * math.radians(45.0 - root_deg), "r", first),
        along=along,
        wake=wake_x,
    )
