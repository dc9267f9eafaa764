"""``scripts/tune.py TUNING.yaml [--backend process|ray] [--workers N] [--resume DIR] [--out DIR]``.

Writes only under the output directory (default ``runs/tune/<name>``): copies of the tuning and
world files, ``checkpoint.json`` after every iteration, ``failures.txt`` (simulations that
raised, with their parameters), and at the end ``tuned.yaml`` (load it with ``params_file:``),
``convergence.csv`` and ``convergence.png``. Ctrl-C stops after the current iteration (a
second one aborts); ``--resume DIR`` continues to the result the uninterrupted run gives. A
bad tuning file is a one-line error and exit code 2; an interrupted run exits with 130.
"""

from __future__ import annotations

import argparse
import signal
import sys
from pathlib import Path
from types import FrameType

from lfbullet.parallel import add_parallel_arguments
from lfbullet.tuner.report import write_convergence, write_tuned_files
from lfbullet.tuner.run import CHECKPOINT, run_tuning, total_rounds
from lfbullet.tuner.spec import Tuning, load_tuning, smoke_tuning
from lfbullet.world import WorldError

TUNING_COPY, WORLD_COPY = "tuning.yaml", "world.yaml"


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
    p = argparse.ArgumentParser(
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


def _load(args: argparse.Namespace) -> tuple[Tuning, Path]:
    if args.resume is not None:
        saved = args.resume / TUNING_COPY
        if not (args.resume / CHECKPOINT).is_file() or not saved.is_file():
            raise WorldError("", f"{args.resume} holds no tuning run to resume ({CHECKPOINT})")
        if args.tuning and Path(args.tuning).read_text(encoding="utf-8") != saved.read_text(
            encoding="utf-8"
        ):
            raise WorldError(
                "",
                f"differs from the copy in {args.resume}: resume without it, or start anew",
                args.tuning,
            )
        world_text = (args.resume / WORLD_COPY).read_text(encoding="utf-8")
        return load_tuning(saved, world_text, str(args.resume / WORLD_COPY)), args.resume
    if not args.tuning:
        raise WorldError("", "name a tuning file (or --resume DIR)")
    tuning = load_tuning(args.tuning)
    if args.quick:
        tuning = smoke_tuning(tuning)
    out = args.out or Path("runs") / "tune" / tuning.spec.name
    if (out / CHECKPOINT).exists():
        raise WorldError(
            "", f"{out} already holds a tuning run: --resume {out}, or choose another --out"
        )
    out.mkdir(parents=True, exist_ok=True)
    (out / TUNING_COPY).write_text(Path(args.tuning).read_text(encoding="utf-8"), encoding="utf-8")
    (out / WORLD_COPY).write_text(tuning.world_text, encoding="utf-8")
    return tuning, out


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        tuning, out = _load(args)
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
    state = outcome.state
    if not outcome.finished:
        print(
            f"interrupted after iteration {state.round - 1} of {total_rounds(tuning) - 1}; "
            f"resume with: scripts/tune.py --resume {out}",
            file=sys.stderr,
        )
        return 130
    spec = tuning.spec
    info = {
        "tuning_file": tuning.source,
        "fitness": spec.fitness,
        "strategy": spec.strategy,
        "particles": spec.particles,
        "iterations": total_rounds(tuning) - 1,
        "noise_resistant": spec.noise_resistant,
        "seed": spec.seed,
        "fitness_initial_best": state.history[0],
        "fitness_final": outcome.fitness,
        "final_runs": spec.final_runs,
        "evaluations": state.evaluations,
        "simulations": state.simulations,
        "failed_simulations": state.failures,
    }
    paths = write_tuned_files(tuning, out, outcome.vector, info) + write_convergence(
        tuning, out, state
    )
    print(
        f"{spec.name}: best fitness {outcome.fitness:.4f} "
        f"(initial swarm's best {state.history[0]:.4f}) "
        f"after {state.evaluations} evaluations in {state.simulations} simulations"
        + (f", {state.failures} failed (see {out / 'failures.txt'})" if state.failures else "")
    )
    for path in paths:
        print(f"  wrote {path}")
    return 0
