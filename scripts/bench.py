#!/usr/bin/env python3
"""Run lfbullet's benchmarks and print markdown tables: ``scripts/bench.py [--quick] [SUITE ...]``.

Each suite measures itself against its baseline in the same run; paste the output into
BENCHMARKS.md together with the machine it ran on.
"""

import os
import sys

# Before anything slow: Ctrl-C / SIGTERM exit 130 with one line, also while modules import.
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from scripts._support import exit_on_interrupt, run, script_parser

exit_on_interrupt(__name__)

import importlib
import platform

from lfbullet.bench import SUITES  # noqa: E402


def main() -> int:
    parser = script_parser(description=__doc__)
    parser.add_argument("suites", nargs="*", help=f"any of {', '.join(SUITES)} (default: all)")
    parser.add_argument("--quick", action="store_true", help="fewer seeds and shorter runs")
    args = parser.parse_args()
    unknown = sorted(set(args.suites) - set(SUITES))
    if unknown:
        parser.error(f"unknown suite {', '.join(unknown)}; choose from {', '.join(SUITES)}")
    print(
        f"Machine: {platform.machine()}, {platform.processor() or 'cpu'}, "
        f"Python {platform.python_version()}, {platform.system()} {platform.release()}\n"
    )
    for name in args.suites or SUITES:
        module = importlib.import_module(f"lfbullet.bench.{name}")
        try:
            print(module.run(args.quick), flush=True)
        except ModuleNotFoundError as missing:  # its baseline is an optional peer
            extra = "the bench or test extra"
            print(f"## {name}: skipped, its baseline needs {missing.name} ({extra})", flush=True)
    return 0


if __name__ == "__main__":
    run(main)
