"""Study configs: files that extend another, their references, each condition's scene.

Study config files may extend another (``extends: config/config.yaml``).

A study that differs from another in a few keys names that one and says only what
differs: the paper's study is the default study with every range two-way. The path is
relative to the workflow folder, as ``scene`` is. The extending file's keys replace the
base's, but ``set`` (the overrides of every condition) is merged key by key, the
extending file's winning; a base may extend another in turn.
"""

from __future__ import annotations

import json
from pathlib import Path

import yaml

from .load import SceneError, load_scene

__all__ = [
    "extend_config",
    "load_study_config",
    "check_references",
    "condition_levels",
    "condition_overrides",
    "record_level",
    "condition_scene",
]


def extend_config(config: dict, base_dir, _seen: tuple = ()) -> dict:
    """``config`` laid over the file it ``extends`` (a new dict, without ``extends``);
    ``config`` itself when it extends none. Raises ValueError naming ``extends`` when the
    file is missing, is not a mapping, or the chain comes back on itself."""
    if "extends" not in config:
        return dict(config)
    rest = dict(config)
    path = Path(rest.pop("extends"))
    path = (path if path.is_absolute() else Path(base_dir) / path).resolve()
    if path in _seen:
        raise ValueError(f"extends: {path} extends itself (through {len(_seen)} files)")
    if not path.is_file():
        raise ValueError(f"extends: {path}: no such file")
    base = yaml.safe_load(path.read_text())
    if not isinstance(base, dict):
        raise ValueError(f"extends: {path}: not a study config (a mapping of keys)")
    base = extend_config(base, base_dir, (*_seen, path))
    merged = {**base, **rest}
    if "set" in base or "set" in rest:
        merged["set"] = {**(base.get("set") or {}), **(rest.get("set") or {})}
    return merged


def load_study_config(path, base_dir) -> dict:
    """A study config file, with what it ``extends`` (:func:`extend_config`)."""
    config = yaml.safe_load(Path(path).read_text()) or {}
    if not isinstance(config, dict):
        raise ValueError(f"{path}: not a study config (a mapping of keys)")
    return extend_config(config, base_dir, (Path(path).resolve(),))


def condition_levels(config: dict) -> dict[str, str]:
    """Each condition's accuracy level: its own (``levels``), else the study's."""
    own = config.get("levels") or {}
    return {c: own.get(c, config["accuracy"]) for c in config["conditions"]}


def record_level(config: dict) -> str:
    """The accuracy study's level whose measured errors and cost the study's level
    (``accuracy``) has: the level of its mesh. The accuracy study names its levels after
    their meshes, so ``precise`` (fine's mesh, step and tolerance: the level the 1 % rule
    picks) is measured as ``fine``; a level without ``fluid.mesh`` is its own name."""
    level = config["accuracy"]
    return str((config["accuracy_levels"].get(level) or {}).get("fluid.mesh", level))


def check_references(config: dict) -> None:
    """The names a (schema-checked) config uses exist: accuracy levels, conditions.

    Raises
    ------
    ValueError
        Naming the key and the name that is not there, with the names that are.
    """
    conditions = config["conditions"]
    levels = config["accuracy_levels"]
    for c, level in {"accuracy": config["accuracy"], **(config.get("levels") or {})}.items():
        if level not in levels:
            where = "accuracy" if c == "accuracy" else f"levels: {c}"
            raise ValueError(
                f"config: {where}: '{level}' is not one of the accuracy_levels "
                f"({', '.join(levels)})"
            )
    for c, src in (config.get("warm_start_from") or {}).items():
        if c not in conditions or src not in conditions or c == src:
            raise ValueError(
                f"config: warm_start_from: {c}: {src}: both must be conditions, and differ "
                f"({', '.join(conditions)})"
            )
    searched = (config.get("two_way_search") or {}).get("conditions")
    for key, names in (("confirm", config.get("confirm")),
                       ("time_step_scale", config.get("time_step_scale")),
                       ("levels", config.get("levels")),
                       ("two_way_search: conditions", searched)):  # fmt: skip
        for c in names or []:
            if c not in conditions:
                raise ValueError(
                    f"config: {key}: '{c}' is not a condition ({', '.join(conditions)})"
                )


def condition_scene(base_scene, sets: list[str], condition: str):
    """The base scene with a condition's overrides; ValueError naming the condition."""
    try:
        return load_scene(base_scene, sets)
    except SceneError as exc:
        raise ValueError(f"config: conditions: {condition}: {exc}") from None


def _as_sets(merged: dict) -> list[str]:
    return [f"{k}={json.dumps(merged[k])}" for k in sorted(merged)]


def condition_overrides(config: dict, condition: str, base_scene) -> list[str]:
    """The --set overrides of a condition, one value a key in sorted order (so that a
    config written back with its keys in another order plans the same jobs): study-wide,
    then the condition's accuracy level, then the condition's own, each winning over the
    one before; then its time_step_scale on the fluid.dt that these give, and, where the
    scene ends on its limit cycle (time.settle), the studies whose criterion ranges must
    settle too."""
    merged = {
        **(config.get("set") or {}),
        **config["accuracy_levels"][condition_levels(config)[condition]],
        **config["conditions"][condition],
    }
    # the scene these give: its fluid step is what time_step_scale scales (so that each
    # level keeps its own steps a period), and whether it ends on its limit cycle
    scene = condition_scene(base_scene, _as_sets(merged), condition)
    scale = (config.get("time_step_scale") or {}).get(condition)
    if scale is not None:
        if scene.fluid is None:
            raise ValueError(f"config: time_step_scale: {condition}: the scene has no fluid")
        merged["fluid.dt"] = float(f"{float(scene.fluid.dt) * float(scale):.12g}")
    # a run ends on its limit cycle only when the ranges the study's criterion chooses
    # have settled too, as their ranking tests them
    if scene.time.settle is not None:
        merged["time.settle.studies"] = list(config.get("studies") or [])
        if "electrode_length" in config:
            merged["time.settle.electrode_length"] = float(config["electrode_length"])
    return _as_sets(merged)
