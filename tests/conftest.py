import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from peh_scene import parse_scene
from peh_scene.model import Beam

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def scene():
    """Build a scene from keyword sections (the defaults fill the rest)."""

    def make(**sections):
        return parse_scene(sections)

    return make


def snakemake(*args, cwd, **kw):
    """Snakemake on the project's Snakefile in ``cwd``; the finished process."""
    cmd = [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), *args]
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, **kw)


@pytest.fixture(scope="session")
def smoke_study(tmp_path_factory):
    """The smoke study (config/smoke.yaml) with a condition that does not flutter beside
    its own, both confirmed: run once for the end-to-end, no-flutter, rerun and report
    tests. The still condition is the smoke scene without its base excitation and a short
    pulse, on layers four times as stiff: its period halved, so its motion dies out in
    half the steps."""
    if shutil.which("pimpleFoam") is None:
        pytest.skip("no pimpleFoam")
    work = tmp_path_factory.mktemp("smoke")
    cfg = yaml.safe_load((ROOT / "config/smoke.yaml").read_text())
    cfg["scene"] = str(ROOT / cfg["scene"])
    layers = Beam().layers.model_dump()  # the scene's (default) layers, four times as stiff
    stiff = {k: {**v, "E": 4.0 * v["E"]} for k, v in layers.items()}
    cfg["conditions"]["still"] = {
        "loads.base_acceleration": None, "time.end": 4.0, "beam.layers": stiff,
        "loads.pulse": {"force": 0.2, "start": 0.0, "duration": 0.05},
    }  # fmt: skip
    cfg["confirm"] = ["slow", "still"]
    path = work / "smoke.yaml"
    path.write_text(yaml.safe_dump(cfg))
    run = snakemake("--configfile", str(path), "--cores", "2", cwd=work)
    assert run.returncode == 0, run.stderr[-3000:]
    return work, path


@pytest.fixture(scope="session")
def library():
    """Our OpenFOAM library (openfoam_cases.foam_lib), built by .ci/setup: its path."""
    from openfoam_cases.foam_lib import find_library

    path = find_library()
    if path is None:
        pytest.fail("our OpenFOAM library is not built: python -m openfoam_cases build-library")
    return path
