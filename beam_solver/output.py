"""Result files of a beam run: beam.npz, a ParaView time series, summary.json.

Every file is written to a temporary name in the output directory and renamed
when complete, so a failed run leaves no half-written result behind.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path
from xml.sax.saxutils import quoteattr

import meshio
import numpy as np

__all__ = ["write_npz", "write_json", "write_text", "write_vtk_series"]


def _atomic_path(target: Path) -> Path:
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", dir=target.parent)
    os.close(fd)
    return Path(tmp)


def write_npz(target: Path, **arrays) -> None:
    tmp = _atomic_path(target)
    try:
        with open(tmp, "wb") as fh:
            np.savez(fh, **arrays)
        os.replace(tmp, target)
    finally:
        tmp.unlink(missing_ok=True)


def write_text(target: Path, text: str) -> None:
    tmp = _atomic_path(target)
    try:
        tmp.write_text(text)
        os.replace(tmp, target)
    finally:
        tmp.unlink(missing_ok=True)


def write_json(target: Path, data: dict) -> None:
    write_text(target, json.dumps(data, indent=2) + "\n")


def write_vtk_series(
    target_dir: Path,
    name: str,
    t: np.ndarray,
    x: np.ndarray,
    z: np.ndarray,
    point_data: dict[str, np.ndarray],
) -> Path:
    """Polyline frames ``name_XXXX.vtu`` and an index ``name.pvd`` ParaView opens.

    Points are (x, z, 0): the beam's plane is OpenFOAM's (x, y) plane, so the
    series overlays the fluid case. ``x``, ``z`` and each point-data array are
    (n_frames, n_points).
    """
    target_dir = Path(target_dir)
    target_dir.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{target_dir.name}.", dir=target_dir.parent))
    try:
        n = x.shape[1]
        cells = [("line", np.stack([np.arange(n - 1), np.arange(1, n)], axis=1))]
        entries = []
        for k in range(t.size):
            pts = np.stack([x[k], z[k], np.zeros(n)], axis=1)
            data = {key: val[k] for key, val in point_data.items()}
            fname = f"{name}_{k:05d}.vtu"
            meshio.write(tmp / fname, meshio.Mesh(pts, cells, point_data=data))
            entries.append(
                f'    <DataSet timestep="{t[k]:.9g}" part="0" file={quoteattr(fname)}/>'
            )
        pvd = (
            '<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n'
            "  <Collection>\n" + "\n".join(entries) + "\n  </Collection>\n</VTKFile>\n"
        )
        (tmp / f"{name}.pvd").write_text(pvd)
        if target_dir.exists():
            shutil.rmtree(target_dir)
        os.replace(tmp, target_dir)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp)
    return target_dir / f"{name}.pvd"
