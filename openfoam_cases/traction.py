"""Viscous traction on the beam: wall shear stress sampled every step, lumped to the points.

forces.out holds the pressure part only. When a scene asks for viscous traction the case
gets two function objects: ``wallShearStress`` on the beam patches and a ``surfaces``
sampler writing it with the patch faces (VTK) every time step. At each new time step the
sampler's latest output (the step just finished) is read, each face's force
``-rho * tau_w * A`` (OpenFOAM's wall shear stress is kinematic and acts on the fluid) is
given to the nearest lumped point, and the sum is handed over with every exchange of the
new step: viscous traction lags one step behind.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from .foam import time_directories

__all__ = ["traction_functions", "TractionSampler", "SAMPLER"]

#: Name of the sampling function object (its output is postProcessing/<SAMPLER>/<time>/).
SAMPLER = "beamShearSample"


def traction_functions(patches: list[str]) -> dict[str, Any]:
    """Function objects computing and sampling wall shear stress on ``patches``."""
    return {
        "beamShear": {
            "type": "wallShearStress",
            "libs": ["fieldFunctionObjects"],
            "patches": list(patches),
            "writeControl": "writeTime",
            "log": False,
        },
        SAMPLER: {
            "type": "surfaces",
            "libs": ["sampling"],
            "writeControl": "timeStep",
            "writeInterval": 1,
            "surfaceFormat": "vtk",
            "interpolationScheme": "cellPoint",
            "fields": ["wallShearStress"],
            "surfaces": {
                p: {"type": "patch", "patches": [p], "interpolate": False} for p in patches
            },
        },
    }


class TractionSampler:
    """Reads the sampled wall shear stress and lumps it onto the lumped points.

    Parameters
    ----------
    case_path : the case directory
    patches : beam patches
    rho : fluid density, kg/m^3
    """

    def __init__(self, case_path: Path, patches: list[str], rho: float):
        self.root = Path(case_path) / "postProcessing" / SAMPLER
        self.patches = list(patches)
        self.rho = rho
        self._faces: tuple[np.ndarray, np.ndarray] | None = None  # centres (m, 2), force (m, 2)
        self.time: float | None = None

    def _latest(self) -> Path | None:
        if not self.root.is_dir():
            return None
        times = time_directories(self.root)
        return times[-1][1] if times else None

    def update(self) -> None:
        """Read the latest sampled step (call at a new time step)."""
        import pyvista as pv

        latest = self._latest()
        if latest is None:
            self._faces = None
            return
        centres, forces = [], []
        for p in self.patches:
            path = latest / f"{p}.vtp"
            if not path.is_file():
                raise FileNotFoundError(f"{path}: no wall shear stress sample for patch {p}")
            surf = pv.read(path)
            area = surf.compute_cell_sizes(length=False, area=True, volume=False)["Area"]
            tau = np.asarray(surf.cell_data["wallShearStress"])[:, :2]
            centres.append(np.asarray(surf.cell_centers().points)[:, :2])
            forces.append(-self.rho * tau * area[:, None])
        self._faces = (np.vstack(centres), np.vstack(forces))
        self.time = float(latest.name)

    def lumped(self, points: np.ndarray) -> np.ndarray:
        """Viscous force at each lumped point, per mesh depth.

        Parameters
        ----------
        points : (n, 2) current lumped-point positions, m

        Returns
        -------
        (n, 2) N (zeros before the first sample)
        """
        points = np.asarray(points, dtype=float)
        out = np.zeros_like(points)
        if self._faces is None:
            return out
        centres, forces = self._faces
        d2 = ((centres[:, None, :] - points[None, :, :]) ** 2).sum(axis=2)
        np.add.at(out, d2.argmin(axis=1), forces)
        return out
