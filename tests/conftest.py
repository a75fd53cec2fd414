import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

from peh_scene import parse_scene  # noqa: E402


@pytest.fixture
def scene():
    """Build a scene from keyword sections (the defaults fill the rest)."""

    def make(**sections):
        return parse_scene(sections)

    return make
