"""Li & Chen 2005 polynomial path planning study; see lfbullet/studies/li_chen.py."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from lfbullet.studies import li_chen  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--iterations", type=int, default=1200)
    ap.add_argument("--out", default="runs/li_chen")
    ap.add_argument(
        "--crosspoints",
        choices=("foot", "particle"),
        default="foot",
        help="cross points solved as perpendicular feet (default) or searched (paper's layout)",
    )
    ap.add_argument("--quick", action="store_true", help="smoke run: 50 iterations")
    args = ap.parse_args(argv)
    iterations = 50 if args.quick else args.iterations
    print(li_chen.run(args.seed, iterations, args.out, args.crosspoints))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
