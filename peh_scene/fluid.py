"""The ``fluid:`` section of a scene: the flow around the beam and its OpenFOAM case."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field

__all__ = ["Fluid"]

PositiveFloat = Annotated[float, Field(gt=0.0)]


class Fluid(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, validate_default=True)

    density: PositiveFloat = Field(default=20.0, description="fluid density rho, kg/m^3")
    viscosity: PositiveFloat = Field(default=0.2, description="dynamic viscosity mu, Pa s")
    inlet_velocity: PositiveFloat = Field(default=15.0, description="uniform inlet speed, m/s")
    geometry: Literal["channel", "turek_hron"] = "channel"
    mesh: Literal["coarse", "medium", "fine"] = "coarse"
    dt: PositiveFloat = Field(default=2.0e-4, description="fluid time step, s")
    write_interval: PositiveFloat = Field(default=0.01, description="field output interval, s")
    viscous_traction: bool = Field(
        default=False, description="add wall shear stress to the beam load (lagged one step)"
    )
