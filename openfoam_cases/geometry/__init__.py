"""Geometries of the fluid domain, one small module each, and the choice by scene."""

from __future__ import annotations

from peh_scene import Scene

from .base import MESH_LEVELS, Baffle, Block, BlockMesh2D, Geometry, Patch
from .channel import ChannelLayer, channel

#: Cells along the beam on each geometry's coarse level (``cells_along_beam`` scales it).
COARSE_CELLS_ALONG_BEAM = {"channel": 40, "turek_hron": 24}

__all__ = [
    "COARSE_CELLS_ALONG_BEAM",
    "MESH_LEVELS",
    "Baffle",
    "Block",
    "BlockMesh2D",
    "Geometry",
    "Patch",
    "geometry_for",
]


def geometry_for(scene: Scene, refinement: float) -> Geometry:
    """The built-in geometry named by ``scene.fluid.geometry`` around ``scene.beam``.

    Raises
    ------
    ValueError
        When the beam does not fit the geometry (the message says why).
    """
    fluid = scene.fluid
    beam = scene.beam
    assert fluid is not None
    layer = None
    if fluid.layer is not None:
        layer = ChannelLayer(
            first_cell=fluid.layer.first_cell_height(fluid.viscosity / fluid.density),
            growth=fluid.layer.growth,
            end_cell=fluid.layer.end_cell,
        )
    if fluid.geometry == "channel":
        if abs(beam.direction) > 1e-12:
            raise ValueError(
                f"the channel needs a beam along +x (beam.direction=0), got {beam.direction}; "
                "bring your own case for an inclined beam"
            )
        d = fluid.domain
        return channel(
            tuple(beam.clamp),
            beam.length,
            d.x_inlet,
            d.x_outlet,
            d.y_bottom,
            d.y_top,
            refinement,
            thickness=fluid.flag_thickness,
            layer=layer,
        )
    if fluid.geometry == "turek_hron":
        from .turek_hron import turek_hron

        if abs(beam.direction) > 1e-12:
            raise ValueError(
                f"the Turek-Hron flag lies along +x, got beam.direction={beam.direction}"
            )
        return turek_hron(
            tuple(beam.clamp),
            beam.length,
            refinement,
            wall_grading=fluid.wall_grading,
            layer=layer,
        )
    raise ValueError(f"unknown geometry '{fluid.geometry}'")
