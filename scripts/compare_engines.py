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


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", type=Path, default=Path("runs/engines.csv"), help="CSV written here")
    add_parallel_arguments(ap)
    args = ap.parse_args()
    table = engines.compare(ROOT / "worlds", args.backend, args.workers)
    print(engines.markdown(table))
    engines.write_csv(table, args.out)
    within = all(
        abs(r["path_diff_pct"]) <= 3.0
        and r["success_dynamic"] == r["success_kinematic"]
        and r["collisions_dynamic"] == r["collisions_kinematic"]
        for r in table
    )
    print(f"\nall robots agree (success, collisions, path within 3 %): {within}; CSV: {args.out}")


if __name__ == "__main__":
    main()
