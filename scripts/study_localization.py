#!/usr/bin/env python3
"""Cosson et al. 2021 localization study: five techniques and the grid search.

See lfbullet/studies/localization.py.
"""

from __future__ import annotations

import os
import sys

# Before anything slow: Ctrl-C / SIGTERM exit 130 with one line, also while modules import.
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from scripts._support import count, exit_on_interrupt, run, script_parser

exit_on_interrupt(__name__)

from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
from lfbullet.cli import run_study  # noqa: E402
from lfbullet.studies import localization  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    ap = script_parser(description=__doc__)
    ap.add_argument("world", nargs="?", default=str(REPO / "worlds" / "localization.yaml"))
    ap.add_argument(
        "--seed", type=count(least=0, most=2**63 - 1), help="root seed (overrides the world's)"
    )
    ap.add_argument(
        "--out",
        help="output directory (default runs/localization; with --clean runs/localization_clean)",
    )
    ap.add_argument("--clean", action="store_true", help="remove the world's sensor faults")
    ap.add_argument("--no-grid", action="store_true", help="skip the grid search")
    ap.add_argument("--quick", action="store_true", help="smoke run: a 2-point grid per filter")
    args = ap.parse_args(argv)
    out = args.out or ("runs/localization_clean" if args.clean else "runs/localization")
    return run_study(
        lambda: localization.run(
            args.world, args.seed, out, clean=args.clean, grid=not args.no_grid, quick=args.quick
        )
    )


if __name__ == "__main__":
    run(main)
