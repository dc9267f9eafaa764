#!/usr/bin/env python3
"""Kinematic vs dynamic engine on the bundled leader-follower worlds (studies/engines.py)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from lfbullet.parallel import add_parallel_arguments  # noqa: E402
from lfbullet.studies import engines  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", type=Path, default=Path("runs/engines.csv"), help="CSV written here")
    add_parallel_arguments(ap)
    args = ap.parse_args(argv)
    print(engines.run(ROOT / "worlds", args.out, args.backend, args.workers))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
