#!/usr/bin/env python3
"""The picture at the top of README.md: a leader-follower team and a swarm, top-down.

python scripts/readme_picture.py [--out docs/readme.png]

Runs worlds/static_simple.yaml (a leader plans a route past an obstacle, a follower keeps its
slot) and worlds/swarm_obstacles.yaml (a Laplacian formation of five through a corridor), each
at its own seed to its stop condition, and writes their top-down pictures side by side.
"""

from __future__ import annotations

import os
import sys

# Before anything slow: Ctrl-C / SIGTERM exit 130 with one line, also while modules import.
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from scripts._support import exit_on_interrupt, output_file, run, script_parser

exit_on_interrupt(__name__)

from pathlib import Path

from lfbullet import Simulation, load_world  # noqa: E402
from lfbullet.render.panels import side_by_side  # noqa: E402
from lfbullet.render.topdown import topdown  # noqa: E402
from lfbullet.render.video import save_png  # noqa: E402

WORLDS = (
    ("static_simple", "leader + follower: static_simple"),
    ("swarm_obstacles", "swarm of five: swarm_obstacles"),
)


def main(argv: list[str] | None = None) -> int:
    p = script_parser(description=__doc__.splitlines()[0])
    p.add_argument(
        "--out", type=output_file, default=Path("docs/readme.png"), help="PNG written here"
    )
    p.add_argument("--width", type=int, default=560, help="each picture's long side, px")
    args = p.parse_args(argv)
    images, captions = [], []
    for name, caption in WORLDS:
        world = load_world(name)
        with Simulation(world) as sim:
            result = sim.run()
        images.append(topdown(world, result.trajectory, long_side_px=args.width))
        captions.append(caption)
    path = save_png(args.out, side_by_side(images, captions))
    print(f"wrote {path} ({path.stat().st_size // 1024} kB)")
    return 0


if __name__ == "__main__":
    run(main)
