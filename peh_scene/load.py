"""Reading a scene file and reporting every problem in it, one line each."""

from __future__ import annotations

import difflib
import sys
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ValidationError

from .model import Scene

__all__ = ["SceneError", "load_scene", "parse_scene", "load_scene_or_exit"]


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


def load_scene(path: str | Path) -> Scene:
    """Read and validate a scene YAML file; raises :class:`SceneError` listing every problem."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise SceneError(str(path), [f"cannot read the scene file: {exc.strerror}"]) from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise SceneError(str(path), [f"not valid YAML: {exc}"]) from None
    return parse_scene(data, str(path))


def load_scene_or_exit(path: str | Path) -> Scene:
    """For command lines: the scene, or one line per problem on stderr and exit status 2."""
    try:
        return load_scene(path)
    except SceneError as exc:
        for line in exc.problems:
            print(f"{exc.source}: {line}", file=sys.stderr)
        raise SystemExit(2) from None
