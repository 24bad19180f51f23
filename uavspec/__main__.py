"""``python -m uavspec``: the same as the ``uavspec`` command."""

from __future__ import annotations

import sys

from uavspec.cli import main

if __name__ == "__main__":
    sys.exit(main())
