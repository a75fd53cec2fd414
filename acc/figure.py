"""Figure of a study: steady one-way peak voltage of the ranges, ACC's choice marked.

Built on :class:`matplotlib.figure.Figure` directly (no pyplot), so it needs no
display and changes no global backend.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from .rank import Ranking

__all__ = ["ranking_figure"]

_MARKERS = {
    "acc": ("o", "tab:red", "ACC"),
    "exact-voltage": ("*", "black", "exact optimum (voltage)"),
    "exact-power": ("P", "tab:purple", "exact optimum (power)"),
    "baseline-rotation": ("s", "tab:green", "strain node: max rotation difference"),
    "baseline-node": ("D", "tab:olive", "strain node: node ends"),
    "reference": ("^", "tab:gray", "full coverage"),
}


def _mark(ax, rows, xval, yval):
    for r in rows:
        if r.kind in _MARKERS:
            m, col, lab = _MARKERS[r.kind]
            ax.plot(
                xval(r),
                yval(r),
                m,
                color=col,
                ms=9,
                mfc="none" if m != "*" else col,
                mew=1.8,
                label=lab,
                zorder=5,
            )


def _line_study(ax, ranking: Ranking, xkey: str):
    ex = ranking.exact
    ok = ex.steady
    if xkey == "coverage":
        xs = 100.0 * (ex.x2 - ex.x1) / ranking.settings["station_span_m"]

        def xval(r):
            return r.coverage_percent

        ax.set_xlabel("coverage from the tip, % of the beam length")
    else:
        xs = 0.5 * (ex.x1 + ex.x2)

        def xval(r):
            return r.x_mid

        ax.set_xlabel("electrode centre x_mid, m")
    order = np.argsort(xs)
    ax.plot(
        xs[order][ok[order]],
        ex.peak[order][ok[order]],
        "-",
        color="0.6",
        lw=1,
        label="all station ranges",
    )
    grid = [r for r in ranking.rows if r.kind == "study"]
    grid.sort(key=xval)
    ax.plot(
        [xval(r) for r in grid],
        [r.peak_voltage for r in grid],
        "o-",
        color="tab:blue",
        ms=4,
        label="study ranges",
    )
    _mark(ax, ranking.rows, xval, lambda r: r.peak_voltage)
    ax.set_ylabel("steady peak |phi|, V")


def _free_study(fig, ax, ranking: Ranking):
    ex = ranking.exact
    ok = ex.steady
    sc = ax.scatter(
        ex.x1[ok], ex.x2[ok], c=ex.peak[ok], s=4, marker="s", linewidths=0, cmap="viridis"
    )
    fig.colorbar(sc, ax=ax, label="steady peak |phi|, V")
    _mark(ax, ranking.rows, lambda r: r.x1, lambda r: r.x2)
    ax.set_xlabel("x1, m")
    ax.set_ylabel("x2, m")
    ax.set_aspect("equal")


def ranking_figure(ranking: Ranking, title: str = ""):
    """A matplotlib :class:`~matplotlib.figure.Figure` of the study."""
    fig = Figure(figsize=(7.5, 5.0))
    ax = fig.subplots()
    if ranking.study == "free":
        _free_study(fig, ax, ranking)
    else:
        _line_study(ax, ranking, "coverage" if ranking.study == "tip" else "x_mid")
    handles, labels = ax.get_legend_handles_labels()
    uniq = dict(zip(labels, handles, strict=True))
    ax.legend(uniq.values(), uniq.keys(), fontsize=8, loc="best")
    c = ranking.chosen
    ax.set_title(
        title
        or f"study '{ranking.study}': ACC range [{c.x1:.3f}, {c.x2:.3f}] m, "
        f"{c.peak_voltage:.3g} V (rank {c.rank_voltage})",
        fontsize=10,
    )
    ax.grid(alpha=0.3)
    return fig
