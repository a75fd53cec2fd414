"""Our own OpenFOAM library (``src/``): built against Debian's OpenFOAM 1912 at set-up.

It holds the rbf mesh motion (``rbfBeamDisplacement``, ``fluid.mesh_motion: rbf``) and the
wall shear stress from a second-order wall gradient (``secondOrderWallShearStress``,
``fluid.wall_gradient: second_order``).

Debian's binary packages ship no OpenFOAM headers; its source package does (the whole
v1912 tree the binaries were built from: ``apt-get source openfoam``, with ``deb-src``
lines for the same suites). ``wmake/wmakeLnInclude`` links each needed library's headers
into its ``lnInclude``; g++ with wmake's linux64GccDPInt32Opt flags then builds a library
that Debian's solvers load. Two mistakes compile and fail only at run time: a wrong label
size, and a library OpenFOAM did not load (it only warns, and the run dies later with an
unknown type). So a built library is checked for its type names before it is used.

The library is cached by a hash of its sources (``libpehAccMotion-<hash>.so`` in
``~/.cache/peh-acc``): a changed source builds a new one, an unchanged one is reused.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
from pathlib import Path

from peh_io import atomic_path

from ..shim import shim_path

__all__ = [
    "LibraryError",
    "SOURCES",
    "TYPES",
    "library_path",
    "find_library",
    "require_library",
    "find_source_tree",
    "build_library",
    "check_library",
]

SRC = Path(__file__).parent / "src"
SOURCES = sorted(SRC.glob("*.C"))
#: the run-time type names the library must define
TYPES = ("rbfBeamDisplacement", "secondOrderWallShearStress")
#: headers needed, as folders of the source tree's src/
INCLUDES = ("OpenFOAM", "OSspecific/POSIX", "finiteVolume", "meshTools", "dynamicMesh",
            "fvMotionSolver", "lumpedPointMotion", "TurbulenceModels/turbulenceModels",
            "TurbulenceModels/incompressible")  # fmt: skip
#: wmake's linux64GccDPInt32Opt flags (Debian's build): without WM_DP or NoRepository
#: nothing compiles; WM_LABEL_SIZE must be the binaries' 32
FLAGS = (
    "-std=c++11", "-m64", "-DOPENFOAM=1912", "-DWM_DP", "-DWM_LABEL_SIZE=32",
    "-DNoRepository", "-ftemplate-depth-100", "-fPIC", "-O3", "-shared",
)  # fmt: skip
LIBS = ("-lfiniteVolume", "-ldynamicMesh", "-llumpedPointMotion", "-lturbulenceModels",
        "-lincompressibleTurbulenceModels", "-lOpenFOAM")  # fmt: skip


class LibraryError(RuntimeError):
    """The library could not be built, or does not define its types."""


def _hash() -> str:
    h = hashlib.sha256()
    for path in sorted(SRC.iterdir()):
        h.update(path.name.encode() + b"\0" + path.read_bytes())
    h.update(" ".join(FLAGS + LIBS).encode())
    return h.hexdigest()[:12]


def library_path() -> Path:
    """Where the library of the current sources lives (built or not)."""
    return shim_path().parent / f"libpehAccMotion-{_hash()}.so"


def find_library() -> Path | None:
    """The built library of the current sources, or None."""
    path = library_path()
    return path if path.is_file() else None


def require_library(setting: str) -> Path:
    """The built library, for the scene setting ``setting`` that needs it (named in the
    error when it is not built)."""
    lib = find_library()
    if lib is None:
        raise LibraryError(
            f"{setting} needs our OpenFOAM library, which is not built: "
            "run 'python -m openfoam_cases build-library' (bash .ci/setup does)"
        )
    return lib


def find_source_tree() -> Path | None:
    """OpenFOAM's v1912 source tree: ``$PEH_ACC_FOAM_SRC``, or the one ``.ci/setup``
    fetches into the cache (``openfoam-src/openfoam-1912*``)."""
    env = os.environ.get("PEH_ACC_FOAM_SRC")
    if env:
        return Path(env)
    found = sorted((shim_path().parent / "openfoam-src").glob("openfoam-1912*"))
    return found[-1] if found else None


def build_library(source_tree: Path | None = None, target: Path | None = None) -> Path:
    """Compile ``src/*.C`` against ``source_tree``'s headers and Debian's libraries.

    Raises
    ------
    LibraryError
        When there is no source tree, no g++, compilation fails (its output in the
        message), or the result does not define :data:`TYPES`.
    """
    tree = Path(source_tree) if source_tree is not None else find_source_tree()
    if tree is None or not (tree / "wmake/wmakeLnInclude").is_file():
        raise LibraryError(
            "no OpenFOAM v1912 source tree (apt-get source openfoam, with deb-src lines; "
            "bash .ci/setup fetches it, or set PEH_ACC_FOAM_SRC)"
        )
    cxx = os.environ.get("CXX") or shutil.which("g++")
    if cxx is None:
        raise LibraryError("no C++ compiler (g++) found")
    includes = []
    for lib in INCLUDES:
        folder = tree / "src" / lib
        subprocess.run(["sh", str(tree / "wmake/wmakeLnInclude"), "-u", str(folder)],
                       capture_output=True, check=False)  # fmt: skip
        if not (folder / "lnInclude").is_dir():
            raise LibraryError(f"wmakeLnInclude made no {folder / 'lnInclude'}")
        includes.append(f"-I{folder / 'lnInclude'}")
    target = Path(target) if target is not None else library_path()
    target.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(target) as tmp:
        command = [cxx, *FLAGS, *includes, "-o", str(tmp), *map(str, SOURCES), *LIBS]
        proc = subprocess.run(command, capture_output=True, text=True, check=False)
        if proc.returncode != 0:
            raise LibraryError(f"g++ failed (exit {proc.returncode}):\n{proc.stderr[-3000:]}")
        check_library(tmp)
    return target


def check_library(path: Path) -> None:
    """That the library links against the installed OpenFOAM with no undefined symbol
    and defines each of :data:`TYPES` (its run-time type name)."""
    path = Path(path)
    ldd = subprocess.run(["ldd", "-r", str(path)], capture_output=True, text=True, check=False)
    undefined = [ln for ln in ldd.stdout.splitlines() + ldd.stderr.splitlines()
                 if "undefined symbol" in ln]  # fmt: skip
    if ldd.returncode != 0 or undefined:
        raise LibraryError(
            f"{path.name} does not link against the installed OpenFOAM: "
            + ("; ".join(undefined[:3]) or ldd.stderr.strip())
        )
    strings = path.read_bytes()
    missing = [t for t in TYPES if t.encode() + b"\0" not in strings]
    if missing:
        raise LibraryError(f"{path.name} defines no type {', '.join(missing)}")
