"""Designs beyond the paper's question, one-way from the study's rotation fields.

Rule ``designs`` (one condition): every design of :func:`acc.designs.condition_designs`,
and the power of the study's ACC choices, into ``designs.json``.

Rule ``design_map`` (all conditions): one table (``designs.csv``, one row a condition and
design, its ``power`` column saying one-way upper estimate or two-way measured: the
two-way searches' best designs are rows of their own) and the design map: the best
designs over (v, rho) and along the beam, with the robust designs and the two-way optima
drawn on it.
"""

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from acc.designs import condition_designs, pick_design  # noqa: E402
from acc.record import load_record  # noqa: E402
from peh_io import read_csv, write_csv, write_text  # noqa: E402
from peh_signals import NotLimitCycleError, lco_period  # noqa: E402


def one_condition(record, choices, out, prove_rtol=None):
    rec = load_record(record, 0.0)
    if rec.outcome is not None:  # no flutter: nothing to harvest, nothing to design
        write_text(out, json.dumps({"outcome": rec.outcome, "designs": []}, indent=1))
        return
    chosen = {}
    for path in choices:
        ch = json.loads(Path(path).read_text())
        if ch.get("chosen") is not None:
            chosen[f"ACC {ch['study']} study"] = ch["chosen"]
    named = {name: (c["x1_m"], c["x2_m"]) for name, c in chosen.items()}
    try:
        rows = condition_designs(rec, named=named, prove_rtol=prove_rtol)
    except NotLimitCycleError as exc:  # a record that ends before its limit cycle settles
        write_text(out, json.dumps({"outcome": str(exc), "designs": []}, indent=1))
        return
    for r in rows:  # the ranking's own steady peak beside each ACC choice
        if r["design"] in chosen:
            r["peak_voltage_V"] = chosen[r["design"]]["peak_voltage_V"]
    period = lco_period(rec.t, rec.Q)  # the period the designs were taken over
    write_text(out, json.dumps({"period_s": period, "designs": rows}, indent=1))


def _scene(cond_dir):
    """(v, rho) of a coupled condition; (None, None) for a structure-only scene."""
    fluid = json.loads((cond_dir / "scene.json").read_text()).get("fluid")
    if fluid is None:
        return None, None
    return float(fluid["inlet_velocity"]), float(fluid["density"])


#: what a design's power is: the designs of designs.json are one-way, the search's measured
ONE_WAY, TWO_WAY = "one-way (upper estimate)", "two-way (measured)"


def two_way_rows(search: dict) -> list[dict]:
    """A condition's two-way search (its search.json, with its robust.json under
    ``robust``) as design rows: the best design it ran, the study's robust design run two-way
    here, the segmented design and the best single-load wired design each at its best load
    factor, and the one-way power optimum's range at its best two-way load."""
    best, one = search.get("best"), search.get("one_way_optimum")
    if best is None:
        return []

    def row(design, r):
        return {"design": design, "segments": 1, "wiring": "single", "x1_m": [r["x1_m"]],
                "x2_m": [r["x2_m"]], "polarity": [1], "R_Ohm": [r["R_Ohm"]],
                "power_W": r["two_way_power_W"], "one_way_W": r["one_way_W"],
                "settled": r["steady"], "power": TWO_WAY}  # fmt: skip

    rows = [row("two-way optimum", best)]
    robust = search.get("robust") or {}
    if "power_W" in robust:  # the study's robust design, run two-way here
        rows.append({**row("robust (worst case), two-way", {**best, **robust,
                                                            "two_way_power_W": robust["power_W"]}),
                     "x1_m": [robust["x1_m"]], "x2_m": [robust["x2_m"]],
                     "R_Ohm": [robust["R_Ohm"]],
                     "loss_percent": robust["loss_percent"]})  # fmt: skip
    # the one-way best segments on their own loads and the one-way best single-load
    # wiring, each run two-way at its best load factor
    for key, design in (("segmented", "segmented, two-way"), ("wired", "wired, two-way")):
        seg = search.get(key) or {}
        if seg.get("best"):
            d, top = seg["design"], seg["best"]
            rows.append({**row(design, {**best, **top}), "segments": d["segments"],
                         "wiring": d["wiring"], "x1_m": d["x1_m"], "x2_m": d["x2_m"],
                         "polarity": d["polarity"], "R_Ohm": top["R_Ohm"],
                         "gain_over_single_percent": seg["gain_over_single_percent"]})  # fmt: skip
    same = [r for r in search["runs"] if (r["x1_m"], r["x2_m"]) == (one["x1_m"], one["x2_m"])]
    if same:
        rows.append(row("power optimum, two-way", max(same, key=lambda r: r["two_way_power_W"])))
    return rows


def gather(designs, searches, robust_csv, out_csv, out_png):
    """``designs``: each condition's designs.json, in its own folder (beside scene.json);
    ``searches``: the two-way searches' search.json (in <condition>/two_way_search/)."""
    searched = {Path(p).parent.parent.name: json.loads(Path(p).read_text())
                for p in searches if Path(p).name == "search.json"}  # fmt: skip
    for p in (Path(p) for p in searches if Path(p).name == "robust.json"):
        searched.get(p.parent.parent.name, {})["robust"] = json.loads(p.read_text())
    table, conds = [], []
    for path in map(Path, designs):
        c = path.parent.name
        d = json.loads(path.read_text())
        if not d["designs"]:
            continue
        v, rho = _scene(path.parent)
        two_way = two_way_rows(searched[c]) if c in searched else []
        conds.append({"condition": c, "v": v, "rho": rho, "f": 1.0 / d["period_s"],
                      "rows": d["designs"], "two_way": two_way})  # fmt: skip
        for r in [{**r, "power": ONE_WAY} for r in d["designs"]] + two_way:
            table.append({"condition": c, "inlet_velocity_m_s": v, "density_kg_m3": rho,
                          "frequency_hz": 1.0 / d["period_s"],
                          **{k: _cell(val) for k, val in r.items()}})  # fmt: skip
    write_csv(out_csv, table)
    robust = [r for r in read_csv(robust_csv) if r.get("objective") == "power"]
    design_map(conds, robust, out_png)


def _cell(value):
    """A CSV cell: lists (one value a segment) joined by ';'."""
    return ";".join(f"{v:.6g}" for v in value) if isinstance(value, list) else value


def design_map(conds, robust, path):
    if not conds:  # no condition flutters: a map that says so
        fig, ax = plt.subplots(figsize=(6, 2))
        ax.axis("off")
        ax.text(0.5, 0.5, "no condition reached a limit cycle: no design to map",
                ha="center", va="center")  # fmt: skip
        fig.savefig(path, dpi=110)
        plt.close(fig)
        return
    flow = all(c["v"] is not None for c in conds)
    if not flow:  # structure-only scenes: the conditions in turn, at their frequency
        conds = [{**c, "v": float(n), "rho": c["f"]} for n, c in enumerate(conds)]
    fig, (a, b) = plt.subplots(1, 2, figsize=(13, 5.2), constrained_layout=True,
                               gridspec_kw={"width_ratios": [1, 1.35]})  # fmt: skip
    fast = [c["f"] > 20.0 for c in conds]  # the two flutter branches: 22-25 and 13-17 Hz
    P = np.array([pick_design(c["rows"], "power optimum")["power_W"] for c in conds])
    for branch, marker, label in (
        (True, "o", "fast branch (22-25 Hz)"),
        (False, "s", "slow branch (13-17 Hz)"),
    ):
        k = [n for n, f in enumerate(fast) if f == branch]
        if k:
            sc = a.scatter([conds[n]["v"] for n in k], [conds[n]["rho"] for n in k], c=P[k],
                           cmap="viridis", vmin=P.min(), vmax=P.max(), s=90, marker=marker,
                           edgecolors="k", label=label)  # fmt: skip
    for c in conds:
        r = pick_design(c["rows"], "power optimum")
        a.annotate(f"[{r['x1_m'][0]:.2f}, {r['x2_m'][0]:.2f}]\n{r['R_Ohm'][0]:.0f} Ohm",
                   (c["v"], c["rho"]), fontsize=6.5, xytext=(6, 4),
                   textcoords="offset points")  # fmt: skip
        two = pick_design(c["two_way"], "two-way optimum")
        if two:  # searched two-way: ringed, with what it harvests measured
            a.scatter([c["v"]], [c["rho"]], s=260, facecolors="none", edgecolors="tab:orange",
                      linewidths=2)  # fmt: skip
            # left of the marker: the one-way label is right of it, and below-right a
            # neighbour's at the grid's spacing of 0.4-0.6 kg/m^3
            a.annotate(f"two-way {two['power_W']:.3g} W\n{two['R_Ohm'][0]:.0f} Ohm",
                       (c["v"], c["rho"]), fontsize=6.5, color="tab:orange", xytext=(-12, -6),
                       ha="right", textcoords="offset points")  # fmt: skip
    fig.colorbar(sc, ax=a, label="one-way power of the power optimum (W, an upper estimate)")
    a.set_xlabel("inlet velocity v (m/s)" if flow else "condition (no flow: in turn)")
    a.set_ylabel("fluid density rho (kg/m^3)" if flow else "limit-cycle frequency (Hz)")
    # under the axes: inside, it hid a condition's label in the lower left
    a.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.11), ncol=2)
    a.set_title("power-optimal electrode and load over (v, rho)", fontsize=9)
    order = np.argsort([c["v"] for c in conds])
    for y, n in enumerate(order):
        rows = conds[n]["rows"]
        for design, kw in (
            ("voltage optimum", dict(color="tab:red", lw=2)),
            ("power optimum", dict(color="tab:blue", lw=6, alpha=0.7)),
        ):
            r = pick_design(rows, design)
            dy = 0.22 if design == "voltage optimum" else 0.0
            b.plot([r["x1_m"][0], r["x2_m"][0]], [y + dy] * 2,
                   solid_capstyle="butt", **kw)  # fmt: skip
        seg = pick_design(rows, "segmented", "separate", 3)
        for x1, x2 in zip(seg["x1_m"], seg["x2_m"], strict=True):
            b.plot([x1, x2], [y - 0.25] * 2, color="tab:green", lw=4, solid_capstyle="butt")
        two = pick_design(conds[n]["two_way"], "two-way optimum")
        if two:  # beside the one-way power optimum, a little above it
            b.plot([two["x1_m"][0], two["x2_m"][0]], [y + 0.11] * 2, color="tab:orange", lw=3,
                   solid_capstyle="butt")  # fmt: skip
            b.annotate(f"{two['power_W']:.3g} W two-way ({two['one_way_W']:.3g} one-way)",
                       (two["x2_m"][0], y + 0.11), fontsize=6, xytext=(4, -2),
                       textcoords="offset points")  # fmt: skip
    for goal, style in (("worst_case", "--"), ("mean", ":")):
        g = [r for r in robust if r["goal"] == goal]
        if g:
            for xv in (float(g[0]["x1_m"]), float(g[0]["x2_m"])):
                b.axvline(xv, color="k", ls=style, lw=1)
    b.set_yticks(range(len(order)),
                 [f"{conds[n]['condition']} ({'fast' if fast[n] else 'slow'})" for n in order],
                 fontsize=7)  # fmt: skip
    b.set_xlabel("x along the flag (m)")
    b.plot([], [], color="tab:red", lw=2, label="voltage optimum at the study's load")
    b.plot([], [], color="tab:blue", lw=6, alpha=0.7, label="power optimum, one-way (its own load)")
    b.plot([], [], color="tab:green", lw=4, label="3 segments, each on its own load")
    if any(c["two_way"] for c in conds):
        b.plot([], [], color="tab:orange", lw=3, label="two-way optimum (searched, measured)")
    b.plot([], [], color="k", ls="--", lw=1, label="robust design: worst case")
    b.plot([], [], color="k", ls=":", lw=1, label="robust design: mean")
    b.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.09), ncol=3)
    b.set_title(
        "the best electrodes of each condition, conditions by v (one-way unless marked two-way)",
        fontsize=9,
    )
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sm = snakemake  # noqa: F821 (the snakemake object)
    if "design_map" in sm.output.keys():
        gather(
            list(sm.input.designs),
            list(sm.input.searches),
            sm.input.robust,
            sm.output.table,
            sm.output.design_map,
        )
    else:
        rtol = sm.params.prove_rtol if sm.params.prove else None
        one_condition(sm.input.record, list(sm.input.choices), sm.output.designs, rtol)
