"""Li & Chen 2005 polynomial path planning study (seed 002); see lfbullet/studies/li_chen.py."""

from __future__ import annotations

import argparse

from lfbullet.studies import li_chen


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--iterations", type=int, default=1200)
    ap.add_argument("--out", default="runs/li_chen")
    args = ap.parse_args()
    li_chen.run(args.seed, args.iterations, args.out)


if __name__ == "__main__":
    main()
