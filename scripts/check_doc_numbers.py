#!/usr/bin/env python3
"""Re-run the numbers docs/ and BENCHMARKS.md state and fail when one drifts beyond its spread.

python scripts/check_doc_numbers.py [--cheap] [--only WORD ...]

Each claim (lfbullet/bench/claims.py) names the command that produced its number; this script
re-measures it (the tracking study's ten seeds take many minutes) and prints one line per claim:
ok or DRIFTED, the doc's value, the re-run's and the spread. Exit 0 when every claim holds, 1
when one drifted, 2 for bad arguments. The cheap claims also run in the test suite
(tests/unit/test_doc_numbers.py).
"""

from __future__ import annotations

import os
import sys

# Before anything slow: Ctrl-C / SIGTERM exit 130 with one line, also while modules import.
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from scripts._support import exit_on_interrupt, run, script_parser

exit_on_interrupt(__name__)


from lfbullet.bench.claims import CLAIMS, check  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    p = script_parser(description=__doc__.splitlines()[0])
    p.add_argument("--cheap", action="store_true", help="only the claims the test suite runs")
    p.add_argument("--only", nargs="+", default=(), help="claims whose name contains a word")
    args = p.parse_args(argv)
    claims = [
        c
        for c in CLAIMS
        if (c.cheap or not args.cheap) and (not args.only or any(w in c.name for w in args.only))
    ]
    if not claims:
        p.error("--only: no claim matches")
    drifted = 0
    for claim in claims:
        result = check(claim)
        drifted += not result.ok
        print(result.line(), flush=True)
    print(f"{len(claims) - drifted} passed, {drifted} failed")
    return 1 if drifted else 0


if __name__ == "__main__":
    run(main)
