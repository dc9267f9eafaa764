#!/usr/bin/env python3
"""Li & Chen 2005 tracking study: kinematic vs PD torque vs adaptive NN (studies/tracking.py).

nice python scripts/study_tracking.py [--seeds 10] [--workers 2] [--backend process|ray] [--out DIR]
"""

from __future__ import annotations

import os
import sys

# Before anything slow: Ctrl-C / SIGTERM exit 130 with one line, also while modules import.
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from scripts._support import count, exit_on_interrupt, output_dir, run, script_parser

exit_on_interrupt(__name__)

from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
from lfbullet.cli import run_study  # noqa: E402
from lfbullet.studies import tracking  # noqa: E402
from lfbullet.system.parallel import add_parallel_arguments  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    ap = script_parser(description=__doc__.splitlines()[0])
    ap.add_argument("world", nargs="?", default=str(REPO / "worlds" / "li_chen_2005_torque.yaml"))
    ap.add_argument("--seeds", type=count(), default=10, help="seeds per controller and condition")
    ap.add_argument(
        "--out", type=output_dir, default="runs/study_tracking", help="output directory"
    )
    ap.add_argument("--controllers", nargs="+", choices=tuple(tracking.CONTROLLERS),
                    default=tuple(tracking.CONTROLLERS))  # fmt: skip
    ap.add_argument("--conditions", nargs="+", choices=tracking.CONDITIONS,
                    default=tracking.CONDITIONS)  # fmt: skip
    quick = "smoke run: one seed, nominal and payload+disturbance, a 100-iteration plan"
    ap.add_argument("--quick", action="store_true", help=quick)
    add_parallel_arguments(ap, workers=2)
    a = ap.parse_args(argv)
    seeds, conditions, iterations = a.seeds, tuple(a.conditions), None
    if a.quick:
        seeds, conditions, iterations = 1, ("nominal", "payload+disturbance"), 100
    controllers = tuple(a.controllers)
    return run_study(lambda: tracking.run(a.world, seeds, a.out, a.backend, a.workers,
                                          controllers, conditions, iterations))  # fmt: skip


if __name__ == "__main__":
    run(main)
