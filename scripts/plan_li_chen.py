"""Li & Chen 2005 polynomial path planning study; see lfbullet/studies/li_chen.py."""

from __future__ import annotations

import os
import sys

# Before anything slow: Ctrl-C / SIGTERM exit 130 with one line, also while modules import.
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from scripts._support import count, exit_on_interrupt, output_dir, run, script_parser

exit_on_interrupt(__name__)


from lfbullet.studies import li_chen  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    ap = script_parser(description=__doc__)
    ap.add_argument("--seed", type=count(least=0, most=2**63 - 1), default=0)
    ap.add_argument("--iterations", type=count(), default=1200)
    ap.add_argument("--out", type=output_dir, default="runs/li_chen")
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
    run(main)
