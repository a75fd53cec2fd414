"""Scene model shared by every peh-acc package: one place for parameters and defaults."""

from .load import (
    SceneError,
    add_scene_arguments,
    apply_overrides,
    load_scene,
    load_scene_or_exit,
    parse_scene,
)
from .model import *  # noqa: F403
from .model import __all__ as _model_all
from .stored import stored_scene

__all__ = [
    "SceneError",
    "add_scene_arguments",
    "apply_overrides",
    "load_scene",
    "load_scene_or_exit",
    "parse_scene",
    "stored_scene",
    *_model_all,
]
