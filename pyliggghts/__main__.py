"""``python -m pyliggghts`` is the ``pyliggghts`` command."""

import sys

from .cli import main

sys.exit(main())
