#!/usr/bin/env python3
"""Kinematic vs dynamic engine on the bundled leader-follower worlds, beside the dynamic engine's
own spread under a 0.1 mm nudge (studies/engines.py).

nice python scripts/compare_engines.py [--seeds 5] [--workers 2] [--backend process|ray]
    [--worlds a,b] [--out runs/engines.csv]
"""

from __future__ import annotations

import os
import sys

# Before anything slow: Ctrl-C / SIGTERM exit 130 with one line, also while modules import.
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from scripts._support import count, exit_on_interrupt, output_file, run, script_parser

exit_on_interrupt(__name__)

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
from lfbullet.cli import run_study  # noqa: E402
from lfbullet.studies import engine_fidelity as engines  # noqa: E402
from lfbullet.system.parallel import add_parallel_arguments  # noqa: E402

QUICK_DURATION_S = 2.0


def main(argv: list[str] | None = None) -> int:
    ap = script_parser(description=__doc__.split("\n\n")[0])
    ap.add_argument(
        "--out", type=output_file, default=Path("runs/engines.csv"), help="CSV written here"
    )
    ap.add_argument("--seeds", type=count(), default=1, help="seeds 0 … N-1 per world (default 1)")
    ap.add_argument("--worlds", help="comma-separated subset of the worlds (default: all)")
    quick = f"smoke run: static_simple, one seed, every run {QUICK_DURATION_S:g} s long"
    ap.add_argument("--quick", action="store_true", help=quick)
    add_parallel_arguments(ap)
    args = ap.parse_args(argv)
    if args.seeds < 1:
        ap.error("--seeds must be at least 1")
    worlds = tuple(args.worlds.split(",")) if args.worlds else engines.WORLDS
    unknown = [w for w in worlds if w not in engines.WORLDS]
    if unknown:
        known = ", ".join(engines.WORLDS)
        ap.error(f"--worlds: unknown {', '.join(unknown)} (the study's worlds: {known})")
    seeds, duration = args.seeds, None
    if args.quick:
        seeds, worlds, duration = 1, ("static_simple",), QUICK_DURATION_S
    return run_study(
        lambda: engines.run(
            ROOT / "worlds", args.out, args.backend, args.workers, seeds, worlds, duration
        )  # fmt: skip
    )


if __name__ == "__main__":
    run(main)
