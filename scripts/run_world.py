#!/usr/bin/env python3
"""Run a world file: ``scripts/run_world.py [WORLD] [--seed N] [--out DIR] ...`` (see --help)."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from lfbullet.cli import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
