"""Turek-Hron FSI2 on the coarse mesh, coupled: the published limit cycle, and no return of
the short-wave break-up (a zig-zag of the beam at twice the lumped-point spacing).

With rho_inf 0.9 and no reuse of past steps the coarse run broke up at about 4.1 s: the
zig-zag grew in the run's ``short_wave_rotation`` from 3e-3 rad to 0.14 rad (see
config/scenes/turek_hron_fsi2.yaml). With today's defaults (reuse 8, zone rotations,
viscous traction) even rho_inf 0.9 stays smooth to 4.3 s (at most 1.5e-3 rad, no
unconverged step); the scene's 0.6 gives 1.2e-3. A change that brings the zig-zag back
(the integrator, the interface map, the rotations handed to the fluid) fails here.
"""

from pathlib import Path

import pytest

from beam_solver.coupling.run_fsi import run_fsi
from openfoam_cases import have_openfoam
from peh_scene import load_scene

pytestmark = [
    pytest.mark.openfoam,
    pytest.mark.slow,
    pytest.mark.skipif(not have_openfoam("pimpleFoam"), reason="pimpleFoam not on PATH"),
]

FSI2 = Path(__file__).resolve().parents[1] / "config/scenes/turek_hron_fsi2.yaml"

#: Turek & Hron (2006), Table 12, finest level: u_y of point A, amplitude and frequency.
PUBLISHED_AMPLITUDE_M = 80.6e-3
PUBLISHED_FREQUENCY_HZ = 2.0

#: A smooth bend of the flapping flag gives h^2 |psi''| / 2, a zig-zag of amplitude e adds
#: 2 e. Measured to 4.5 s with the scene as it is: 1.2e-3 rad (at 2.6 s). The break-up
#: grew to 0.14 rad; 15.6 m/s on the paper's flag reached 9e-3 rad in an episode of
#: unconverged steps. Either fails here.
ZIG_ZAG_RAD = 5e-3


def test_fsi2_coarse_reaches_the_published_limit_cycle_without_a_zig_zag(tmp_path):
    """Measured (4.5 s, 2250 steps; the FSI2 record ran 4 s in 9 min): no unconverged step,
    short-wave rotation 1.2e-3 rad, u_y amplitude 75.4 mm (-6.5 %) at 1.966 Hz (-1.7 %)
    from 2.47 s: the coarse mesh with viscous traction (without it 79.0 mm, 1.974 Hz)."""
    scene = load_scene(FSI2, ["time.end=4.5"])  # past the 4.07 s where rho_inf 0.9 broke
    summary = run_fsi(scene, tmp_path / "fsi2", progress=False)
    assert summary["coupling"]["unconverged_steps"] == 0
    zig_zag = summary["short_wave_rotation"]
    assert zig_zag["max_rad"] < ZIG_ZAG_RAD, zig_zag
    lco = summary["lco"]
    assert lco["reached"], lco
    assert lco["tip_amplitude_m"] == pytest.approx(PUBLISHED_AMPLITUDE_M, rel=0.08)
    assert lco["frequency_hz"] == pytest.approx(PUBLISHED_FREQUENCY_HZ, rel=0.03)
