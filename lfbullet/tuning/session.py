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

from lfbullet.results.document import atomic_write
from lfbullet.system.files import UnreadableFile, read_limited_text
from lfbullet.system.run_lock import RunDirLock
from lfbullet.tuning.checkpoint import CHECKPOINT, total_rounds
from lfbullet.tuning.report import write_convergence, write_tuned_files
from lfbullet.tuning.run import TuningOutcome
from lfbullet.tuning.spec import Tuning, load_tuning, smoke_tuning
from lfbullet.world import WorldError
from lfbullet.world.safe_yaml import MAX_FILE_BYTES

TUNING_COPY, WORLD_COPY = "tuning.yaml", "world.yaml"


def open_run(
    tuning_file: str | None, resume: Path | None, out: Path | None, quick: bool = False
) -> tuple[Tuning, Path, RunDirLock]:
    """The tuning, its output directory — a new run (copies written) or the one in ``resume`` —
    and the directory's lock, held (close it when the run ends): two tune.py runs never share
    a directory, and neither does a tuning with a world's run (:class:`RunDirLock` kinds).

    Raises :class:`WorldError` (one line) for a bad or missing file (every file read is a
    regular file within the size limit), a directory that already holds a run, or a tuning
    file that differs from the run being resumed; :class:`RunDirBusy` for a directory in use
    or written by a world's run.
    """
    if resume is not None:
        lock = _lock(resume)
        try:
            return _resume(tuning_file, resume) + (lock,)
        except BaseException:
            lock.__exit__(None, None, None)
            raise
    if not tuning_file:
        raise WorldError("", "name a tuning file (or --resume DIR)")
    tuning = load_tuning(tuning_file)
    if quick:
        tuning = smoke_tuning(tuning)
    # A smoke run has its own default folder, so the full run after it is not refused.
    out = out or Path("runs") / "tune" / (tuning.spec.name + ("-quick" if quick else ""))
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise WorldError("", f"--out: cannot create {out}: {exc.strerror or exc}") from None
    lock = _lock(out)
    try:
        if (out / CHECKPOINT).exists():
            raise WorldError(
                "", f"{out} already holds a tuning run: --resume {out}, or choose another --out"
            )
        atomic_write(out / TUNING_COPY, _read(Path(tuning_file), tuning_file))
        atomic_write(out / WORLD_COPY, tuning.world_text)
    except BaseException:
        lock.__exit__(None, None, None)
        raise
    return tuning, out, lock


def _lock(directory: Path) -> RunDirLock:
    if not directory.is_dir():
        raise WorldError("", f"{directory} is not a directory holding a tuning run")
    return RunDirLock(directory, kind="tuning").__enter__()


def _read(path: Path, source: str) -> str:
    """A file the run reads: a regular file within the size limit, or a one-line WorldError."""
    try:
        return read_limited_text(path, MAX_FILE_BYTES)
    except UnreadableFile as exc:
        raise WorldError("", str(exc), source) from None


def _resume(tuning_file: str | None, resume: Path) -> tuple[Tuning, Path]:
    saved = resume / TUNING_COPY
    if not (resume / CHECKPOINT).is_file() or not saved.is_file():
        raise WorldError("", f"{resume} holds no tuning run to resume ({CHECKPOINT})")
    if tuning_file and _read(Path(tuning_file), tuning_file) != _read(saved, str(saved)):
        raise WorldError(
            "",
            f"differs from the copy in {resume}: resume without it, or start anew",
            tuning_file,
        )
    world_text = _read(resume / WORLD_COPY, str(resume / WORLD_COPY))
    return load_tuning(saved, world_text, str(resume / WORLD_COPY)), resume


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
