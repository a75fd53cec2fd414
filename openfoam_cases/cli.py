"""Command line: ``python -m openfoam_cases {build, build-shim, build-library, check-mesh,
prescribed}``."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

__all__ = ["main"]


def _say(line: str) -> None:
    print(line, file=sys.stderr, flush=True)


def _build(args: argparse.Namespace) -> int:
    from peh_scene import load_scene_or_exit

    from .builder import BuildError, build_case

    scene = load_scene_or_exit(args.scene, args.set)
    try:
        case = build_case(
            scene,
            args.out,
            end_time=args.end_time,
            overwrite=args.overwrite,
            strict=args.strict,
            progress=_say,
        )
    except BuildError as exc:
        _say(f"build: {exc}")
        return 2
    _say(f"wrote {case.path} ({case.n_points} lumped points)")
    return 0 if case.mesh_report is None or case.mesh_report.ok or not args.strict else 1


def _build_shim(args: argparse.Namespace) -> int:
    from .shim import ShimError, build_shim

    try:
        path = build_shim(Path(args.out) if args.out else None)
    except ShimError as exc:
        _say(f"build-shim: {exc}")
        return 1
    print(path)
    return 0


def _build_library(args: argparse.Namespace) -> int:
    from .foam_lib import LibraryError, build_library, find_library

    found = find_library()
    if found is not None and not args.force:
        print(found)
        return 0
    try:
        path = build_library(Path(args.source) if args.source else None)
    except LibraryError as exc:
        _say(f"build-library: {exc}")
        return 1
    print(path)
    return 0


def _check_mesh(args: argparse.Namespace) -> int:
    from .checkmesh import check_mesh

    report = check_mesh(Path(args.case), args.time)
    print(report.summary())
    return 0 if report.ok else 1


def _prescribed(args: argparse.Namespace) -> int:
    from .case import FluidCase
    from .checkmesh import check_mesh
    from .mesh_quality import written_times
    from .prescribed import TravellingWave, run_prescribed

    case = FluidCase(args.case)
    length = float(case.s[-1])
    wave = TravellingWave.with_tip(
        length,
        args.tip_deflection,
        args.tip_rotation,
        frequency=args.frequency,
        wavelength=args.wavelength,
        ramp=args.ramp,
    )
    result = run_prescribed(case, wave, args.end_time, n_outer=args.outer)
    reports = {t: check_mesh(case.path, t) for t in written_times(case.path)}
    worst = max(reports, key=lambda t: reports[t].max_non_orthogonality, default=None)
    summary = {
        "case": str(case.path),
        "motion": {
            "tip_deflection_m": args.tip_deflection,
            "tip_rotation_rad": args.tip_rotation,
            "frequency_Hz": args.frequency,
            "wavelength_m": args.wavelength,
            "exponent": wave.exponent,
        },
        "steps": int(result.time.size),
        "mean_correctors": float(result.correctors.mean()) if result.correctors.size else 0.0,
        "max_tip_deflection_m": float(abs(result.tip[:, 1] - case.rest_points()[-1, 1]).max()),
        "max_courant": result.max_courant,
        "max_continuity": result.max_continuity,
        "timings": result.timings.as_dict(),
        "mesh": {
            t: {
                "ok": r.ok,
                "max_non_orthogonality_deg": r.max_non_orthogonality,
                "max_skewness": r.max_skewness,
                "min_volume_m3": r.min_volume,
                "failures": r.failures,
            }
            for t, r in reports.items()
        },
        "worst_time": worst,
    }
    print(json.dumps(summary, indent=2))
    return 0 if all(r.ok for r in reports.values()) else 1


def main(argv: list[str] | None = None) -> int:
    from peh_scene import add_scene_arguments

    parser = argparse.ArgumentParser(
        prog="python -m openfoam_cases",
        description="Build and run pimpleFoam cases coupled to the beam through files.",
    )
    sub = parser.add_subparsers(dest="command", required=True)

    b = sub.add_parser("build", help="write a pimpleFoam case from a scene")
    add_scene_arguments(b, "scene YAML file with a fluid: section")
    b.add_argument("--out", required=True, help="case directory to create")
    b.add_argument("--end-time", type=float, default=None, help="s (default: scene time.end)")
    b.add_argument("--overwrite", action="store_true", help="replace an existing case")
    b.add_argument("--strict", action="store_true", help="fail when checkMesh fails")
    b.set_defaults(func=_build)

    s = sub.add_parser("build-shim", help="compile the poll shim (sleep in ms) for LD_PRELOAD")
    s.add_argument("--out", default=None, help="shared object path (default: ~/.cache/peh-acc)")
    s.set_defaults(func=_build_shim)

    lib = sub.add_parser(
        "build-library",
        help="build our OpenFOAM library (the rbf mesh motion) against Debian's OpenFOAM "
        "1912 source tree; cached by a hash of its sources",
    )
    lib.add_argument("--source", default=None,
                     help="OpenFOAM v1912 source tree (default: $PEH_ACC_FOAM_SRC, or the one "
                     "bash .ci/setup fetches into ~/.cache/peh-acc/openfoam-src)")  # fmt: skip
    lib.add_argument("--force", action="store_true", help="build even when it is cached")
    lib.set_defaults(func=_build_library)

    c = sub.add_parser("check-mesh", help="run checkMesh and summarise")
    c.add_argument("case")
    c.add_argument("--time", default=None, help="time name or latestTime (default: constant)")
    c.set_defaults(func=_check_mesh)

    p = sub.add_parser("prescribed", help="run a case with a prescribed flapping motion")
    p.add_argument("case")
    p.add_argument("--end-time", type=float, required=True, help="s")
    p.add_argument("--tip-deflection", type=float, default=0.15, help="m")
    p.add_argument("--tip-rotation", type=float, default=0.6, help="rad")
    p.add_argument("--frequency", type=float, default=5.0, help="Hz")
    p.add_argument("--wavelength", type=float, default=float("inf"), help="m (inf: standing)")
    p.add_argument("--ramp", type=float, default=0.05, help="s of smooth start")
    p.add_argument("--outer", type=int, default=None, help="max outer correctors a step")
    p.set_defaults(func=_prescribed)

    args = parser.parse_args(argv)
    return args.func(args)
