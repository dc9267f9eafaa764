"""Follower safety study: contacts by what was touched, formation error (runs/study_followers/).

nice python scripts/study_followers.py [--seeds 10] [--worlds moving_1,moving_2]
    [--planners dpso,opso,gpso_inertia] [--costs geodesic,paper] [--baseline OLD/runs.csv]
    [--backend process|ray] [--workers 2] [--out DIR] [--quick]
"""

from __future__ import annotations

import os
import sys

# Before anything slow: Ctrl-C / SIGTERM exit 130 with one line, also while modules import.
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from scripts._support import count, exit_on_interrupt, output_dir, run, script_parser

exit_on_interrupt(__name__)

import argparse
from pathlib import Path

from lfbullet.studies import followers  # noqa: E402
from lfbullet.studies.planner_setup import COSTS, PLANNERS  # noqa: E402
from lfbullet.system.parallel import add_parallel_arguments  # noqa: E402


def _names(text: str, choices: tuple[str, ...], what: str) -> tuple[str, ...]:
    names = tuple(n.strip() for n in text.split(",") if n.strip())
    unknown = [n for n in names if n not in (*choices, followers.OWN)]
    if unknown or not names:
        raise argparse.ArgumentTypeError(
            f"unknown {what} {', '.join(unknown) or text!r}; choose from {', '.join(choices)}"
        )
    return names


def parse(argv: list[str] | None = None) -> argparse.Namespace:
    p = script_parser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", type=count(), default=10)
    p.add_argument(
        "--worlds",
        help="comma-separated bundled worlds (default: every one with a formation follower)",
    )
    p.add_argument(
        "--planners",
        default=followers.OWN,
        help=f"leader planners: {', '.join(PLANNERS)} or {followers.OWN} (the world's; default)",
    )
    p.add_argument(
        "--costs", default=followers.OWN, help=f"cost modes: {', '.join(COSTS)} or {followers.OWN}"
    )
    p.add_argument("--baseline", type=Path, help="an earlier run's runs.csv to compare against")
    p.add_argument("--out", type=output_dir, default=Path("runs/study_followers"))
    p.add_argument("--quick", action="store_true", help="smoke run: moving_1, one seed")
    add_parallel_arguments(p, workers=2)
    a = p.parse_args(argv)
    try:
        a.planners = _names(a.planners, PLANNERS, "planner")
        a.costs = _names(a.costs, COSTS, "cost mode")
    except argparse.ArgumentTypeError as exc:
        p.error(str(exc))
    if a.seeds < 1:
        p.error("--seeds must be at least 1")
    if a.baseline is not None and not a.baseline.is_file():
        p.error(f"--baseline {a.baseline}: no such file")
    return a


def main(argv: list[str] | None = None) -> int:
    a = parse(argv)
    worlds = followers.follower_worlds()
    if a.quick:
        a.seeds, names = 1, ["moving_1"]
    else:
        names = a.worlds.split(",") if a.worlds else list(worlds)
    unknown = [n for n in names if n not in worlds]
    if unknown:
        print(
            f"--worlds: {', '.join(unknown)} has no formation follower; choose from "
            f"{', '.join(worlds)}",
            file=sys.stderr,
        )
        return 2
    summary = followers.main(
        a.out,
        {n: worlds[n] for n in names},
        a.seeds,
        a.planners,
        a.costs,
        a.backend,
        a.workers,
        a.baseline,
    )
    print(summary)
    return 0


if __name__ == "__main__":
    run(main)
