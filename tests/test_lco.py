import numpy as np
import pytest

from beam_solver.coupling.lco import lco_summary


def test_lco_of_a_saturating_oscillation():
    t = np.linspace(0.0, 1.0, 5001)
    envelope = 0.1 * np.tanh(t / 0.1)
    tip = 0.002 + envelope * np.sin(2 * np.pi * 24.0 * t)
    out = lco_summary(t, tip, 300.0 * tip)
    assert out["reached"]
    assert out["frequency_hz"] == pytest.approx(24.0, rel=1e-3)
    assert out["tip_amplitude_m"] == pytest.approx(0.1, rel=1e-3)
    assert out["tip_mean_m"] == pytest.approx(0.002, abs=1e-4)
    assert out["voltage_peak_V"] == pytest.approx(300.0 * 0.102, rel=1e-3)


def test_a_growing_oscillation_is_no_limit_cycle():
    t = np.linspace(0.0, 1.0, 5001)
    out = lco_summary(t, np.exp(3 * t) * np.sin(2 * np.pi * 20.0 * t))
    assert not out["reached"] and "limit cycle" in out["reason"]


def test_settle_ends_a_run_only_once_tip_and_voltage_repeat():
    """time.settle's test on a recorded history: an oscillation that overshoots and then
    decays onto its limit cycle (a growing-only signal could not tell a peak over the
    transient from one over the steady periods) is steady only once both the tip and the
    voltage have repeated for so many periods; a voltage still drifting holds the run."""
    from types import SimpleNamespace

    from beam_solver.coupling.lco import on_limit_cycle
    from peh_scene import Settle

    f, n_dofs = 24.0, 6
    t = np.linspace(0.0, 1.0, 4001)
    # overshoot to 0.15 m at 0.1 s, then an exponential approach to 0.1 m (tau 0.05 s)
    env = 0.1 + 0.05 * np.exp(-np.clip(t - 0.1, 0.0, None) / 0.05) * (t > 0.1) + 0.0
    env = np.where(t < 0.1, 0.15 * t / 0.1, env)
    tip = env * np.sin(2 * np.pi * f * t)
    d = np.zeros((t.size, n_dofs))
    d[:, -2] = tip  # transverse DOF of the tip node (normal (0, 1))
    settle = Settle(periods=4, rtol=0.02)

    def steady_at(t_end, phi, with_circuit=True):
        k = t <= t_end
        rec = SimpleNamespace(
            t=t[k], d=d[k], phi=phi[k], n=int(k.sum()), voltages=lambda: phi[k][:, None]
        )  # one circuit
        model = SimpleNamespace(normal=np.array([0.0, 1.0]),
                                scene=SimpleNamespace(circuit=None),  # not wired in series
                                electrode=object() if with_circuit else None)  # fmt: skip
        return on_limit_cycle(rec, model, settle, since=0.0)

    phi = 300.0 * tip
    assert not steady_at(0.2, phi)  # still decaying from the overshoot
    assert steady_at(0.6, phi)  # the overshoot has decayed below 2 % per period
    drifting = phi * (1.0 + 2.0 * t)  # a voltage that keeps growing
    assert not steady_at(0.6, drifting)
    assert steady_at(0.6, drifting, with_circuit=False)  # no circuit: the tip decides


@pytest.mark.parametrize("drift, steady, at_full_rtol", [(0.0, True, True), (4.0, False, False),
                                                         (2.0, False, True)])  # fmt: skip
def test_settle_waits_for_the_range_the_criterion_chooses(drift, steady, at_full_rtol,
                                                          monkeypatch):  # fmt: skip
    """A flag can repeat its tip motion and its full-coverage voltage while the range
    that the tip study's criterion picks still drifts: a second shape that vanishes at the
    clamp and at the tip and grows by 3 % a period. With ``studies`` the run is held until
    that range's one-way voltage has settled, as its ranking will test it; within a
    margin (RANKING_MARGIN) of the ranking's own tolerance, so that a range drifting just
    under it (drift 2.0) is held too, as the ranking's estimate of it may come out over."""
    from types import SimpleNamespace

    import scipy.sparse as sp

    from beam_solver.coupling.lco import on_limit_cycle
    from peh_scene import Settle

    f, L, nodes = 24.0, 0.7, 41
    t = np.linspace(0.0, 0.6, 2401)
    s_nodes = np.linspace(0.0, L, nodes)
    # the tip study's criterion chooses x1 near 0.3 L on 1 - cos(pi x / L)
    shape = 1.0 - np.cos(np.pi * s_nodes / L)
    bump = 0.3 * np.sin(np.pi * s_nodes / L)  # zero at both ends
    wave = np.sin(2 * np.pi * f * t)
    psi = (shape[None, :] + drift * t[:, None] * bump[None, :]) * wave[:, None]
    d = np.zeros((t.size, 3 * nodes))
    d[:, 2::3] = psi
    d[:, -2] = 0.1 * wave  # the tip repeats
    stations = np.linspace(0.0, L, 141)
    # linear interpolation of the rotation DOFs (every third) at the stations
    to_psi = sp.csr_matrix(
        np.kron(
            np.array([np.interp(stations, s_nodes, np.eye(nodes)[k]) for k in range(nodes)]).T,
            np.array([[0.0, 0.0, 1.0]]),
        )
    )
    rec = SimpleNamespace(t=t, d=d, phi=300.0 * d[:, -2], n=t.size, s=stations)
    rec.voltages = lambda: rec.phi[:, None]  # one circuit
    electrode = SimpleNamespace(theta=1.0e-4, C_p=7.0e-8 * L, s1=0.0, s2=L, R=5.0e4)
    model = SimpleNamespace(
        normal=np.array([0.0, 1.0]),
        electrode=electrode,
        sampler=lambda s: (None, None, to_psi),
        section=SimpleNamespace(capacitance_per_length=7.0e-8),
        scene=SimpleNamespace(circuit=None),  # not wired in series
    )
    # tip and full-coverage voltage alone: steady either way
    assert on_limit_cycle(rec, model, Settle(periods=4, rtol=0.02), since=0.0)
    held = Settle(periods=4, rtol=0.02, studies=["tip"])
    assert on_limit_cycle(rec, model, held, since=0.0) is steady
    monkeypatch.setattr("beam_solver.coupling.lco.RANKING_MARGIN", 1.0)  # the bare 2 %
    assert on_limit_cycle(rec, model, held, since=0.0) is at_full_rtol
