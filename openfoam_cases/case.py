"""A built case on disk: its directory, what the builder recorded, and queries on it."""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from peh_io import write_json

from .lumped_point import LumpedAxis

__all__ = ["FluidCase", "Manifest", "MANIFEST_NAME"]

#: File in the case directory where the builder records what the coupling needs.
MANIFEST_NAME = "peh-case.json"


@dataclass
class Manifest:
    """What the builder knows about a case and the run needs.

    Attributes
    ----------
    geometry : "channel", "turek_hron" or "existing"
    description : one line
    beam_patches : patches moving with the beam
    depth : mesh thickness in z, m (forces are per depth)
    origin : (x, y) of the clamp, m
    direction : undeformed beam axis angle from +x, rad
    z : z of the lumped points, m
    s : arc lengths of the lumped points from the clamp, m
    density : kg/m^3
    viscosity : dynamic, Pa s
    inlet_velocity : m/s
    dt : s
    cells : number of cells
    viscous_traction : wall shear stress sampled on the beam patches every step
    """

    geometry: str
    description: str
    beam_patches: list[str]
    depth: float
    origin: tuple[float, float]
    direction: float
    z: float
    s: list[float]
    density: float
    viscosity: float
    inlet_velocity: float
    dt: float
    cells: int
    viscous_traction: bool = False

    @property
    def axis(self) -> LumpedAxis:
        return LumpedAxis(tuple(self.origin), self.direction, self.z)

    def write(self, path: Path) -> None:
        write_json(path, asdict(self))

    @classmethod
    def read(cls, path: Path) -> Manifest:
        path = Path(path)
        try:
            data: dict[str, Any] = json.loads(path.read_text())
        except FileNotFoundError:
            raise FileNotFoundError(
                f"{path}: no case manifest; build the case with 'python -m openfoam_cases build'"
            ) from None
        return cls(**data)


class FluidCase:
    """A pimpleFoam case built for the beam coupling: its folder and its manifest."""

    def __init__(self, path: str | Path):
        self.path = Path(path).resolve()
        self.manifest = Manifest.read(self.path / MANIFEST_NAME)
        self.mesh_report = None

    def __repr__(self) -> str:
        return f"FluidCase({str(self.path)!r}: {self.manifest.description})"

    @property
    def comms(self) -> Path:
        return self.path / "comms"

    @property
    def n_points(self) -> int:
        return len(self.manifest.s)

    @property
    def s(self) -> np.ndarray:
        """(n,) arc lengths of the lumped points from the clamp, m."""
        return np.asarray(self.manifest.s, dtype=float)

    def rest_points(self) -> np.ndarray:
        """(n, 2) undeformed lumped-point positions (x, y), m."""
        return self.manifest.axis.points(self.s)
