"""Hard coupled cases on the added-mass fluid stand-in (no OpenFOAM): strong added mass,
a stiff circuit, long runs. Shared by tests/test_hard_cases.py (short versions) and
benchmarks/hard_cases.py (the table)."""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from surrogate_fluid import AddedMassFluid

from beam_solver import BeamModel, DynamicBeam, modes
from beam_solver.coupling import IQNILS, Aitken, ConstantRelaxation, CouplingDriver, InterfaceMap
from beam_solver.coupling.driver import CouplingError
from beam_solver.loads import SceneLoads
from peh_scene import parse_scene


@dataclass
class Outcome:
    completed: bool
    steps: int
    unconverged: int
    iterations_mean: float
    t: np.ndarray
    tip: np.ndarray  # transverse tip displacement, m
    dpsi: np.ndarray  # psi(x2) - psi(x1) of the electrode, rad
    phi: np.ndarray  # voltage, V
    energy: np.ndarray  # mechanical + electric energy of the beam, J
    f_wet: float
    reason: str = ""


def accelerator(method: str, tol: float = 1e-6, omega: float = 0.1):
    if method == "iqn_ils":
        return IQNILS(omega0=omega, reuse=8, tol=tol)
    if method == "aitken":
        return Aitken(omega0=omega, tol=tol)
    return ConstantRelaxation(omega, tol=tol)


def run(
    ratio=5.0, method="iqn_ils", omega=0.1, resistance=None, periods=3.0, steps_per_period=40,
    base=None, max_outer=30, rho_inf=0.8, elements=20,
) -> Outcome:  # fmt: skip
    """The flag's beam against a pure added mass ``ratio`` times its own, started by a tip
    pulse (or driven by a base acceleration ``base`` = (amplitude, frequency factor of the
    wet mode 1)), with a two-way circuit of load ``resistance`` when given."""
    sections = {"beam": {"elements": elements}, "time": {"dt": 1e-3, "end": 1.0}}
    probe = BeamModel(parse_scene(sections))
    f_wet = modes(probe, 1).frequencies_hz[0] / np.sqrt(1.0 + ratio)
    loads = {"pulse": {"force": 1e-3, "start": 0.0, "duration": 0.2 / f_wet}}
    if base is not None:
        loads = {"base_acceleration": {"amplitude": base[0], "frequency": base[1] * f_wet}}
    sections["loads"] = loads
    if resistance is not None:
        sections["circuit"] = {"electrode": [0.12, 0.7], "resistance": resistance}
    sc = parse_scene(sections)
    model = BeamModel(sc)
    dt = 1.0 / f_wet / steps_per_period
    steps = int(periods * steps_per_period)
    iface = InterfaceMap(model, model.s_nodes)
    h = model.length / (model.n_nodes - 1)
    m_a = ratio * model.section.rhoA * h * np.ones(iface.n)
    m_a[[0, -1]] *= 0.5
    acc = accelerator(method, omega=omega)
    fluid = AddedMassFluid(
        iface.rest, model.normal, m_a, dt, steps, max_outer=max_outer, motion_tol=1e-3 * acc.tol
    )
    beam = DynamicBeam(model, rho_inf, 1e-10, 30)
    zero = np.zeros(model.n_dofs)
    scene_loads = SceneLoads(model, sc)
    beam.start(0.0, zero, zero, scene_loads(0.0))
    el = model.electrode
    rec = []

    def commit(s):
        e = beam.energy(s)
        dpsi = float(el.b @ s.d) if el is not None else 0.0
        rec.append((s.t, s.d[-3:-1] @ model.normal, dpsi, s.phi, sum(e.values())))

    drv = CouplingDriver(
        beam, fluid, iface, acc, external_load=scene_loads, on_max_iterations="warn",
        on_commit=commit,
    )  # fmt: skip
    completed, reason = True, ""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with np.errstate(all="ignore"):
            try:
                drv.run()
            except (CouplingError, FloatingPointError, ValueError, np.linalg.LinAlgError) as exc:
                completed, reason = False, f"{type(exc).__name__}: {str(exc)[:120]}"
            except Exception as exc:  # Newton's failure on a diverged interface
                completed, reason = False, f"{type(exc).__name__}: {str(exc)[:120]}"
    s = drv.summary()
    arr = np.array(rec) if rec else np.zeros((0, 5))
    if completed and arr.size and not np.all(np.isfinite(arr)):
        completed, reason = False, "non-finite state"
    return Outcome(
        completed, s["steps"], s["unconverged_steps"], s["iterations_mean"], *arr.T, f_wet,
        reason,
    )  # fmt: skip
