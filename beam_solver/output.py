"""Result files of a beam run: beam.npz, a ParaView time series, summary.json.

Every file is written to a temporary name in the output directory and renamed
when complete, so a failed run leaves no half-written result behind.
"""

from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import quoteattr

import meshio
import numpy as np

from peh_io import atomic_dir, atomic_path, write_json, write_text

__all__ = ["write_npz", "write_json", "write_text", "write_vtk_series"]


def write_npz(target: Path, **arrays) -> None:
    with atomic_path(target) as tmp, open(tmp, "wb") as fh:
        np.savez(fh, **arrays)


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
    with atomic_dir(target_dir) as tmp:
        n = x.shape[1]
        cells = [("line", np.stack([np.arange(n - 1), np.arange(1, n)], axis=1))]
        entries = []
        for k in range(t.size):
            pts = np.stack([x[k], z[k], np.zeros(n)], axis=1)
            data = {key: val[k] for key, val in point_data.items()}
            fname = f"{name}_{k:05d}.vtu"
            meshio.write(tmp / fname, meshio.Mesh(pts, cells, point_data=data))
            entries.append(f'    <DataSet timestep="{t[k]:.9g}" part="0" file={quoteattr(fname)}/>')
        pvd = (
            '<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n'
            "  <Collection>\n" + "\n".join(entries) + "\n  </Collection>\n</VTKFile>\n"
        )
        (tmp / f"{name}.pvd").write_text(pvd)
    return target_dir / f"{name}.pvd"
