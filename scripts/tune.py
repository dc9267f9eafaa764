"""Tune a stack's parameters with (noise-resistant) PSO (docs/tuning.md).

nice python scripts/tune.py TUNING.yaml [--backend process|ray] [--workers N] [--resume DIR]
    [--out DIR] [--quick]

Writes only under the output directory (default ``runs/tune/<name>``; see
lfbullet.tuning.session). Ctrl-C stops after the current iteration (a second one aborts);
``--resume DIR`` continues to the result the uninterrupted run gives. A bad tuning file is a
one-line error and exit code 2; an interrupted run exits with 130.
"""

from __future__ import annotations

import os
import sys

# Before anything slow: Ctrl-C / SIGTERM exit 130 with one line, also while modules import.
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from scripts._support import exit_on_interrupt, run, script_parser

exit_on_interrupt(__name__)

import argparse
import signal
from pathlib import Path
from types import FrameType

from lfbullet.system.parallel import add_parallel_arguments  # noqa: E402
from lfbullet.tuning.run import run_tuning  # noqa: E402
from lfbullet.tuning.session import finish_run, interrupted_line, open_run  # noqa: E402
from lfbullet.world import WorldError  # noqa: E402


class _StopFlag:
    """First Ctrl-C: finish the iteration, then stop; second: abort at once."""

    def __init__(self) -> None:
        self.requested = False

    def __call__(self, signum: int, frame: FrameType | None) -> None:
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True
        print("\nstopping after this iteration (Ctrl-C again to abort)", file=sys.stderr)


def _parser() -> argparse.ArgumentParser:
    p = script_parser(
        prog="tune.py", description="Tune a stack's parameters with (noise-resistant) PSO"
    )
    p.add_argument("tuning", nargs="?", help="tuning YAML file (e.g. worlds/tuning/avoidance.yaml)")
    p.add_argument("--resume", type=Path, help="continue the run saved in this directory")
    p.add_argument("--out", type=Path, help="output directory (default runs/tune/<name>)")
    p.add_argument(
        "--quick", action="store_true", help="smoke run: 4 particles, 1 iteration, a 3 s world"
    )
    add_parallel_arguments(p)
    return p


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        tuning, out = open_run(args.tuning, args.resume, args.out, args.quick)
    except (WorldError, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    flag = _StopFlag()
    previous = signal.signal(signal.SIGINT, flag)
    try:
        outcome = run_tuning(
            tuning,
            out,
            args.backend,
            args.workers,
            resume=args.resume is not None,
            stop=lambda: flag.requested,
        )
    except WorldError as exc:  # e.g. no free random spawn
        print(f"error: {exc}", file=sys.stderr)
        return 2
    finally:
        signal.signal(signal.SIGINT, previous)
    if not outcome.finished:
        print(interrupted_line(tuning, out, outcome), file=sys.stderr)
        return 130
    summary = finish_run(tuning, out, outcome)
    print(summary.line)
    for path in summary.written:
        print(f"  wrote {path}")
    return 0


if __name__ == "__main__":
    run(main)
