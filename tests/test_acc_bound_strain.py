"""The bounds behind 'proven within 0.2 %', each against brute force where it is under
strain: signals dominated by a higher harmonic (the tail's weight, the proof's
harmonic weights, the load range's lower end), a phase between the phase search's grid
points (its grid factor), a series bracket whose lower end is not zero with N = 3, a
worst case whose optimum falls between the load grid's points (the robust design's
refinement filter), a power criterion that is neither the power optimum nor ACC, a
range shift exactly at the level rule's tolerance, and a strain node between two
stations of a coarse grid.

The brute force is the test's own: the Fourier coefficients of exactly sampled
periods, each wiring's equivalent source, the power on a load from the circuit's
phasor solution (checked against a time integration of the circuit), the best load
by a scan and a bounded search, and every design of a small grid.
"""

import itertools

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

from acc import PsiRecord, strain_node_range
from acc.convergence import level_rule, with_errors
from acc.designs import condition_designs, pick_design
from acc.parallel_proof import prove_parallel
from acc.periodic import limit_cycle_spectrum
from acc.robust import robust_design
from acc.segment_problem import SegmentProblem
from acc.segments import best_segments
from acc.series_proof import prove_series, series_bounds
from acc.wiring import design_power

PROVE = {"parallel": prove_parallel, "series": prove_series}
F = 15.0
W = 2 * np.pi * F
THETA, CPL = -5.0e-3, 2.6e-4
SAMPLES = 128  # a period's samples, the spectrum's own: its resampling is then exact


def _periodic(x, harmonics, periods=3, freq=F):
    """``psi = sum_k Re(a_k(x) exp(i k w t))`` over whole periods, SAMPLES a period."""
    t = np.linspace(0.0, periods / freq, periods * SAMPLES + 1)
    w = 2 * np.pi * freq
    Q = sum((a[:, None] * np.exp(1j * k * w * t)[None, :]).real for k, a in harmonics.items())
    return t, Q


def _coefficients(Q, K):
    """``c[x, k - 1]`` of the last period, by the FFT of its samples."""
    return np.fft.fft(Q[:, -SAMPLES - 1 : -1], axis=1)[:, 1 : K + 1] / SAMPLES


def _designs(n, N, gap):
    """Every design of at most N ordered segments (ends gap steps apart), polarities
    up to a common flip."""
    out = []
    for m in range(1, N + 1):
        for e in itertools.combinations(range(n), 2 * m):
            if all(e[2 * k + 2] - e[2 * k + 1] >= gap for k in range(m - 1)):
                for s in itertools.product((1, -1), repeat=m - 1):
                    out.append(tuple(zip(e[0::2], e[1::2], (1, *s), strict=True)))
    return out


def _sources(c, x, designs, wiring, cpl=CPL):
    """Each design's equivalent source on one load: ``D (designs, K)``, ``C (designs,)``.
    Parallel: the segments' sources add over their capacitances' sum; series: a
    Thevenin source ``sum_n D_n / C_n`` behind ``1 / C = sum_n 1 / C_n``."""
    D = np.zeros((len(designs), c.shape[1]), complex)
    C = np.zeros(len(designs))
    for q, d in enumerate(designs):
        Dn = np.array([s * (c[j] - c[i]) for i, j, s in d])
        Cn = np.array([cpl * (x[j] - x[i]) for i, j, _ in d])
        if wiring == "parallel":
            D[q], C[q] = Dn.sum(axis=0), Cn.sum()
        else:
            C[q] = 1.0 / np.sum(1.0 / Cn)
            D[q] = C[q] * np.sum(Dn / Cn[:, None], axis=0)
    return D, C


def _power(D, C, u, w=W):
    """Mean power on the load ``u = w R C``: harmonic k of the voltage is ``phi_k =
    -theta (i k w) R D_k / (1 + i k w R C)``, and ``<phi^2> / R = 2 sum_k |phi_k|^2 / R``."""
    k = np.arange(1, D.shape[-1] + 1)
    u = np.asarray(u, float)[..., None]
    R = u / (w * np.asarray(C, float)[..., None])
    phi2 = THETA**2 * (k * w * R) ** 2 * np.abs(D) ** 2 / (1 + (k * u) ** 2)
    return 2 * np.sum(phi2, axis=-1) / R[..., 0]


def _best(D, C, w=W):
    """The best power of each source over every load (a scan in ln u, then a bounded
    search about each of the best few): ``(P, index, u)`` of the best source."""
    K = D.shape[1]
    s = np.linspace(np.log(1 / (4 * K)), np.log(4.0), 301)
    G = np.stack([_power(D, C, np.full(len(C), np.exp(v)), w) for v in s], axis=1)
    best = (-np.inf, None, None)
    for q in np.argsort(-G.max(axis=1))[:20]:
        g = int(np.argmax(G[q]))
        r = minimize_scalar(
            lambda v, q=q: -_power(D[q], C[q], np.exp(v), w),
            bounds=(s[max(g - 1, 0)], s[min(g + 1, s.size - 1)]),
            method="bounded",
            options={"xatol": 1e-10},
        )
        if -r.fun > best[0]:
            best = (float(-r.fun), int(q), float(np.exp(r.x)))
    return best


def _brute(c, x, N, gap, wiring):
    """The best power of every design of at most N segments: ``(P, design, u)``."""
    designs = _designs(x.size, N, gap)
    P, q, u = _best(*_sources(c, x, designs, wiring))
    return P, designs[q], u


def _third_harmonic_field():
    """Nine stations; the third harmonic (travelling) holds most of the power at the
    best loads, near u = 1/3, the first another shape."""
    x = np.linspace(0.0, 1.0, 9)
    harmonics = {
        1: 0.03 * np.sin(1.3 * np.pi * x + 1.0) + 0j,
        3: 0.02 * np.sin(1.6 * np.pi * x + 1.7) * np.exp(0.45j * x),
    }
    t, Q = _periodic(x, harmonics)
    return x, Q, limit_cycle_spectrum(t, x, Q, period=1.0 / F, harmonics=3)


@pytest.mark.parametrize("wiring", ["parallel", "series"])
def test_the_brute_force_power_is_the_circuit_integrated_in_time(wiring):
    """The phasor power of a wired design against its circuit integrated from rest, the
    segments' own equations: in parallel one voltage, ``sum_n C_n phi' + phi / R =
    -theta sum_n s_n dpsi_n'``; in series one a segment, ``C_n v_n' = -s_n theta dpsi_n'
    - phi / R`` with ``phi = sum_n v_n``. Mean ``phi^2 / R`` over the last period."""
    x, Q, _ = _third_harmonic_field()
    design = ((1, 4, 1), (5, 8, -1))
    (D,), (C,) = _sources(_coefficients(Q, 3), x, [design], wiring)
    R = 0.4 / (W * C)
    a = {1: 0.03 * np.sin(1.3 * np.pi * x + 1.0),
         3: 0.02 * np.sin(1.6 * np.pi * x + 1.7) * np.exp(0.45j * x)}  # fmt: skip
    Cn = np.array([CPL * (x[j] - x[i]) for i, j, _ in design])

    def rates(t):  # s_n dpsi_n' of each segment
        return np.array([s * sum((1j * k * W * (ak[j] - ak[i]) * np.exp(1j * k * W * t)).real
                                 for k, ak in a.items()) for i, j, s in design])  # fmt: skip

    if wiring == "parallel":
        rhs, v0 = (lambda t, v: (-THETA * rates(t).sum() - v / R) / Cn.sum()), [0.0]
    else:
        rhs, v0 = (lambda t, v: (-THETA * rates(t) - v.sum() / R) / Cn), np.zeros(len(design))
    sol = solve_ivp(rhs, (0.0, 6.0 / F), v0, method="DOP853", rtol=1e-11, atol=1e-14,
                    dense_output=True)  # fmt: skip
    phi = sol.sol(5.0 / F + np.arange(512) / (512 * F)).sum(axis=0)
    assert np.mean(phi**2) / R == pytest.approx(float(_power(D, C, W * R * C)), rel=1e-7)


@pytest.mark.parametrize("wiring", ["parallel", "series"])
def test_a_third_harmonic_designs_power_is_at_its_own_best_load(wiring):
    """The brute-force optimum's load lies near u = 1/3, a third of the way down the
    load range: the package's power of that design at its best load is brute force's."""
    x, Q, spec = _third_harmonic_field()
    best, design, u = _brute(_coefficients(Q, 3), x, 3, 1, wiring)
    assert 0.3 < u < 0.4
    a = np.array(design)
    P, R = design_power(spec, x, CPL, THETA, a[None, :, 0], a[None, :, 1], a[None, :, 2], wiring)
    assert float(P[0]) == pytest.approx(best, rel=1e-9)


@pytest.mark.parametrize("wiring", ["parallel", "series"])
def test_the_phase_searchs_bound_holds_where_the_third_harmonic_dominates(wiring):
    """The phase search bounds the first harmonic and adds what the rest can: harmonic
    k at its own best load, k |D_k|^2 / L. With the third harmonic holding most of the
    power its weight decides whether the bound holds, N = 3."""
    x, Q, spec = _third_harmonic_field()
    best, _, _ = _brute(_coefficients(Q, 3), x, 3, 1, wiring)
    d = best_segments(SegmentProblem(spec, x, CPL, THETA, 3, 1))[wiring]
    assert d.upper_bound_W >= best * (1 - 1e-9)
    assert d.power_W <= best * (1 + 1e-9)


@pytest.mark.parametrize("wiring", ["parallel", "series"])
def test_the_proof_finds_and_bounds_a_third_harmonic_optimum(wiring):
    """The proof weighs each harmonic by its largest phi_k on each interval of the
    load range u in [1/K, 1]; the optimum's load is near 1/3. Its design is brute
    force's within the tolerance and its bound lies above brute force's, N = 3."""
    x, Q, spec = _third_harmonic_field()
    best, _, _ = _brute(_coefficients(Q, 3), x, 3, 1, wiring)
    proof = PROVE[wiring](SegmentProblem(spec, x, CPL, THETA, 3, 1), rtol=2e-3, intervals=8)
    assert proof.upper_bound_W >= best * (1 - 1e-9)
    assert proof.power_W >= best * (1 - 2e-3)
    assert proof.power_W <= best * (1 + 1e-9)


@pytest.mark.parametrize("wiring", ["parallel", "series"])
@pytest.mark.parametrize("wavenumber", [2.2, 2.5])
def test_the_phase_searchs_bound_holds_at_a_phase_between_its_grid_points(wavenumber, wiring):
    """A standing wave half a phase step (pi / 64 of the 32 phases over pi) off the
    phase grid: every grid point's separated value lies at least cos^2(pi / 64) below
    the first harmonic's optimum; the two wavenumbers put the optimum's scale mu = S /
    A at different places between the points of its geometric grid. Only the grid
    factor keeps the bound above brute force's optimum (a first harmonic alone:
    nothing else adds to it), N = 3."""
    x = np.linspace(0.0, 1.0, 9)
    t, Q = _periodic(x, {1: 0.02 * np.sin(wavenumber * np.pi * x) * np.exp(-1j * np.pi / 64)})
    spec = limit_cycle_spectrum(t, x, Q, period=1.0 / F)
    best, _, _ = _brute(_coefficients(Q, 16), x, 3, 1, wiring)
    d = best_segments(SegmentProblem(spec, x, CPL, THETA, 3, 1))[wiring]
    assert d.upper_bound_W >= best * (1 - 1e-9)
    assert d.power_W <= best * (1 + 1e-9)


def test_the_series_bound_holds_with_its_brackets_lower_end_above_zero():
    """N = 3 in series; the brackets in mu start at stop / (N s), s the steepest step's
    slope (a design with m = B / W below that is worth less than stop, as B <= N s).
    A slow ramp with three one-step flanks (1.25, 0.75, 1.25 high, s = 15): the
    optimum takes the flanks, B = 39, W = 36, m = 13/12. With stop at a half and at
    nine tenths of its value, m lies above stop / (N s) but below stop / s; with stop
    above the optimum the bound must still hold (stop itself)."""
    x = np.linspace(0.0, 1.0, 13)
    g = 3.0 * x
    for k, s in ((2, 1.0), (6, -1.0), (10, 1.0)):
        g[k + 1 :] += s
    best = 0.0
    for m in (1, 2, 3):
        for e in itertools.combinations(range(x.size), 2 * m):
            L = x[list(e[1::2])] - x[list(e[0::2])]
            S = np.abs(g[list(e[1::2])] - g[list(e[0::2])]) / L
            best = max(best, S.sum() ** 2 / np.sum(1 / L))
    g = g[None, :]
    slope = np.abs(np.diff(g, axis=1)).max(axis=1) / (x[1] - x[0])
    spread = g.max(axis=1) - g.min(axis=1)
    assert best == pytest.approx(39**2 / 36, rel=1e-12)
    for share in (0.5, 0.9, 2.0):
        if share < 1:  # the optimum's m between the lower end and what N = 1 would give
            assert share * best / (3 * slope[0]) < 13 / 12 < share * best / slope[0]
        U, _ = series_bounds(
            lambda rows: np.abs(g[rows][:, None, :] - g[rows][:, :, None]),
            1, slope, spread, x, 3, 1, share * best, 1e-4,
        )  # fmt: skip
        assert U[0] >= best * (1 - 1e-12)
        assert U[0] <= max(best * (1 + 1.1e-4), share * best)


def _g(z):
    return z / (1 + z * z)


def test_the_robust_worst_case_refines_an_optimum_between_its_load_grid_points():
    """Two conditions, 12 and 25 Hz (the slow and the fast branch), harmonic: a pair's
    power in each is ``a_c g(w_c R C)``, ``g(z) = z / (1 + z^2)``, and the worst case
    peaks where the two cross (between the peaks), a kink. Pair B = [0.22, 0.27] peaks
    0.1 % above pair A = [0.12, 0.17], but half a step of the search's grid in ln(R C)
    away from its nearest grid points, where A peaks on one: on the grid A leads by
    about 1 %, within the grid's proven bound exp(h / 2). Brute force: every pair's
    worst case in closed form (the peaks and the crossing)."""
    c = 2.0e-6
    freqs = (12.0, 25.0)
    w = 2 * np.pi * np.array(freqs)
    x = np.array([0.12, 0.17, 0.22, 0.27])
    # the search's grid (acc.robust: 64 points over u in [1/K, 1] of both, 0.1 beyond)
    s = np.linspace(np.log(1 / (16 * w.max())) - 0.1, np.log(1 / w.min()) + 0.1, 64)
    m = int(np.argmin(np.abs(s + 0.5 * np.log(w.prod()))))  # midway between the peaks

    def amplitudes(y, value):  # a one-step pair whose worst case peaks at R C = y
        return [np.sqrt(value / _g(wc * y) * 2 * c * 0.05 / (THETA**2 * wc)) for wc in w]

    a = amplitudes(np.exp(s[m]), 1.0)
    b = amplitudes(np.exp(s[m] + 0.5 * (s[1] - s[0])), 1.001)
    shapes = [np.array([0.0, a[q], a[q], a[q] - b[q]]) for q in (0, 1)]
    records = {}
    for name, f, freq in zip(("slow", "fast"), shapes, freqs, strict=True):
        t, Q = _periodic(x, {1: -1j * f}, periods=int(round(0.5 * freq)), freq=freq)
        records[name] = PsiRecord(path=name, t=t, x=x, Q=Q, x_source="axial", theta=THETA,
                                  c=c, R=5e4)  # fmt: skip
    best = (-np.inf, None, None)
    for i, j in itertools.combinations(range(x.size), 2):
        Cp = c * (x[j] - x[i])
        al = [THETA**2 * wc * (f[j] - f[i]) ** 2 / (2 * Cp)
              for wc, f in zip(w, shapes, strict=True)]  # fmt: skip
        ys = [1 / w[0], 1 / w[1]]  # the peaks, and where a_1 g(w_1 y) = a_2 g(w_2 y)
        num, den = al[1] * w[1] - al[0] * w[0], al[0] * w[0] * w[1] ** 2 - al[1] * w[1] * w[0] ** 2
        if den != 0 and num / den > 0:
            ys.append(np.sqrt(num / den))
        for y in ys:
            v = min(al[0] * _g(w[0] * y), al[1] * _g(w[1] * y))
            if v > best[0]:
                best = (v, (x[i], x[j]), y / Cp)
    assert best[1] == (0.22, 0.27)
    rows = [r for r in robust_design(records, objectives=("power",)) if r["goal"] == "worst_case"]
    assert (rows[0]["x1_m"], rows[0]["x2_m"]) == best[1]
    # within the periods' detection (lco_period: 2e-5) of brute force
    assert min(r["value"] for r in rows) == pytest.approx(best[0], rel=2e-4)
    assert rows[0]["R_Ohm"] == pytest.approx(best[2], rel=2e-4)


def test_the_power_criterion_row_is_brute_forces_criterion_pair_at_its_best_load():
    """The design table's power-criterion row: the pair maximising A^2 / (x2 - x1), A
    half the peak-to-peak of the pair's rotation difference over the last period, at
    its own best load. The field (a static shape, a first and a third harmonic of
    other shapes, a transient of a fourth that dies out early) makes that pair differ
    from the power optimum's, from ACC's (A / L), from the peak |dpsi|'s and from the
    whole record's amplitudes'."""
    c = 2.0e-6
    x = np.linspace(0.12, 0.70, 15)
    s = (x - x[0]) / (x[-1] - x[0])
    harmonics = {1: -0.2j * np.sin(1.4 * np.pi * s),
                 3: -0.15j * np.sin(3.5 * np.pi * s + 0.5) * np.exp(0.3j)}  # fmt: skip
    t, Q = _periodic(x, harmonics, periods=10, freq=20.0)
    w = 2 * np.pi * 20.0
    transient = 0.8 * np.exp(-t / 0.02) * np.cos(1.3 * w * t)
    Q = Q + 0.8 * s[:, None] ** 2 + s[:, None] ** 3 * transient[None, :]
    rec = PsiRecord(path="criterion", t=t, x=x, Q=Q, x_source="axial", theta=THETA, c=c, R=5e4)
    i, j = np.triu_indices(x.size, 1)
    L = x[j] - x[i]
    d = Q[j] - Q[i]
    last = d[:, -SAMPLES - 1 :]
    A = 0.5 * (last.max(axis=1) - last.min(axis=1))
    D, C = _sources(_coefficients(Q, 16), x, [((a, b, 1),) for a, b in zip(i, j, strict=True)],
                    "parallel", cpl=c)  # fmt: skip
    P_opt, q_opt, _ = _best(D, C, w)
    k = int(np.argmax(A**2 / L))
    others = [q_opt, np.argmax(A / L), np.argmax(np.abs(last).max(axis=1) ** 2 / L),
              np.argmax((0.5 * (d.max(axis=1) - d.min(axis=1))) ** 2 / L)]  # fmt: skip
    assert k not in others
    P_k, _, u_k = _best(D[k : k + 1], C[k : k + 1], w)
    row = pick_design(condition_designs(rec, segments=()), "power criterion")
    assert (row["x1_m"], row["x2_m"]) == ([x[i[k]]], [x[j[k]]])
    # within the period's detection (lco_period: 2e-5) of brute force
    assert row["power_W"] == pytest.approx(P_k, rel=2e-4)
    assert row["R_Ohm"][0] == pytest.approx(u_k / (w * C[k]), rel=2e-4)
    assert row["of_power_optimum_percent"] == pytest.approx(100 * P_k / P_opt, rel=2e-4)


def _level_rows(voltages, tip_x1):
    """Two branches at three levels, their ACC-range voltage and tip-study range
    (the length study's range the same at every level)."""
    return [
        {"condition": f"{b}_{lvl}", "branch": b, "kind": "level", "level": lvl,
         "tip_acc_V": v, "tip_acc_x1_m": x1, "tip_acc_x2_m": 0.70,
         "length_acc_x1_m": 0.40, "length_acc_x2_m": 0.50}
        for b in ("f", "s")
        for lvl, v, x1 in zip(("coarse", "medium", "fine"), voltages, tip_x1, strict=True)
    ]  # fmt: skip


def test_a_range_one_station_step_off_meets_the_level_rule():
    """The tip study's x1 on stations 5 mm apart (fine, medium, coarse at the stations
    106, 105, 104): medium is one step off the finest level's, 5 mm, within the rule's
    5 mm; coarse two (10 mm). The shifts come from the coordinates, as the study's do
    (1000 |0.525 - 0.53| is 5 mm plus a rounding); the voltages oscillate (no
    Richardson value), so fine is the reference: medium 2 % off, coarse 1 %. An error
    of exactly 3 % is within 3 %."""
    step = 0.005
    rows, _ = with_errors(_level_rows((101.0, 98.0, 100.0), [step * n for n in (104, 105, 106)]))
    shift = {r["condition"]: r["tip_acc_shift_mm"] for r in rows}
    assert shift["f_medium"] == pytest.approx(5.0, abs=1e-9) and shift["f_coarse"] > 5.0
    chosen, verdicts = level_rule(rows)
    assert chosen == "medium"
    # fine is its own reference: unmeasured, so it does not meet the rule by construction
    assert [v["meets"] for v in verdicts] == [False, True, False]
    exact = [dict(r, tip_acc_V_error_percent=-3.0) if r["level"] == "medium" else r for r in rows]
    assert level_rule(exact)[0] == "medium"


def test_a_voltage_3_percent_off_by_its_values_meets_the_level_rule():
    """100 (97 / 100 - 1) is -3.0000000000000027: a level exactly 3 % off by its measured
    voltages meets the rule, as a range exactly 5 mm off does."""
    rows, _ = with_errors(_level_rows((105.0, 97.0, 100.0), [0.53] * 3))
    assert level_rule(rows)[0] == "medium"


def test_the_strain_node_baseline_on_a_coarse_grid():
    """Nine stations 72.5 mm apart; psi = 0.5 ((x - x0)^2 - 0.01) sin(w t), whose
    curvature is linear, zero at x0 = 0.41 + 0.7 of a step (the central differences
    and the linear zero are exact on it). The node rule's range from the tip starts at
    x0; the design table's segmentation snaps x0 to its nearest station, 0.4825 (not
    0.41 below it), two segments of opposite polarity, each wiring at its best load."""
    c = 2.0e-6
    x = np.linspace(0.12, 0.70, 9)
    x0 = x[4] + 0.7 * (x[1] - x[0])
    t, Q = _periodic(x, {1: -0.5j * ((x - x0) ** 2 - 0.01)}, periods=10, freq=20.0)
    assert strain_node_range(x, Q, "node", x2=0.70) == pytest.approx((x0, 0.70), abs=1e-12)
    rec = PsiRecord(path="nodes", t=t, x=x, Q=Q, x_source="axial", theta=THETA, c=c, R=5e4)
    rows = [r for r in condition_designs(rec, segments=()) if r["design"] == "strain nodes"]
    near = int(np.argmin(np.abs(x - x0)))
    assert near == 5
    design = ((0, near, 1), (near, x.size - 1, -1))
    cf = _coefficients(Q, 16)
    w = 2 * np.pi * 20.0
    separate = sum(_best(*_sources(cf, x, [(seg,)], "parallel", cpl=c), w)[0] for seg in design)
    for r in rows:
        assert r["x1_m"] == [x[0], x[near]] and r["x2_m"] == [x[near], x[-1]]
        assert r["polarity"][0] == -r["polarity"][1]
        expected = separate if r["wiring"] == "separate" else _best(
            *_sources(cf, x, [design], r["wiring"], cpl=c), w)[0]  # fmt: skip
        assert r["power_W"] == pytest.approx(expected, rel=2e-4)
    assert {r["wiring"] for r in rows} == {"separate", "parallel", "series"}
