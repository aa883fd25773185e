"""``python -m porepack``: the porepack command line (see `porepack.cli`)."""

from __future__ import annotations

import sys

from porepack.cli import main

if __name__ == "__main__":
    sys.exit(main())
