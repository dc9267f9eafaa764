"""Throughput of lfbullet.envs.vector_env: env steps per CPU second (and per wall second) of
random actions over ``--copies`` copies of a one-robot world, with the machine's load average.

    nice python scripts/bench_vector_env.py --world rl_goal --copies 64 --steps 500
"""

from __future__ import annotations

import os
import sys

# Before anything slow: Ctrl-C / SIGTERM exit 130 with one line, also while modules import.
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from scripts._support import count, exit_on_interrupt, run, script_parser

exit_on_interrupt(__name__)

import time


def main(argv: list[str] | None = None) -> int:
    parser = script_parser(description=__doc__.splitlines()[0])
    parser.add_argument("--world", default="rl_goal", help="world file or bundled world name")
    parser.add_argument("--copies", type=count(), default=64, help="copies stepped in one batch")
    parser.add_argument("--steps", type=count(), default=500, help="vector steps to time")
    args = parser.parse_args(argv)
    import numpy as np

    import lfbullet.envs

    env = lfbullet.envs.vector_env(args.world, args.copies)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1.0, 1.0, (args.steps, args.copies, 2))
    episodes = 0
    wall, cpu = time.perf_counter(), time.process_time()
    for a in actions:
        _, _, terminated, truncated, _ = env.step(a)
        episodes += int(terminated.sum() + truncated.sum())
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    env.close()
    n = args.steps * args.copies
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    print(f"{args.world} x {args.copies}: {n} env steps ({episodes} episodes ended)")
    print(f"{n / cpu:.0f} env steps per CPU second, {n / wall:.0f} per wall second")
    print(f"load average (1, 5, 15 min): {load} on {os.cpu_count()} cores")
    return 0


if __name__ == "__main__":
    run(main)
