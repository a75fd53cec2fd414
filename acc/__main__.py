"""``python -m acc``: see :mod:`acc.cli`."""

import sys

from .cli import main

sys.exit(main())
