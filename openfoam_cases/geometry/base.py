"""A 2D block-structured mesh description, extruded one cell thick for blockMesh.

A geometry module (``channel``, ``turek_hron``) fills a :class:`BlockMesh2D` with
vertices in the (x, y) plane, quadrilateral blocks and boundary edges; this module
turns it into a ``blockMeshDict`` mapping with the front and back faces as one
``empty`` patch. Zero-thickness walls inside the domain are described as
:class:`Baffle` segments and cut by ``topoSet`` + ``createBaffles`` after blockMesh.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

__all__ = ["Block", "Edges", "Patch", "Baffle", "BlockMesh2D", "Geometry", "MESH_LEVELS"]

#: Refinement factor per direction of each mesh level (the cell count doubles per level;
#: finer has about the paper's 1e5 degrees of freedom, finest four times fine's cells).
MESH_LEVELS: dict[str, float] = {
    "coarse": 1.0,
    "medium": 2.0**0.5,
    "fine": 2.0,
    "finer": 2.0**1.5,
    "finest": 4.0,
}


@dataclass(frozen=True)
class Edges:
    """Two spacings of one block direction, one on each of its two edges in the plane
    (blockMesh's ``edgeGrading``; the cells inside blend from one to the other).

    Attributes
    ----------
    first : on the edge from corner 0 (0 -> 1 along the first direction, 0 -> 3 along
        the second)
    second : on the opposite edge (3 -> 2 along the first direction, 1 -> 2 along the
        second)
    """

    first: Any
    second: Any


@dataclass(frozen=True)
class Block:
    """A quadrilateral block.

    Attributes
    ----------
    corners : 4 vertex indices, counterclockwise in (x, y)
    cells : (nx, ny) cell counts along the first (corner 0 -> 1) and second edge
    grading : (gx, gy) grading of each direction: an expansion ratio (last cell /
        first cell), or blockMesh's segments ``[(length fraction, cell fraction,
        expansion), ...]`` (``spacing``), both for the direction's two edges
        (simpleGrading), or :class:`Edges` for one on each (edgeGrading)
    """

    corners: tuple[int, int, int, int]
    cells: tuple[int, int]
    grading: tuple[Any, Any] = (1.0, 1.0)


@dataclass(frozen=True)
class Patch:
    """A boundary patch: OpenFOAM type and the block edges (i, j) it consists of.

    Edges are given with the domain on their left (counterclockwise boundary walk), so
    the extruded face normals point out of the domain.
    """

    name: str
    type: str
    edges: tuple[tuple[int, int], ...]


@dataclass(frozen=True)
class Baffle:
    """A zero-thickness wall along internal block faces on the segment start -> end.

    ``upper`` / ``lower`` name the wall patches on the left / right side of the
    segment (seen walking from start to end).
    """

    start: tuple[float, float]
    end: tuple[float, float]
    upper: str
    lower: str


@dataclass
class BlockMesh2D:
    """Vertices (m), blocks, boundary patches, arcs and baffles of a 2D mesh.

    ``depth`` is the extrusion thickness in z (m); forces on the patches are per depth.
    """

    vertices: list[tuple[float, float]] = field(default_factory=list)
    blocks: list[Block] = field(default_factory=list)
    patches: list[Patch] = field(default_factory=list)
    arcs: list[tuple[tuple[int, int], tuple[float, float]]] = field(default_factory=list)
    baffles: list[Baffle] = field(default_factory=list)
    depth: float = 0.01

    def add_vertex(self, x: float, y: float) -> int:
        """Append a vertex and return its index."""
        self.vertices.append((float(x), float(y)))
        return len(self.vertices) - 1

    @property
    def n_cells(self) -> int:
        return sum(b.cells[0] * b.cells[1] for b in self.blocks)

    def block_mesh_dict(self) -> dict[str, Any]:
        """The ``system/blockMeshDict`` entries (for foamlib)."""
        n = len(self.vertices)
        verts = [[x, y, 0.0] for x, y in self.vertices] + [
            [x, y, self.depth] for x, y in self.vertices
        ]
        blocks: list[Any] = []
        for b in self.blocks:
            a, c1, c2, c3 = b.corners
            blocks += [
                "hex",
                [a, c1, c2, c3, a + n, c1 + n, c2 + n, c3 + n],
                [b.cells[0], b.cells[1], 1],
                *_block_grading(b.grading),
            ]
        edges: list[Any] = []
        for (i, j), (x, y) in self.arcs:
            edges += ["arc", i, j, [x, y, 0.0], "arc", i + n, j + n, [x, y, self.depth]]
        boundary: list[Any] = []
        for p in self.patches:
            faces = [[i, j, j + n, i + n] for i, j in p.edges]
            boundary.append((p.name, {"type": p.type, "faces": faces}))
        empty = []
        for b in self.blocks:
            a, c1, c2, c3 = b.corners
            empty.append([a, c3, c2, c1])
            empty.append([a + n, c1 + n, c2 + n, c3 + n])
        boundary.append(("frontAndBack", {"type": "empty", "faces": empty}))
        return {
            "scale": 1,
            "vertices": verts,
            "blocks": blocks,
            "edges": edges,
            "boundary": boundary,
            "mergePatchPairs": [],
        }


def _block_grading(grading: tuple[Any, Any]) -> list[Any]:
    """``simpleGrading (gx gy 1)``, or ``edgeGrading`` with its twelve edges where a
    direction has :class:`Edges`: 0-1, 3-2, 7-6, 4-5 (x), 0-3, 1-2, 5-6, 4-7 (y), then z
    (4-7 are 0-3 extruded, so the back edges repeat the front ones)."""
    if not any(isinstance(g, Edges) for g in grading):
        return ["simpleGrading", [_grading(grading[0]), _grading(grading[1]), 1]]
    edges: list[Any] = []
    for g in grading:
        first, second = (g.first, g.second) if isinstance(g, Edges) else (g, g)
        first, second = _grading(first), _grading(second)
        edges += [first, second, second, first]
    return ["edgeGrading", [*edges, 1, 1, 1, 1]]


def _grading(g: Any) -> Any:
    """One direction's simpleGrading entry: a ratio, or blockMesh's list of segments."""
    if isinstance(g, int | float):
        return float(g)
    segments = [[float(v) for v in seg] for seg in g]
    return segments[0][2] if len(segments) == 1 else segments


@dataclass
class Geometry:
    """What a geometry module hands to the case builder.

    Attributes
    ----------
    name : geometry name ("channel", "turek_hron")
    mesh : the block mesh
    inlet, outlet : patch names of the uniform inlet and zero-pressure outlet
    walls : fixed no-slip walls (pointDisplacement zero)
    beam_patches : wall patches that move with the beam (lumpedPointDisplacement)
    cells_along_beam : fluid cells along the beam (sets the lumped-point spacing)
    beam_faces : arc lengths from the clamp of the edges of the fluid faces along the
        beam, m (None: even cells), where the lumped points may sit
    description : one line for logs and the case manifest
    inlet_profile : "uniform", or "parabolic" (mean speed = the inlet velocity)
    """

    name: str
    mesh: BlockMesh2D
    inlet: str
    outlet: str
    walls: tuple[str, ...]
    beam_patches: tuple[str, ...]
    cells_along_beam: int
    beam_faces: tuple[float, ...] | None = None
    description: str = ""
    inlet_profile: str = "uniform"
