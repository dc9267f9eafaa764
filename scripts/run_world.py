#!/usr/bin/env python3
"""Run a world file: ``scripts/run_world.py [WORLD] [--seed N] [--out DIR] ...`` (see --help)."""

import os
import sys

# Before anything slow: Ctrl-C / SIGTERM exit 130 with one line, also while modules import.
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from scripts._support import exit_on_interrupt, run

exit_on_interrupt(__name__)


from lfbullet.cli import main  # noqa: E402

if __name__ == "__main__":
    run(main)
