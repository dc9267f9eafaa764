#!/usr/bin/env python3
"""e-puck swarm study: Fig. 4a/4b, Table I, Mataric vs Laplacian, acceptance (studies/swarm.py).

nice python scripts/study_swarm.py [--seeds 10] [--workers 2] [--backend process|ray]
                                   [--only fig4a fig4b table1 table1_code table1_speed
                                          table1_corridor compare crossings unseen acceptance]
                                   [--worlds W ...] [--out DIR]
                                   [--quick]
"""

from __future__ import annotations

import os
import sys

# Before anything slow: Ctrl-C / SIGTERM exit 130 with one line, also while modules import.
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from scripts._support import count, exit_on_interrupt, output_dir, run, script_parser, seconds

exit_on_interrupt(__name__)

from pathlib import Path

from lfbullet.studies import swarm  # noqa: E402
from lfbullet.system.parallel import add_parallel_arguments  # noqa: E402

EXPERIMENTS = (
    "fig4a",
    "fig4b",
    "table1",
    "table1_code",
    "table1_speed",
    "table1_corridor",
    "compare",
    "crossings",
    "unseen",
    "acceptance",
)
QUICK_DURATION_S = 2.0


def main(argv: list[str] | None = None) -> int:
    p = script_parser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", type=count(), default=10, help="seeds per variant (default 10)")
    add_parallel_arguments(p, workers=2)
    p.add_argument("--only", nargs="+", choices=EXPERIMENTS, default=(), help="experiments to run")
    p.add_argument(
        "--acceptance-seeds",
        type=count(),
        help="seeds of the worlds no figure uses (default --seeds)",
    )
    p.add_argument(
        "--worlds",
        nargs="+",
        default=(),
        help="acceptance and comparison of these bundled worlds only",
    )
    p.add_argument(
        "--duration", type=seconds(), help="run the figure and table runs exactly this long (s)"
    )
    p.add_argument("--out", type=output_dir, default=Path("runs/study_swarm"))
    quick = f"smoke run: one seed, every run {QUICK_DURATION_S:g} s long"
    p.add_argument("--quick", action="store_true", help=quick)
    a = p.parse_args(argv)
    if a.seeds < 1 or (a.acceptance_seeds is not None and a.acceptance_seeds < 1):
        p.error("--seeds and --acceptance-seeds must be at least 1")
    own_duration = None
    if a.quick:
        a.seeds, a.acceptance_seeds = 1, 1
        a.duration = own_duration = QUICK_DURATION_S
    try:
        swarm.experiments(1, worlds=tuple(a.worlds))
    except ValueError as error:
        p.error(f"--{error}")
    summary = swarm.run(
        a.out,
        a.seeds,
        a.backend,
        a.workers,
        only=tuple(a.only),
        duration_s=a.duration,
        acceptance_seeds=a.acceptance_seeds,
        own_duration_s=own_duration,
        worlds=tuple(a.worlds),
    )
    print(summary)
    return 0


if __name__ == "__main__":
    run(main)
