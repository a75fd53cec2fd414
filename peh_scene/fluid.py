"""The ``fluid:`` section of a scene: the flow around the beam and its OpenFOAM case.

The fluid is incompressible (pimpleFoam); ``density`` scales OpenFOAM's kinematic
pressure to pascal and ``viscosity / density`` is the kinematic viscosity of the case.
The default domain (``geometry: channel``) is our choice, the paper gives none: see
``openfoam_cases.geometry.channel``.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

__all__ = ["Fluid", "ChannelDomain", "ExistingCase", "NearWallLayer"]

PositiveFloat = Annotated[float, Field(gt=0.0)]
PositiveInt = Annotated[int, Field(gt=0)]


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, validate_default=True)


class ChannelDomain(_Section):
    """Bounds of the default channel (OpenFOAM x, y = the beam's x, z), m."""

    x_inlet: float = Field(default=-0.38, description="inlet plane x, m (0.5 m before the clamp)")
    x_outlet: float = Field(default=2.0, description="outlet plane x, m (1.3 m after the tip)")
    y_bottom: float = Field(default=0.0, description="bottom wall y, m")
    y_top: float = Field(default=0.6, description="top wall y, m")

    @model_validator(mode="after")
    def _ordered(self) -> ChannelDomain:
        if not self.x_inlet < self.x_outlet:
            raise ValueError(f"x_inlet={self.x_inlet} must be less than x_outlet={self.x_outlet}")
        if not self.y_bottom < self.y_top:
            raise ValueError(f"y_bottom={self.y_bottom} must be less than y_top={self.y_top}")
        return self


#: the coarse level's first cell at the flag when neither first_cell nor stokes_fraction is
#: given: about a sixth of the Stokes layer at the default study's 22-26 Hz
#: (docs/results.md "The mesh family"). On turek_hron the same 2 mm: a sixth of FSI2's
#: Stokes layer (12.8 mm at 1.93 Hz, nu 1e-3 m^2/s), a quarter of FSI3's (7.6 mm at 5.46 Hz)
#: and of the boundary layer's scale D / sqrt(Re) = 7.1 mm at FSI3's Re 200
DEFAULT_FIRST_CELL = 2.0e-3


class NearWallLayer(_Section):
    """The cells at the flag: a layer on both faces, optionally clustered at the ends.

    channel: the rows above and below the flag. turek_hron: the rows beside the flag (from
    its faces to the box around the cylinder, and on into the wake, even at the outlet)
    and, radially, the ring around the cylinder (openfoam_cases.geometry.turek_hron).
    Lengths are the coarse level's; each level divides them by its refinement and takes
    the growth's root, so every level cuts the coarse cells (Richardson's family).
    """

    first_cell: PositiveFloat | None = Field(
        default=None,
        description="height of the cells on the flag's faces (turek_hron: and on the "
        "cylinder) at the coarse level, m (none and no stokes_fraction: 2 mm, on both "
        "geometries)",
    )
    stokes_fraction: PositiveFloat | None = Field(
        default=None,
        description="the first cell as this fraction of the oscillating (Stokes) layer "
        "sqrt(2 nu / omega) at `frequency` (instead of first_cell)",
    )
    frequency: PositiveFloat | None = Field(
        default=None, description="flutter frequency of stokes_fraction, Hz (a first run's)"
    )
    growth: Annotated[float, Field(gt=1.0, le=1.3)] = Field(
        default=1.15,
        description="height ratio of neighbouring cells in the layer (coarse level), until "
        "they reach the even size that fills the rest of the half-height (on a mesh too "
        "coarse for that, the cells grow at the rate that fills it). turek_hron: its "
        "coarse level (6 cells over the 90 mm beside the flag, 8 from the cylinder to the "
        "box) is too coarse for that at a first cell under about 10 mm (3-7 mm at the "
        "cylinder), so there the coarse cells grow at the rate that fills the edge and "
        "every level cuts those cells (spacing.level_layer)",
    )
    end_cell: PositiveFloat | None = Field(
        default=None,
        description="length of the cells along the flag at its ends at the coarse level, m, "
        "growing by `growth` away from them (null, the default: even along the flag). "
        "channel: at the clamp and the tip, growing towards the middle; the columns up- "
        "and downstream start from them (the near wake as fine as the tip). 8 mm raised "
        "the coarse voltages 3 % at 7 % more time a step, side by side (2.06 coupling "
        "iterations a step against 2.01); 4 mm 5 % at 3.4 iterations, the tip's Courant "
        "number (docs/results.md 'The mesh family'). Off by default until the accuracy "
        "study says whether the family should have them. turek_hron: at the tip only, in "
        "the column from the box around the cylinder to the tip (16 coarse cells; the "
        "flag's root lies in the cylinder's layer), and the wake starts from the tip's "
        "cell; under about 5.4 mm the coarse column cannot reach an even core at 1.15",
    )

    @model_validator(mode="after")
    def _one_first_cell(self) -> NearWallLayer:
        if self.first_cell is not None and self.stokes_fraction is not None:
            raise ValueError("give one of first_cell (m) and stokes_fraction, not both")
        if self.stokes_fraction is not None and self.frequency is None:
            raise ValueError("stokes_fraction needs the flutter frequency (frequency, Hz)")
        if self.frequency is not None and self.stokes_fraction is None:
            raise ValueError("frequency is only used with stokes_fraction")
        return self

    def first_cell_height(self, kinematic_viscosity: float) -> float:
        """The coarse level's first cell, m."""
        if self.stokes_fraction is None:
            return DEFAULT_FIRST_CELL if self.first_cell is None else self.first_cell
        assert self.frequency is not None
        omega = 2.0 * math.pi * self.frequency
        return self.stokes_fraction * math.sqrt(2.0 * kinematic_viscosity / omega)


class ExistingCase(_Section):
    """A 2D incompressible OpenFOAM case of one's own, to be coupled as it is."""

    path: str = Field(description="case directory (with constant/polyMesh, 0/ and system/)")
    beam_patches: list[str] = Field(
        min_length=1, description="wall patches that move with the beam"
    )
    inlet_velocity_patch: str | None = Field(
        default=None, description="patch whose U value is set to inlet_velocity (none: keep 0/U)"
    )


class Fluid(_Section):
    """Flow condition, domain, mesh and PIMPLE numerics of the pimpleFoam case."""

    density: PositiveFloat = Field(default=20.0, description="fluid density rho, kg/m^3")
    viscosity: PositiveFloat = Field(default=0.2, description="dynamic viscosity mu, Pa s")
    inlet_velocity: PositiveFloat = Field(
        default=15.0,
        description="inlet speed, m/s (uniform; turek_hron: mean of the parabolic profile)",
    )
    geometry: Literal["channel", "turek_hron", "existing"] = Field(
        default="channel", description="built-in domain, or 'existing' for a case of one's own"
    )
    domain: ChannelDomain = Field(default_factory=ChannelDomain)
    case: ExistingCase | None = Field(default=None, description="with geometry: existing")
    mesh: Literal["coarse", "medium", "fine", "finer", "finest"] = Field(
        default="coarse", description="mesh level; each has about twice the cells of the one before"
    )
    cells_along_beam: PositiveInt | None = Field(
        default=None, description="overrides the mesh level: cells along the beam"
    )
    flag_thickness: Annotated[float, Field(ge=0.0)] = Field(
        default=0.0,
        description="channel: 0 for the beam as a zero-thickness baffle, else the "
        "thickness of a plate with half-circle ends in the flow, m",
    )
    wall_grading: Annotated[float, Field(ge=1.0)] = Field(
        default=1.0,
        description="turek_hron: outermost over wall cell size around the cylinder and "
        "beside the flag (1: uniform); a fixed factor on every level, the other way to "
        "grade than `layer` (give one of them). Grading 4 on FSI2 coarse was worse than "
        "uniform (docs/results.md)",
    )
    layer: NearWallLayer | None = Field(
        default_factory=NearWallLayer,
        description="channel: the flag's near-wall layer (by default at its defaults; null: "
        "the earlier mesh, cells graded towards the flag by a fixed factor of 3 a "
        "half-height). At the coarse level's cells it raised the voltages 8.5 % toward "
        "the converged values at the same cost (docs/results.md 'The mesh family'). "
        "turek_hron: none by default (the cells as wall_grading sets them); `layer: {}` "
        "lays it at its defaults beside the flag, on into the wake (even at the outlet), "
        "and radially around the cylinder, at the same cell count (instead of "
        "wall_grading). existing: none",
    )
    dt: PositiveFloat = Field(
        default=2.0e-4,
        description="fluid time step, s (with max_courant: the first and the largest step)",
    )
    max_courant: PositiveFloat | None = Field(
        default=None,
        description="adaptive time step: pimpleFoam's adjustTimeStep with this maxCo "
        "(none: fixed dt)",
    )
    ddt: Literal["backward", "Euler"] = Field(
        default="backward",
        description="time scheme of the fluid (backward: second order; Euler damps the wake)",
    )
    write_interval: PositiveFloat = Field(default=0.01, description="field output interval, s")
    outer_correctors: PositiveInt = Field(
        default=10, description="maximum PIMPLE outer correctors (= coupling iterations) a step"
    )
    outer_tolerance: PositiveFloat = Field(
        default=1e-4, description="initial residual of U and p that ends the outer loop"
    )
    outer_relative_tolerance: Annotated[float, Field(ge=0.0, lt=1.0)] = Field(
        default=0.0,
        description="PIMPLE's residualControl relTol for U and p: the outer loop also ends "
        "once their initial residuals fell below this fraction of the step's first ones "
        "(0: outer_tolerance alone). For prescribed motion; in a coupled run it ends the outer "
        "loop before the coupling converges (0.02: every step unconverged after 2 iterations)",
    )
    correctors: PositiveInt = Field(default=3, description="PIMPLE pressure correctors")
    mesh_flux_tolerance: PositiveFloat = Field(
        default=1e-5,
        description="tolerance of correctPhi's pcorr solve after each mesh motion (GAMG's "
        "normalised residual, which starts at 1 on every corrector, also when the mesh "
        "did not move)",
    )
    pressure_tolerance: PositiveFloat = Field(
        default=1e-7,
        description="absolute tolerance of every pressure solve (GAMG's normalised "
        "residual); the outer loop ends on outer_tolerance of the initial residuals",
    )
    pressure_relative_tolerance: Annotated[float, Field(ge=0.0, lt=1.0)] = Field(
        default=0.01,
        description="relTol of the pressure solves before the last one of the outer loop "
        "(pFinal solves to pressure_tolerance)",
    )
    non_orthogonal_correctors: Annotated[int, Field(ge=0)] = Field(
        default=1, description="non-orthogonal correctors"
    )
    lumped_points: Annotated[int, Field(ge=2)] | None = Field(
        default=None,
        description="lumped points along the beam (none: beam nodes thinned to at most one per "
        "two fluid cells along the beam)",
    )
    mesh_motion: Literal["laplacian", "sbr_stress", "rbf"] = Field(
        default="laplacian",
        description="mesh motion solver: displacementLaplacian or displacementSBRStress, "
        "both with quadratic inverse-distance diffusivity from the beam (SBR keeps the mesh "
        "valid at larger tip rotations, but its explicit part moves the mesh again on every "
        "outer corrector, so PIMPLE's residuals stall: up to outer_correctors a step), or "
        "rbf: our rbfBeamDisplacement (thin-plate-spline interpolation from the beam's and "
        "the walls' points, the beam's rotation carried by rbf_layer; needs the library "
        "that 'python -m openfoam_cases build-library' builds)",
    )
    rbf_layer: Annotated[float, Field(ge=0.0, lt=0.5)] = Field(
        default=0.005,
        description="rbf: control points this far from the beam (a fraction of its "
        "length) on both sides and beyond its ends take the rigid motion of their "
        "section, so that cells near the beam turn with it instead of shearing by its "
        "rotation (0: the beam's displacement alone)",
    )
    rbf_sliding_walls: bool = Field(
        default=True,
        description="rbf: points of straight walls, inlets and outlets normal to x or y "
        "slide along them (off: held in place, which shears the cells next to a wall as "
        "the beam drags the field past it)",
    )
    viscous_traction: bool = Field(
        default=True,
        description="add wall shear stress to the beam load (lagged one step); off: the "
        "pressure load alone",
    )
    wall_gradient: Literal["first_order", "second_order"] = Field(
        default="first_order",
        description="the wall-normal velocity gradient of the viscous traction: "
        "first_order, OpenFOAM's wallShearStress (the one-sided difference from the first "
        "cell's centre to the wall, low by about half the first cell over the profile's "
        "curvature length: 5.7 % in a 12 mm Stokes layer on the coarse 2 mm layer); or "
        "second_order, our secondOrderWallShearStress (a quadratic through the wall and "
        "the centres of the first two cells along the normal, exact for a parabola; 0.7 % "
        "there; needs the library that 'python -m openfoam_cases build-library' builds). "
        "second_order is the measured candidate for the default, which waits for a "
        "coupled run (tests/test_wall_gradient.py)",
    )

    @model_validator(mode="after")
    def _case_matches_geometry(self) -> Fluid:
        if self.geometry == "existing" and self.case is None:
            raise ValueError("geometry 'existing' needs a case: {path, beam_patches}")
        if self.geometry != "turek_hron" and self.wall_grading != 1.0:
            raise ValueError(
                f"wall_grading is only used with geometry 'turek_hron' (got '{self.geometry}')"
            )
        if self.geometry != "channel" and "layer" not in self.model_fields_set:
            self.layer = None  # the default is the channel's
        if self.geometry == "existing" and self.layer is not None:
            raise ValueError(
                "layer is only used with geometries 'channel' and 'turek_hron' (got 'existing')"
            )
        if self.geometry == "turek_hron" and self.layer is not None and self.wall_grading != 1.0:
            raise ValueError(
                f"give one of layer and wall_grading with geometry 'turek_hron', not both "
                f"(got wall_grading={self.wall_grading:g} and a layer): both set the cells "
                "at the walls"
            )
        if self.geometry != "channel" and self.flag_thickness != 0.0:
            raise ValueError(
                f"flag_thickness is only used with geometry 'channel' (got '{self.geometry}')"
            )
        if self.geometry != "existing" and self.case is not None:
            raise ValueError(
                f"case is only used with geometry 'existing' (got geometry '{self.geometry}')"
            )
        steps = self.write_interval / self.dt
        if self.max_courant is None and abs(steps - round(steps)) > 1e-6 * steps:
            # a fixed step writes the fluid at the first step past each interval (1.00001
            # for 7e-5 from 0.99), where the beam's checkpoint is not: no restart point
            n = math.ceil(steps)  # the suggestions step no longer than asked
            raise ValueError(
                f"dt: {self.dt:g} s is not a whole fraction of write_interval "
                f"{self.write_interval:g} s ({steps:.4g} steps), so the fluid's write times "
                f"miss the beam's checkpoints and the run could not be resumed; use "
                f"write_interval / n, e.g. {self.write_interval / n:.6g} s (n = {n}) or "
                f"{self.write_interval / (n + 1):.6g} s (n = {n + 1})"
            )
        return self
