"""Reading a scene file and reporting every problem in it, one line each."""

from __future__ import annotations

import copy
import difflib
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ValidationError

from .model import Scene

__all__ = [
    "SceneError",
    "load_scene",
    "parse_scene",
    "load_scene_or_exit",
    "apply_overrides",
    "add_scene_arguments",
]


class SceneError(ValueError):
    """A scene that cannot be used. ``problems`` holds one line per problem."""

    def __init__(self, source: str, problems: list[str]):
        self.source = source
        self.problems = problems
        super().__init__(f"{source}: " + "\n".join(problems))


def _fields_at(loc: tuple[Any, ...]) -> list[str]:
    """Names of the fields allowed at the parent of ``loc`` (for typo hints)."""
    model: type[BaseModel] | None = Scene
    for part in loc[:-1]:
        if model is None or not isinstance(part, str) or part not in model.model_fields:
            return []
        ann = model.model_fields[part].annotation
        candidates = [ann, *getattr(ann, "__args__", ())]
        model = next(
            (c for c in candidates if isinstance(c, type) and issubclass(c, BaseModel)), None
        )
    return list(model.model_fields) if model is not None else []


def _describe(err: dict[str, Any]) -> str:
    loc = tuple(p for p in err["loc"] if not (isinstance(p, str) and p.startswith("function-")))
    where = ".".join(str(p) for p in loc) or "scene"
    msg = err["msg"]
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, ") :]
    if err["type"] == "extra_forbidden":
        close = difflib.get_close_matches(str(loc[-1]), _fields_at(loc), n=1)
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        return f"{where}: unknown key{hint}"
    got = err.get("input")
    if err["type"] in ("missing",) or isinstance(got, dict):
        return f"{where}: {msg}"
    return f"{where}: {msg} (got {got!r})"


def parse_scene(data: Any, source: str = "<scene>") -> Scene:
    """Validate a mapping (as read from YAML) into a :class:`Scene`."""
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise SceneError(source, [f"scene: expected a mapping at the top level, got {data!r}"])
    try:
        return Scene.model_validate(data)
    except ValidationError as exc:
        raise SceneError(source, [_describe(e) for e in exc.errors()]) from None


def apply_overrides(data: Any, overrides: Sequence[str], source: str = "<scene>") -> dict:
    """The scene mapping with ``KEY.PATH=VALUE`` settings applied (VALUE read as YAML).

    A study fans out one scene file into many runs this way, e.g.
    ``fluid.inlet_velocity=10.3`` or ``circuit.electrode=[0.4, 0.7]``; sections that are
    absent are created. The result is validated as usual, so a misspelt key is reported
    like one in the file.
    """
    data = copy.deepcopy(data) if data is not None else {}
    problems = []
    for item in overrides:
        path, sep, text = item.partition("=")
        keys = path.strip().split(".")
        if not sep or not all(keys):
            problems.append(f"--set {item!r}: expected KEY.PATH=VALUE, e.g. fluid.dt=1e-4")
            continue
        try:
            value = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            problems.append(f"--set {path}: value {text!r} is not valid YAML ({exc})")
            continue
        node = data
        for depth, key in enumerate(keys[:-1]):
            child = node.get(key)
            if child is None:
                child = node[key] = {}
            if not isinstance(child, dict):
                where = ".".join(keys[: depth + 1])
                problems.append(f"--set {path}: {where} is a value ({child!r}), not a section")
                break
            node = child
        else:
            node[keys[-1]] = value
    if problems:
        raise SceneError(source, problems)
    return data


def load_scene(path: str | Path, overrides: Sequence[str] = ()) -> Scene:
    """Read and validate a scene YAML file, with ``overrides`` (``KEY.PATH=VALUE``) applied;
    raises :class:`SceneError` listing every problem."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise SceneError(str(path), [f"cannot read the scene file: {exc.strerror}"]) from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise SceneError(str(path), [f"not valid YAML: {exc}"]) from None
    if overrides and (data is None or isinstance(data, dict)):  # else parse_scene says why
        data = apply_overrides(data, overrides, str(path))
    return parse_scene(data, str(path))


def load_scene_or_exit(path: str | Path, overrides: Sequence[str] = ()) -> Scene:
    """For command lines: the scene, or one line per problem on stderr and exit status 2."""
    try:
        return load_scene(path, overrides)
    except SceneError as exc:
        for line in exc.problems:
            print(f"{exc.source}: {line}", file=sys.stderr)
        raise SystemExit(2) from None


def add_scene_arguments(parser, help: str = "scene YAML file") -> None:
    """The scene argument of every command line, and its repeatable ``--set``."""
    parser.add_argument("scene", help=help)
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY.PATH=VALUE",
        help="change one scene value (VALUE in YAML; repeatable), e.g. "
        "--set fluid.inlet_velocity=10.3 --set 'circuit.electrode=[0.4, 0.7]'",
    )
