#!/usr/bin/env python3
"""e-puck swarm study: Fig. 4a/4b, Table I, Mataric vs Laplacian, acceptance (studies/swarm.py).

nice python scripts/study_swarm.py [--seeds 10] [--workers 2] [--backend process|ray]
                                   [--only fig4a fig4b table1 compare acceptance] [--out DIR]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from lfbullet.studies import swarm  # noqa: E402

EXPERIMENTS = ("fig4a", "fig4b", "table1", "compare", "acceptance")

if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", type=int, default=10, help="seeds per variant (default 10)")
    p.add_argument("--workers", type=int, default=2, help="worker processes (default 2)")
    p.add_argument("--backend", choices=("process", "ray", "serial"), default="process")
    p.add_argument("--only", nargs="+", choices=EXPERIMENTS, default=(), help="experiments to run")
    p.add_argument(
        "--acceptance-seeds", type=int, help="seeds of the worlds no figure uses (default --seeds)"
    )
    p.add_argument(
        "--duration", type=float, help="run the figure and table runs exactly this long (s)"
    )
    p.add_argument("--out", type=Path, default=Path("runs/study_swarm"))
    a = p.parse_args()
    if a.seeds < 1 or a.workers < 1:
        p.error("--seeds and --workers must be at least 1")
    swarm.run(a.out, a.seeds, a.backend, a.workers, only=tuple(a.only), duration_s=a.duration)
