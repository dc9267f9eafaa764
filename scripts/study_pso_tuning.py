#!/usr/bin/env python3
"""PSO tuning study (Fig. 5: hand-tuned vs PSO-tuned on held-back seeds; --noise: noise
resistance vs plain PSO at equal budgets): see lfbullet/studies/pso_tuning.py.

nice python scripts/study_pso_tuning.py [--seeds 10] [--noise] [--workers 2] [--out DIR]
"""

from __future__ import annotations

import os
import sys

# Before anything slow: Ctrl-C / SIGTERM exit 130 with one line, also while modules import.
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from scripts._support import count, exit_on_interrupt, output_dir, script_parser, seconds
from scripts._support import run as run_script

exit_on_interrupt(__name__)

import argparse
from pathlib import Path

from lfbullet.studies.pso_tuning import SETUPS, NoiseBudget, run  # noqa: E402
from lfbullet.system.parallel import add_parallel_arguments  # noqa: E402


def _parser() -> argparse.ArgumentParser:
    ap = script_parser(description="PSO tuning study: Fig. 5 and noise resistance")
    ap.add_argument(
        "--setups",
        nargs="*",
        default=["avoidance", "formation", "flocking"],
        choices=list(SETUPS),
        help="setups for Fig. 5 (none: skip it)",
    )
    ap.add_argument(
        "--seeds", type=count(least=2), default=10, help="held-back seeds per bar (>= 10)"
    )
    ap.add_argument("--iterations", type=count(), help="Fig. 5: override the files' iterations")
    ap.add_argument(
        "--particles", type=count(least=2), help="Fig. 5: override the files' swarm size"
    )
    ap.add_argument("--noise", action="store_true", help="run the noise-resistance study")
    ap.add_argument("--noise-setup", default="flocking", choices=list(SETUPS))
    ap.add_argument(
        "--tuning-seeds", type=count(least=2), default=8, help="noise study: tuning seeds"
    )
    ap.add_argument(
        "--noise-iterations",
        type=count(),
        default=8,
        help="noise study: noise-resistant iterations (plain PSO makes twice as many)",
    )
    ap.add_argument(
        "--noise-particles", type=count(least=2), default=6, help="noise study swarm size"
    )
    ap.add_argument(
        "--noise-spawn",
        choices=("random", "fixed"),
        default="random",
        help="noise study spawn mode (random: the noisy evaluations of the course project)",
    )
    ap.add_argument(
        "--noise-duration", type=seconds(), default=10.0, help="noise study world length [s]"
    )
    ap.add_argument("--out", type=output_dir, default=Path("runs/study_pso_tuning"))
    ap.add_argument("--quick", action="store_true", help="smoke run: tiny budgets, 3 s worlds")
    add_parallel_arguments(ap, workers=2)
    return ap


def main(argv: list[str] | None = None) -> int:
    ap = _parser()
    args = ap.parse_args(argv)
    for option, value, least in (
        ("--seeds", args.seeds, 2),
        ("--tuning-seeds", args.tuning_seeds, 2),
        ("--particles", args.particles, 2),
        ("--noise-particles", args.noise_particles, 2),
        ("--iterations", args.iterations, 1),
        ("--noise-iterations", args.noise_iterations, 1),
    ):
        if value is not None and value < least:
            ap.error(f"{option}: must be at least {least}, got {value}")
    if args.noise_duration <= 0:
        ap.error(f"--noise-duration: must be positive, got {args.noise_duration:g}")
    if args.quick:
        args.seeds, args.tuning_seeds = 3, 2
    budget = NoiseBudget(
        args.noise_setup,
        args.tuning_seeds,
        args.noise_iterations,
        args.noise_particles,
        args.noise_spawn,
        args.noise_duration,
    )
    summary = run(
        args.out,
        args.setups,
        args.seeds,
        args.particles,
        args.iterations,
        budget if args.noise else None,
        args.quick,
        args.backend,
        args.workers,
    )
    print(summary)
    return 0


if __name__ == "__main__":
    run_script(main)
