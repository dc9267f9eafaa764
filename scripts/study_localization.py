#!/usr/bin/env python3
"""Seed 003 localization study: five techniques and the grid search (studies/localization.py)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from lfbullet.studies import localization  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("world", nargs="?", default="worlds/localization.yaml")
    ap.add_argument("--seed", type=int, help="root seed (overrides the world's)")
    ap.add_argument(
        "--out",
        help="output directory (default runs/localization; with --clean runs/localization_clean)",
    )
    ap.add_argument("--clean", action="store_true", help="remove the world's sensor faults")
    ap.add_argument("--no-grid", action="store_true", help="skip the grid search")
    args = ap.parse_args()
    out = args.out or ("runs/localization_clean" if args.clean else "runs/localization")
    localization.run(args.world, args.seed, out, clean=args.clean, grid=not args.no_grid)


if __name__ == "__main__":
    main()
