"""The coupling, not the fluid's own residuals, decides when a step is done: with a loose
PIMPLE tolerance (a slow flow's small residuals meet it while the interface still moves)
every step still ends converged, because the outer loop may end only after a corrector
whose mesh-motion solve had nothing to do (cellDisplacement in residualControl)."""

import shutil
from pathlib import Path

import pytest

from beam_solver.coupling.run_fsi import run_fsi
from peh_scene import load_scene

ROOT = Path(__file__).resolve().parents[1]

pytestmark = [
    pytest.mark.openfoam,
    pytest.mark.skipif(shutil.which("pimpleFoam") is None, reason="pimpleFoam not on PATH"),
]


def test_a_loose_fluid_tolerance_does_not_end_a_step_before_the_coupling(tmp_path):
    # measured: without cellDisplacement in residualControl 50 of these 50 steps ended
    # unconverged after 2.4 correctors; with it none, at 4.1 coupling iterations a step
    scene = load_scene(ROOT / "config/scenes/smoke_fsi.yaml", [
        "fluid.outer_tolerance=0.05", "coupling.tolerance=1e-6", "time.end=0.5",
        "time.settle=null"])  # fmt: skip
    summary = run_fsi(scene, tmp_path / "run", progress=False)
    c = summary["coupling"]
    assert c["steps"] == 50
    assert c["unconverged_steps"] == 0, c
    assert c["iterations_mean"] > 3  # what 1e-6 takes here: the loop did not stop early
    assert c["outer_correctors_mean"] < scene.fluid.outer_correctors  # and still ends
