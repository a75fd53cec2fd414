"""The record a run that did not settle leaves behind: its tip and voltage history, what
the motion was doing, and a figure of both.

The workflow deletes a failed job's declared outputs (``beam.npz``, ``coupling.csv``);
these files are not among them, so the history that did not settle stays readable, and
the study's incomplete report links them.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from peh_io import atomic_path

from ..output import write_json, write_npz

__all__ = ["UNSETTLED", "write_unsettled"]

#: the stem of the record: unsettled.json, unsettled.npz, unsettled.png
UNSETTLED = "unsettled"


def write_unsettled(out_dir, t, tip, voltage, info: dict) -> dict:
    """Write ``unsettled.npz`` (t, tip, voltage), ``unsettled.png`` and ``unsettled.json``
    (``info`` with the file names); returns the json's content."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    arrays = {"t": np.asarray(t, float), "tip": np.asarray(tip, float)}
    if voltage is not None:
        arrays["voltage"] = np.asarray(voltage, float)
    write_npz(out_dir / f"{UNSETTLED}.npz", **arrays)
    rows = 2 if voltage is not None else 1
    fig, axes = plt.subplots(rows, 1, figsize=(8, 2.6 * rows), sharex=True, squeeze=False)
    axes[0, 0].plot(arrays["t"], arrays["tip"], lw=0.8)
    axes[0, 0].set_ylabel("tip displacement (m)")
    if voltage is not None:
        axes[1, 0].plot(arrays["t"], arrays["voltage"], lw=0.8, color="C1")
        axes[1, 0].set_ylabel("voltage (V)")
    axes[-1, 0].set_xlabel("t (s)")
    axes[0, 0].set_title(info.get("reason", ""), fontsize=9)
    fig.tight_layout()
    with atomic_path(out_dir / f"{UNSETTLED}.png") as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
    record = {**info, "npz": f"{UNSETTLED}.npz", "figure": f"{UNSETTLED}.png"}
    write_json(out_dir / f"{UNSETTLED}.json", record)
    return record
