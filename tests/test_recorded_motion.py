"""The recorded motion that replays a coupled run's beam in a fluid-only run."""

import numpy as np
import pytest

from openfoam_cases.prescribed import RecordedMotion, TravellingWave


def _recorded(tmp_path, wave, s, t):
    psi = np.array([wave.psi(s, ti) for ti in t])
    path = tmp_path / "beam.npz"
    np.savez(path, s=s + 0.12, t=t, psi=psi)  # stations as absolute arc length
    return RecordedMotion.from_npz(path)


def test_replays_a_sampled_field_to_its_interpolation_error(tmp_path):
    wave = TravellingWave(length=0.5, tip_rotation=0.4, frequency=2.0, wavelength=1.0)
    s = np.linspace(0.0, 0.5, 101)
    t = np.linspace(0.0, 1.0, 2001)
    rec = _recorded(tmp_path, wave, s, t)
    q = np.linspace(0.0, 0.5, 37)
    for ti in (0.0, 0.1234, 0.5, 0.99987):
        # linear in s between stations 5 mm apart, wavelength 1 m: error up to
        # theta (2 pi ds / wavelength)^2 / 8 = 4.9e-5; in t (dt 5e-4 at 2 Hz)
        # theta (2 pi f dt)^2 / 8 = 2.0e-6
        assert rec.psi(q, ti) == pytest.approx(wave.psi(q, ti), abs=6e-5)
        assert rec.psi(s, ti) == pytest.approx(wave.psi(s, ti), abs=2.5e-6)
    assert rec.psi(s, 2.0) == pytest.approx(wave.psi(s, 1.0), abs=1e-12)  # held at the end


def test_a_file_without_psi_is_refused(tmp_path):
    path = tmp_path / "beam.npz"
    np.savez(path, s=np.zeros(3), t=np.zeros(2))
    with pytest.raises(ValueError, match="no psi"):
        RecordedMotion.from_npz(path)
