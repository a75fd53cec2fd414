"""pimpleFoam cases for the beam and the fluid side of the file exchange.

Knows nothing of the beam solver: it exchanges lumped-point positions and rotations
for pressure forces and moments (and, when asked, viscous traction lagged one step).

Command line (``python -m openfoam_cases ...``):

* ``build SCENE.yaml --out CASE``: a complete case from the scene's ``fluid:`` section
  (channel, Turek-Hron, or a case of one's own), checkMesh summary on stderr;
* ``build-shim``: compile the poll shim (``shim/fastsleep.c``) into ~/.cache/peh-acc;
* ``check-mesh CASE [--time T]``: checkMesh verdict and quality figures;
* ``prescribed CASE --end-time T``: run the case with a prescribed flapping motion.

Python::

    case = build_case(scene, "run/fluid")
    with FluidRun(case) as fluid:
        while (ex := fluid.wait_forces()) is not None:
            fluid.send_motion(points, angles)
"""

from .builder import BuildError, build_case
from .case import FluidCase
from .checkmesh import MeshReport, check_mesh
from .foam import FoamError, have_openfoam
from .prescribed import PrescribedResult, TravellingWave, run_prescribed
from .run import Exchange, FluidDiverged, FluidFailed, FluidOptions, FluidRun, Timings
from .shim import build_shim, find_shim

__all__ = [
    "BuildError",
    "Exchange",
    "FluidCase",
    "FluidDiverged",
    "FluidFailed",
    "FluidOptions",
    "FluidRun",
    "FoamError",
    "MeshReport",
    "PrescribedResult",
    "Timings",
    "TravellingWave",
    "build_case",
    "build_shim",
    "check_mesh",
    "find_shim",
    "have_openfoam",
    "run_prescribed",
]
