"""The designs of one condition (acc.designs) with and without the proofs of the wired
designs' optimality, on a field whose best segmentation is known.

psi is a tent: it rises at slope k to the beam's middle and falls back. One range over
both flanks cancels; two segments of opposite polarity, one on each flank (a gap step
between them), harvest both. In parallel they are one source of ``k (L_1 + L_2)`` over
``L_1 + L_2``: at the best load ``P = theta^2 w k^2 (L_1 + L_2) / (4 c)``, harmonic closed form.
"""

import numpy as np
import pytest

from acc import PsiRecord
from acc.designs import condition_designs, pick_design

X0, L = 0.12, 0.58
X = np.linspace(X0, X0 + L, 59)  # every 0.01 m: the least gap is one step
F = 20.0
T = np.arange(0.0, 0.5, 1.0 / (F * 200))
THETA, C = -0.005, 2.0e-6
K = 0.4  # rad/m


def _tent() -> PsiRecord:
    shape = K * (0.5 * L - np.abs(X - X0 - 0.5 * L))
    Q = shape[:, None] * np.sin(2 * np.pi * F * T)[None, :]
    return PsiRecord(path="tent", t=T, x=X, Q=Q, x_source="axial", theta=THETA, c=C, R=5e4)


def test_the_proofs_bring_proven_bounds_into_the_design_rows():
    rec = _tent()
    plain = condition_designs(rec, segments=(2,))
    proven = condition_designs(rec, segments=(2,), prove_rtol=1e-3)
    for wiring in ("parallel", "series"):
        a = pick_design(plain, "segmented", wiring, 2)
        b = pick_design(proven, "segmented", wiring, 2)
        assert "proof_seconds" not in a and b["proof_seconds"] >= 0
        assert b["power_W"] >= a["power_W"] * (1 - 1e-12)
        # the proven bound: above the design by at most the tolerance, and never above
        # the search's own
        assert b["power_W"] <= b["upper_bound_W"] <= b["power_W"] * (1 + 1e-3) + 1e-15
        assert b["upper_bound_W"] <= a["upper_bound_W"] * (1 + 1e-12)
        assert b["segments"] == 2 and b["polarity"][0] == -b["polarity"][1]
    par = pick_design(proven, "segmented", "parallel", 2)
    lengths = 0.29 + 0.28  # both flanks but the gap step
    closed = THETA**2 * 2 * np.pi * F * K**2 * lengths / (4 * C)
    assert par["power_W"] == pytest.approx(closed, rel=2e-3)


def test_the_designs_rule_passes_the_switch_on(tmp_path):
    """workflow/scripts/designs.py (rule designs): with designs.prove its rows carry the
    proofs, without they do not."""
    import importlib.util
    import json
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "workflow/scripts/designs.py"
    spec = importlib.util.spec_from_file_location("designs_rule", path)
    rule = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(rule)
    rec = _tent()
    np.savez(tmp_path / "beam.npz", t=rec.t, s=rec.x - X0, axial=rec.x, psi=rec.Q.T,
             theta=THETA, capacitance_per_length=C, resistance=5e4)  # fmt: skip
    for rtol, proven in ((None, False), (1e-3, True)):
        out = tmp_path / f"designs_{proven}.json"
        rule.one_condition(tmp_path / "beam.npz", [], out, rtol)
        rows = json.loads(out.read_text())["designs"]
        wired = [r for r in rows if r["design"] == "segmented" and r["wiring"] != "separate"]
        assert len(wired) == 4  # parallel and series, N = 2 and 3
        assert all(("proof_seconds" in r) == proven for r in wired)
