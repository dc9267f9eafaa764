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
from scripts._support import exit_on_interrupt, output_dir, run, say, script_parser

exit_on_interrupt(__name__)

import argparse
import signal
from pathlib import Path
from types import FrameType

from lfbullet.system.parallel import add_parallel_arguments, resolve_workers
from lfbullet.system.ray_cluster import RayClusterError
from lfbullet.system.run_lock import RunDirBusy
from lfbullet.tuning.run import TuningFailed, run_tuning
from lfbullet.tuning.session import finish_run, interrupted_line, open_run
from lfbullet.tuning.spec import tuning_estimate
from lfbullet.world import WorldError


class _StopFlag:
    """First Ctrl-C (or SIGTERM): finish the iteration, then stop; second: abort at once (the
    checkpoint of the last finished iteration is kept either way)."""

    def __init__(self) -> None:
        self.requested = False

    def __call__(self, signum: int, frame: FrameType | None) -> None:
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True
        print(
            "\nstopping after this iteration (Ctrl-C again to abort)", file=sys.stderr, flush=True
        )


def _parser() -> argparse.ArgumentParser:
    p = script_parser(
        prog="tune.py", description="Tune a stack's parameters with (noise-resistant) PSO"
    )
    p.add_argument("tuning", nargs="?", help="tuning YAML file (e.g. worlds/tuning/avoidance.yaml)")
    p.add_argument("--resume", type=Path, help="continue the run saved in this directory")
    p.add_argument("--out", type=output_dir, help="output directory (default runs/tune/<name>)")
    p.add_argument(
        "--quick", action="store_true", help="smoke run: 4 particles, 1 iteration, a 3 s world"
    )
    add_parallel_arguments(p)
    return p


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        tuning, out, lock = open_run(args.tuning, args.resume, args.out, args.quick)
    except (WorldError, RunDirBusy, OSError) as exc:
        say(" ".join(str(exc).split()))
        return 2
    try:  # the lock is held to the end: a second tune.py into this --out is refused
        return _tune(args, tuning, out)
    finally:
        lock.__exit__(None, None, None)


def _tune(args, tuning, out: Path) -> int:  # noqa: ANN001
    simulations, core_s = tuning_estimate(tuning)
    workers = resolve_workers(args.workers) if args.backend == "process" else args.workers or 1
    print(
        f"{tuning.spec.name}: about {simulations} simulations, {core_s / 3600:.2g} h of one core "
        f"(estimate; {args.backend}, {workers} worker(s)) into {out}",
        file=sys.stderr,
        flush=True,
    )
    flag = _StopFlag()
    previous = {s: signal.signal(s, flag) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        outcome = run_tuning(
            tuning,
            out,
            args.backend,
            args.workers,
            resume=args.resume is not None,
            stop=lambda: flag.requested,
        )
    except (WorldError, RayClusterError) as exc:  # a bad checkpoint, no free random spawn, ...
        say(" ".join(str(exc).split()))
        return 2
    except TuningFailed as exc:
        say(f"{tuning.spec.name}: {exc}")
        return 1
    except KeyboardInterrupt:  # a second Ctrl-C / SIGTERM: the last checkpoint is kept
        say(f"aborted; resume with: scripts/tune.py --resume {out}")
        return 130
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)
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
