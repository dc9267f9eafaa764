"""Tune a stack's parameters with (noise-resistant) PSO: see lfbullet.tuner.cli.

nice python scripts/tune.py worlds/tuning/avoidance.yaml [--backend process|ray] [--workers N]
    [--resume DIR] [--out DIR]
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from lfbullet.tuner.cli import main  # noqa: E402

if __name__ == "__main__":
    raise SystemExit(main())
