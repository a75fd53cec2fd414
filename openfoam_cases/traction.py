"""Viscous traction on the beam: wall shear stress sampled every step, lumped to the points.

forces.out holds the pressure part only. When a scene asks for viscous traction the case
gets two function objects: one computing the wall shear stress on the beam patches and a
``surfaces`` sampler writing it with the patch faces (VTK) every time step. At each new time
step the sampler's latest output (the step just finished) is read, each face's force
``-rho * tau_w * A`` (OpenFOAM's wall shear stress is kinematic and acts on the fluid) is
given to the nearest lumped point with its moment about that point, and the sums are handed
over with every exchange of the new step: viscous traction lags one step behind.

``fluid.wall_gradient`` chooses the function object: OpenFOAM's ``wallShearStress`` (the
patch's one-sided snGrad, first order in the first cell's height) or our
``secondOrderWallShearStress`` (openfoam_cases.foam_lib: a quadratic through the first two
cells' centres and the wall). Each writes its own field; the sample holds one of them.
"""

from __future__ import annotations

import base64
import re
import shutil
from pathlib import Path
from typing import Any, Literal

import numpy as np

from .foam import time_directories

__all__ = [
    "traction_functions",
    "TractionSampler",
    "SAMPLER",
    "SHEAR_FIELDS",
    "read_patch_sample",
    "discard_samples_after",
]

#: Name of the sampling function object (its output is postProcessing/<SAMPLER>/<time>/).
SAMPLER = "beamShearSample"
#: fluid.wall_gradient -> the function object's type, which is also the field it writes
SHEAR_FIELDS = {"first_order": "wallShearStress", "second_order": "secondOrderWallShearStress"}


def traction_functions(
    patches: list[str], wall_gradient: Literal["first_order", "second_order"] = "first_order"
) -> dict[str, Any]:
    """Function objects computing and sampling wall shear stress on ``patches``, with
    OpenFOAM's one-sided wall gradient (first_order) or ours from two cells (second_order,
    which needs our OpenFOAM library)."""
    field = SHEAR_FIELDS[wall_gradient]
    if wall_gradient == "second_order":
        from .foam_lib import require_library

        libs = [f'"{require_library("fluid.wall_gradient: second_order")}"']
    else:
        libs = ["fieldFunctionObjects"]
    return {
        "beamShear": {
            "type": field,
            "libs": libs,
            "patches": list(patches),
            "writeControl": "writeTime",
            "log": False,
        },
        SAMPLER: {
            "type": "surfaces",
            "libs": ["sampling"],
            "writeControl": "timeStep",
            "writeInterval": 1,
            "surfaceFormat": "vtk",
            "interpolationScheme": "cellPoint",
            "fields": [field],
            "surfaces": {
                p: {"type": "patch", "patches": [p], "interpolate": False} for p in patches
            },
        },
    }


_ARRAY = re.compile(
    rb"<DataArray type='(\w+)' Name='(\w+)'(?: NumberOfComponents='(\d+)')? "
    rb"format='binary'>\s*([A-Za-z0-9+/=]+)\s*</DataArray>"
)
_TYPES = {b"Float32": np.float32, b"Float64": np.float64, b"Int32": np.int32, b"Int64": np.int64}


def read_patch_sample(path: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Face centres (m, 3), areas (m,) and wall shear stress (m, 3) of one sampled patch
    (whichever of :data:`SHEAR_FIELDS` it holds).

    The sampler's .vtp holds every array inline, base64 with one UInt64 byte count in
    front. Read here in a fraction of a millisecond; pyvista's reader and its cell
    centres and sizes took 13 ms a patch, every time step. A file of another layout (not
    all faces quadrilaterals, or not inline binary) goes through pyvista.
    """
    raw = Path(path).read_bytes()
    arrays = {}
    for kind, name, ncomp, data in _ARRAY.findall(raw):
        values = np.frombuffer(base64.b64decode(data)[8:], dtype=_TYPES[kind])
        arrays[name.decode()] = values.reshape(-1, int(ncomp)) if ncomp else values
    field = next((f for f in SHEAR_FIELDS.values() if f in arrays), None)
    needed = {"Points", "connectivity", "offsets"}
    offsets = arrays.get("offsets")
    if field and needed <= arrays.keys() and np.all(np.diff(offsets, prepend=0) == 4):
        quads = arrays["Points"].astype(float)[arrays["connectivity"].reshape(-1, 4)]
        # a planar quadrilateral's area is half the cross product of its diagonals
        diag = np.cross(quads[:, 2] - quads[:, 0], quads[:, 3] - quads[:, 1])
        area = 0.5 * np.linalg.norm(diag, axis=1)
        return quads.mean(axis=1), area, arrays[field].astype(float)
    import pyvista as pv

    surf = pv.read(path)
    area = np.asarray(surf.compute_cell_sizes(length=False, area=True, volume=False)["Area"])
    centres = np.asarray(surf.cell_centers().points)
    field = next((f for f in SHEAR_FIELDS.values() if f in surf.cell_data), None)
    if field is None:
        raise KeyError(f"{path}: no wall shear stress ({', '.join(SHEAR_FIELDS.values())})")
    return centres, area, np.asarray(surf.cell_data[field], dtype=float)


class TractionSampler:
    """Reads the sampled wall shear stress and lumps it onto the lumped points.

    Parameters
    ----------
    case_path : the case directory
    patches : beam patches
    rho : fluid density, kg/m^3
    """

    def __init__(
        self, case_path: Path, patches: list[str], rho: float, keep_every: float | None = None
    ):
        self.keep_every = keep_every
        self.root = Path(case_path) / "postProcessing" / SAMPLER
        self.patches = list(patches)
        self.rho = rho
        self._faces: tuple[np.ndarray, np.ndarray] | None = None  # centres (m, 2), force (m, 2)
        self.time: float | None = None

    def _latest(self) -> Path | None:
        """The newest sample; older ones are removed (only the newest is ever read), so the
        folder holds one or two entries instead of one per time step: listing thousands
        of them made the exchange ten times slower on long runs."""
        if not self.root.is_dir():
            return None
        times = time_directories(self.root)
        for t, older in times[:-1]:
            if not self._kept(t):
                shutil.rmtree(older, ignore_errors=True)
        return times[-1][1] if times else None

    def _kept(self, t: float) -> bool:
        """Samples at the field write times stay: a run resumed (or warm-started) there
        needs the sample of the step it resumes after."""
        if not self.keep_every:
            return False
        k = round(t / self.keep_every)
        return k >= 1 and abs(t - k * self.keep_every) <= 1e-6 * self.keep_every

    def update(self) -> None:
        """Read the latest sampled step (call at a new time step)."""
        latest = self._latest()
        if latest is None:
            self._faces = None
            return
        centres, forces = [], []
        for p in self.patches:
            path = latest / f"{p}.vtp"
            if not path.is_file():
                raise FileNotFoundError(f"{path}: no wall shear stress sample for patch {p}")
            centre, area, tau = read_patch_sample(path)
            centres.append(centre[:, :2])
            forces.append(-self.rho * tau[:, :2] * area[:, None])
        self._faces = (np.vstack(centres), np.vstack(forces))
        self.time = float(latest.name)

    @property
    def faces(self) -> int:
        """Faces in the sample read last (0 before the first)."""
        return 0 if self._faces is None else int(self._faces[0].shape[0])

    def lumped(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Viscous force at each lumped point and its moment about the point, per mesh
        depth, as forces.out gives the pressure's: each face's force goes to the nearest
        point with the moment of its lever from the point. On a plate with thickness the
        shear on its faces, half the thickness off the axis, turns the section (the
        Turek-Hron flag's 20 mm); on a baffle the lever lies along the shear and the moment
        vanishes.

        Parameters
        ----------
        points : (n, 2) current lumped-point positions, m

        Returns
        -------
        forces : (n, 2) N (zeros before the first sample)
        moments : (n,) N m, counterclockwise
        """
        points = np.asarray(points, dtype=float)
        out = np.zeros_like(points)
        moments = np.zeros(points.shape[0])
        if self._faces is None:
            return out, moments
        centres, forces = self._faces
        d2 = ((centres[:, None, :] - points[None, :, :]) ** 2).sum(axis=2)
        nearest = d2.argmin(axis=1)
        np.add.at(out, nearest, forces)
        lever = centres - points[nearest]
        np.add.at(moments, nearest, lever[:, 0] * forces[:, 1] - lever[:, 1] * forces[:, 0])
        return out, moments


def discard_samples_after(case_path: Path, t: float, tol: float) -> None:
    """Remove the wall shear stress samples after ``t`` (a run resumed at ``t`` must read
    the sample of ``t``, not those a stopped run wrote beyond it)."""
    root = Path(case_path) / "postProcessing" / SAMPLER
    if root.is_dir():
        for ts, d in time_directories(root):
            if ts > t + tol:
                shutil.rmtree(d, ignore_errors=True)
