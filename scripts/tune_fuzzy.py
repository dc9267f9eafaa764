"""Fuzzy-DPSO tuning sweep (Tutuko et al. 2019 Fig. 8, Table II): tuned files, convergence
CSV / PNG and tuned input MFs under --out (lfbullet.studies.fuzzy runs the sweep).
"""

from __future__ import annotations

import os
import sys

# Before anything slow: Ctrl-C / SIGTERM exit 130 with one line, also while modules import.
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from scripts._support import count, exit_on_interrupt, run, script_parser

exit_on_interrupt(__name__)

import time
from pathlib import Path

from lfbullet.studies.fuzzy import BUNDLED_TUNED, POPULATIONS, TARGETS, sweep  # noqa: E402
from lfbullet.studies.fuzzy_report import (  # noqa: E402
    table_ii,
    write_convergence,
    write_memberships,
)
from lfbullet.system.parallel import add_parallel_arguments  # noqa: E402


def tune_main(argv: list[str] | None = None) -> int:
    ap = script_parser(description="Fuzzy-DPSO tuning sweep (Tutuko et al. 2019 Fig. 8)")
    ap.add_argument("--targets", nargs="+", default=list(TARGETS), choices=list(TARGETS))
    ap.add_argument(
        "--kinds", nargs="+", default=["fuzzy", "proportional"], choices=["fuzzy", "proportional"]
    )
    ap.add_argument("--populations", nargs="+", type=count(least=2), default=list(POPULATIONS))
    ap.add_argument("--proportional-population", type=count(least=2), default=20)
    ap.add_argument(
        "--iterations",
        type=count(),
        default=None,
        help="DPSO moves (default: per target, ITERATIONS)",
    )
    ap.add_argument("--seed", type=count(least=0, most=2**63 - 1), default=0)
    add_parallel_arguments(ap)
    ap.add_argument(
        "--out", type=Path, default=Path("runs/study_fuzzy"), help="everything is written here"
    )
    ap.add_argument(
        "--quick",
        action="store_true",
        help="smoke run: leader, proportional, 2 particles, 1 iteration (checks the pipeline)",
    )
    ap.add_argument(
        "--update-bundled",
        action="store_true",
        help="also copy the tuned files into worlds/tuned/ (the ones the bundled worlds load)",
    )
    args = ap.parse_args(argv)
    if args.quick:
        args.targets, args.kinds, args.iterations = ["leader"], ["proportional"], 1
        args.populations, args.proportional_population = [2], 2
    start = time.perf_counter()
    tuned_dir = args.out / "tuned"
    entries = sweep(
        tuple(args.targets),
        tuple(args.kinds),
        tuple(args.populations),
        args.iterations,
        args.seed,
        tuned_dir,
        args.proportional_population,
        args.backend,
        args.workers,
        report=print,
    )
    if args.update_bundled:
        for path in sorted(tuned_dir.glob("*.yaml")):
            (BUNDLED_TUNED / path.name).write_text(path.read_text(encoding="utf-8"), "utf-8")
        print(f"copied {len(list(tuned_dir.glob('*.yaml')))} tuned files into {BUNDLED_TUNED}")
    paths = write_convergence(entries, args.out) + write_memberships(entries, args.out)
    text = table_ii(entries)
    (args.out / "table_ii.txt").write_text(text + "\n", encoding="utf-8")
    print(text)
    total = sum(e.result.simulations for e in entries)
    print(
        f"{total} simulations in {time.perf_counter() - start:.0f} s wall; wrote {len(paths)} PNGs"
        f" and convergence.csv under {args.out}"
    )
    return 0


if __name__ == "__main__":
    run(tune_main)
