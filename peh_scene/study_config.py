"""Study config files that extend another (``extends: config/config.yaml``).

A study that differs from another in a few keys names that one and says only what
differs: the paper's study is the default study with every range two-way. The path is
relative to the workflow folder, as ``scene`` is. The extending file's keys replace the
base's, but ``set`` (the overrides of every condition) is merged key by key, the
extending file's winning; a base may extend another in turn.
"""

from __future__ import annotations

from pathlib import Path

import yaml

__all__ = ["extend_config", "load_study_config"]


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
