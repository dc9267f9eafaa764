#!/usr/bin/env python3
"""Tutuko et al. 2019 OPSO/GPSO/DPSO comparison, under runs/study_planners/ (slow: minutes).

nice python scripts/study_planners.py [--seeds 10] [--workers 2] [--backend process|ray]
    [--sweep-seeds 3]
    [--probe-seeds 2] [--no-panels] [--worlds a,b] [--costs geodesic,paper,global,global_sensed]
    [--planners opso,dpso] [--out DIR]
"""

from __future__ import annotations

import os
import sys

# Before anything slow: Ctrl-C / SIGTERM exit 130 with one line, also while modules import.
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from scripts._support import count, exit_on_interrupt, output_dir, run, script_parser

exit_on_interrupt(__name__)

from pathlib import Path

from lfbullet.cli import run_study  # noqa: E402
from lfbullet.studies import planner_setup, planner_tables, planners  # noqa: E402
from lfbullet.studies.planner_setup import PLANNERS  # noqa: E402
from lfbullet.system.parallel import add_parallel_arguments  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    p = script_parser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", type=count(), default=10)
    p.add_argument("--sweep-seeds", type=count(least=0), default=3)
    add_parallel_arguments(p, workers=2)
    p.add_argument(
        "--probe-seeds", type=count(least=0), default=2, help="runs probed for convergence"
    )
    p.add_argument("--no-panels", action="store_true", help="skip the top-down panels")
    p.add_argument("--worlds", help="comma-separated subset of the study's worlds")
    p.add_argument(
        "--costs",
        help="comma-separated cost modes (default geodesic,paper,global; global_sensed: cost"
        " global on the sensed obstacle memory)",
    )
    p.add_argument("--planners", help="comma-separated subset of opso,gpso,gpso_inertia,dpso")
    p.add_argument("--out", type=output_dir, default=Path("runs/study_planners"))
    p.add_argument(
        "--quick", action="store_true", help="smoke run: static_simple, one seed, no sweep/panels"
    )
    a = p.parse_args(argv)
    worlds = tuple(a.worlds.split(",")) if a.worlds else planner_setup.WORLDS
    unknown = [w for w in worlds if w not in planner_setup.WORLDS]
    if unknown:
        known = ", ".join(planner_setup.WORLDS)
        p.error(f"--worlds: unknown {', '.join(unknown)} (the study's worlds: {known})")
    costs = tuple(a.costs.split(",")) if a.costs else planners.COSTS
    bad = [c for c in costs if c not in planner_tables.MODES]
    if bad:
        p.error(f"--costs: unknown {', '.join(bad)} (one of {', '.join(planner_tables.MODES)})")
    chosen = tuple(a.planners.split(",")) if a.planners else PLANNERS
    if set(chosen) - set(PLANNERS):
        p.error(f"--planners: unknown {', '.join(sorted(set(chosen) - set(PLANNERS)))}")
    if a.quick:
        # Under 20 s of CPU: one cost mode, no memory trace, no convergence probes.
        a.seeds, a.sweep_seeds, a.probe_seeds, a.no_panels = 1, 0, 0, True
        worlds, costs = ("static_simple",), ("paper",)
    return run_study(
        lambda: planners.main(
            a.out,
            seeds=a.seeds,
            workers=a.workers,
            sweep_seeds=a.sweep_seeds,
            probe_seeds=a.probe_seeds,
            with_panels=not a.no_panels,
            backend=a.backend,
            worlds=worlds,
            costs=costs,
            planners=chosen,
            trace_memory=not a.quick,
        )
    )


if __name__ == "__main__":
    run(main)
