"""Set a built channel case to another flow condition (inlet speed, density, viscosity).

For a warm start from a neighbouring condition's limit cycle: the mesh, the motion and
the flow field at the start time stay; the inlet, nu = mu / rho and the densities that
turn kinematic pressure into pascal (coupler and forces function object) change. The flow
then adjusts within about one flow-through time.
"""

from __future__ import annotations

import json
from pathlib import Path

from foamlib import FoamCase, FoamFieldFile, FoamFile

from peh_io import write_json

from .case import MANIFEST_NAME, Manifest

__all__ = ["retarget_condition"]

#: the only patch whose value is the inlet speed (a channel case; Turek-Hron's inlet is a
#: parabola written point by point, and a case of one's own names its own)
INLET = "inlet"


def retarget_condition(
    case: Path, time_dir: Path, inlet_velocity: float, density: float, viscosity: float
) -> None:
    """Rewrite the condition of ``case`` whose fields start from ``time_dir``."""
    case = Path(case)
    manifest = Manifest.read(case / MANIFEST_NAME)
    if manifest.geometry != "channel":
        raise ValueError(
            f"warm start across fluid conditions: only the channel geometry (got "
            f"'{manifest.geometry}')"
        )
    with FoamFieldFile(Path(time_dir) / "U") as f:
        f.boundary_field[INLET]["value"] = [float(inlet_velocity), 0.0, 0.0]
    with FoamFile(case / "constant/transportProperties") as f:
        f["nu"] = float(viscosity) / float(density)
    with FoamFile(case / "system/lumpedPointMovement") as f:
        f["forces"]["rhoRef"] = float(density)
    with FoamCase(case).control_dict as f:
        functions = f["functions"]
        for name in list(functions):
            if functions[name].get("type") == "forces":
                functions[name]["rhoInf"] = float(density)
    data = json.loads((case / MANIFEST_NAME).read_text())
    data.update(inlet_velocity=inlet_velocity, density=density, viscosity=viscosity)
    write_json(case / MANIFEST_NAME, data)
