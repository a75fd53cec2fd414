"""``python -m peh_scene check SCENE.yaml`` / ``python -m peh_scene schema``."""

from __future__ import annotations

import argparse
import json
import sys

from .load import add_scene_arguments, load_scene_or_exit
from .model import Scene


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m peh_scene", description="Validate scene files and print the scene schema."
    )
    sub = parser.add_subparsers(dest="command", required=True)
    check = sub.add_parser("check", help="validate a scene and print it with all defaults filled")
    add_scene_arguments(check)
    sub.add_parser("schema", help="print the JSON schema of a scene")
    args = parser.parse_args(argv)
    if args.command == "schema":
        print(json.dumps(Scene.model_json_schema(), indent=2))
        return 0
    scene = load_scene_or_exit(args.scene, args.set)
    print(scene.model_dump_json(indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
