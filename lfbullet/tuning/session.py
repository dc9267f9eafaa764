"""One tuning run on disk: its output directory, its start or resume, and its closing summary.

Used by ``scripts/tune.py`` (the command line), which prints what these return. The output
directory (default ``runs/tune/<name>``) holds copies of the tuning and world files,
``checkpoint.json`` after every iteration, ``failures.txt`` (simulations that raised, with their
parameters), and at the end ``tuned.yaml`` (load it with ``params_file:``), ``convergence.csv``
and ``convergence.png``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from lfbullet.tuning.report import write_convergence, write_tuned_files
from lfbullet.tuning.run import CHECKPOINT, TuningOutcome, total_rounds
from lfbullet.tuning.spec import Tuning, load_tuning, smoke_tuning
from lfbullet.world import WorldError

TUNING_COPY, WORLD_COPY = "tuning.yaml", "world.yaml"


def open_run(
    tuning_file: str | None, resume: Path | None, out: Path | None, quick: bool = False
) -> tuple[Tuning, Path]:
    """The tuning and its output directory: a new run (copies written) or the one in ``resume``.

    Raises :class:`WorldError` (one line) for a bad or missing file, a directory that already
    holds a run, or a tuning file that differs from the run being resumed.
    """
    if resume is not None:
        saved = resume / TUNING_COPY
        if not (resume / CHECKPOINT).is_file() or not saved.is_file():
            raise WorldError("", f"{resume} holds no tuning run to resume ({CHECKPOINT})")
        if tuning_file and Path(tuning_file).read_text(encoding="utf-8") != saved.read_text(
            encoding="utf-8"
        ):
            raise WorldError(
                "",
                f"differs from the copy in {resume}: resume without it, or start anew",
                tuning_file,
            )
        world_text = (resume / WORLD_COPY).read_text(encoding="utf-8")
        return load_tuning(saved, world_text, str(resume / WORLD_COPY)), resume
    if not tuning_file:
        raise WorldError("", "name a tuning file (or --resume DIR)")
    tuning = load_tuning(tuning_file)
    if quick:
        tuning = smoke_tuning(tuning)
    out = out or Path("runs") / "tune" / tuning.spec.name
    if (out / CHECKPOINT).exists():
        raise WorldError(
            "", f"{out} already holds a tuning run: --resume {out}, or choose another --out"
        )
    out.mkdir(parents=True, exist_ok=True)
    (out / TUNING_COPY).write_text(Path(tuning_file).read_text(encoding="utf-8"), encoding="utf-8")
    (out / WORLD_COPY).write_text(tuning.world_text, encoding="utf-8")
    return tuning, out


@dataclass(frozen=True)
class RunSummary:
    """What a finished tuning wrote, and the line that says how it went."""

    line: str
    written: list[Path]


def interrupted_line(tuning: Tuning, out: Path, outcome: TuningOutcome) -> str:
    """How far an interrupted run got and how to continue it."""
    return (
        f"interrupted after iteration {outcome.state.round - 1} of {total_rounds(tuning) - 1}; "
        f"resume with: scripts/tune.py --resume {out}"
    )


def finish_run(tuning: Tuning, out: Path, outcome: TuningOutcome) -> RunSummary:
    """Write the tuned file(s) and the convergence plot of a finished run."""
    spec, state = tuning.spec, outcome.state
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
    written = write_tuned_files(tuning, out, outcome.vector, info) + write_convergence(
        tuning, out, state
    )
    line = (
        f"{spec.name}: best fitness {outcome.fitness:.4f} "
        f"(initial swarm's best {state.history[0]:.4f}) "
        f"after {state.evaluations} evaluations in {state.simulations} simulations"
        + (f", {state.failures} failed (see {out / 'failures.txt'})" if state.failures else "")
    )
    return RunSummary(line, written)
