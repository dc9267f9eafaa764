"""PSO tuning of avoidance, formation and flocking (Fig. 5 of the EPFL DIS course report on
e-puck localization, flocking and formations; Pugh, Zhang & Martinoli 2005 for the PSO).

Two experiments, both scored on *held-back* seeds (at or above ``SEED_LIMIT``; tuning draws its
seeds below it), with every tuned robot running the same parameters:

- :func:`compare` (Fig. 5): for each setup, the fitness of the world's hand-tuned parameters
  and of the PSO-tuned ones over N held-back seeds, mean ± 95 % interval (Student t), as bars.
- :func:`noise` (``--noise``): noise-resistant vs plain PSO at equal budget over several
  tuning seeds (:mod:`lfbullet.studies.pso_noise`).

Every simulation goes through :func:`lfbullet.system.parallel.evaluate`; :func:`run` does both and
returns what scripts/study_pso_tuning.py prints.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np

from lfbullet.render.plots import Series, save_plot
from lfbullet.results.document import write_csv
from lfbullet.studies.pso_noise import hand_scores, noise_report, noise_study, write_noise_outputs
from lfbullet.studies.statistics import interval95
from lfbullet.studies.summary import StudySummary
from lfbullet.studies.tuning_scores import (
    adjusted_tuning,
    hand_vector,
    held_back_seeds,
    score,
)
from lfbullet.system.parallel import Backend
from lfbullet.tuning.checkpoint import CHECKPOINT
from lfbullet.tuning.report import write_convergence, write_tuned_files
from lfbullet.tuning.run import run_tuning
from lfbullet.tuning.spec import Tuning, load_tuning, short_world, smoke_tuning
from lfbullet.world import WorldSpec, load_world


@dataclass(frozen=True)
class Comparison:
    setup: str
    hand: np.ndarray
    tuned: np.ndarray
    """Per held-back seed: fitness with the hand-tuned and with the PSO-tuned parameters."""


def compare(
    setups: list[tuple[str, Tuning, np.ndarray, WorldSpec | None]],
    seeds: list[int],
    backend: Backend = "process",
    workers: int | None = None,
) -> list[Comparison]:
    """Hand-tuned vs tuned per setup: (name, tuning, tuned vector, evaluation world or None)."""
    out = []
    for name, tuning, vector, world in setups:
        common = dict(world=world, backend=backend, workers=workers)
        out.append(
            Comparison(
                name,
                score(
                    tuning,
                    hand_vector(tuning, world),
                    seeds,
                    progress=f"{name} hand-tuned",
                    **common,
                ),
                score(tuning, vector, seeds, progress=f"{name} PSO-tuned", **common),
            )
        )
    return out


def comparison_table(rows: list[Comparison]) -> str:
    """Mean ± 95 % interval of each, and of the paired difference (same seeds and spawns)."""
    lines = [
        f"{'setup':18s} {'hand-tuned':>18s} {'PSO-tuned':>18s} {'tuned − hand (paired)':>24s}"
        "  (mean ± 95 % interval over held-back seeds)"
    ]
    for row in rows:
        cells = [
            "{:.4f} ± {:.4f}".format(*interval95(v))
            for v in (row.hand, row.tuned, row.tuned - row.hand)
        ]
        lines.append(
            f"{row.setup:18s} {cells[0]:>18s} {cells[1]:>18s} {cells[2]:>24s}  n={row.hand.size}"
        )
    return "\n".join(lines)


FIG5_HEADING = "## Fig. 5: hand-tuned vs PSO-tuned on held-back seeds"


def comparison_markdown(rows: list[Comparison]) -> str:
    """The comparison as a markdown table (``fig5.md``; docs/tuning.md copies its cells and
    scripts/check_doc_numbers.py reads them back): mean ± 95 % interval of each parameter set
    and of the paired difference, and the seeds on which the tuned set scored higher."""
    lines = [
        FIG5_HEADING,
        "",
        "Mean ± 95 % Student-t interval over the held-back seeds; the difference is paired "
        "(same seeds and spawns).",
        "",
        "| setup | hand-tuned | PSO-tuned | tuned − hand, paired | seeds better |",
        "|---|---:|---:|---:|---:|",
    ]
    for row in rows:
        (hand, hh), (tuned, th), (diff, dh) = (
            interval95(v) for v in (row.hand, row.tuned, row.tuned - row.hand)
        )
        better = int(np.sum(row.tuned > row.hand))
        lines.append(
            f"| {row.setup} | {hand:.4f} ± {hh:.4f} | {tuned:.4f} ± {th:.4f} "
            f"| {diff:+.4f} ± {dh:.4f} | {better} of {row.hand.size} |"
        )
    return "\n".join(lines) + "\n"


def bar_chart(path: Path, rows: list[Comparison], title: str) -> Path:
    """Fig. 5: a filled bar per setup and parameter set, with its 95 % interval as a whisker."""
    series = []
    for k, (label, pick) in enumerate((("hand-tuned", "hand"), ("PSO-tuned", "tuned"))):
        intervals = [interval95(getattr(row, pick)) for row in rows]
        mean = np.array([m for m, _ in intervals])
        half = np.array([h for _, h in intervals])
        x = np.arange(len(rows)) + (k - 0.5) * 0.38
        series.append(
            Series(label, x, mean, kind="bars", bar_width=0.34, low=mean - half, high=mean + half)
        )
    return save_plot(
        path,
        series,
        title=title,
        xlabel="setup (bars: mean; whiskers: 95 % interval)",
        ylabel="fitness",
        xlim=(-0.6, len(rows) - 0.4),
        xticks=[(float(i), row.setup) for i, row in enumerate(rows)],
    )


def write_comparison(out: Path, rows: list[Comparison]) -> Path:
    path = out / "fig5.csv"
    body = []
    for row in rows:
        for k, (h, t) in enumerate(zip(row.hand, row.tuned, strict=True)):
            body.append([row.setup, k, round(float(h), 6), round(float(t), 6)])
    write_csv(path, ["setup", "held_back_seed_index", "hand_tuned", "pso_tuned"], body)
    return path


def write_comparison_markdown(out: Path, rows: list[Comparison]) -> Path:
    path = out / "fig5.md"
    path.write_text(comparison_markdown(rows), encoding="utf-8")
    return path


ROOT = Path(__file__).resolve().parents[2]
# name -> (tuning file, world Fig. 5 scores in: None = the tuning's own world), from the repo root
SETUPS: dict[str, tuple[str, str | None]] = {
    "avoidance": ("worlds/tuning/avoidance.yaml", None),
    "formation": ("worlds/tuning/formation.yaml", "worlds/swarm_obstacles.yaml"),
    "flocking": ("worlds/tuning/flocking.yaml", "worlds/swarm_flocking.yaml"),
    "flocking_avoidance": ("worlds/tuning/flocking_avoidance.yaml", None),
}
PAPER_FIG5 = (
    "Paper (Fig. 5, bars not given numerically): with the PSO weights 'the performance of the "
    "flocking and the formation with obstacle avoidance increased drastically'."
)


@dataclass(frozen=True)
class NoiseBudget:
    """The noise-resistance study's budget: which setup, how many tuning seeds, and the swarm,
    iterations (plain PSO makes twice as many), spawn mode and world length each tuning gets."""

    setup: str = "flocking"
    tuning_seeds: int = 8
    iterations: int = 8
    particles: int = 6
    spawn: Literal["random", "fixed"] = "random"
    duration_s: float = 10.0


def figure5(
    setups: Sequence[str],
    seeds: list[int],
    out: Path,
    particles: int | None = None,
    iterations: int | None = None,
    quick: bool = False,
    backend: Backend = "process",
    workers: int | None = 2,
) -> tuple[list[str], list[str], list[Path]]:
    """Tune (or resume) each setup, then score hand-tuned vs tuned on ``seeds``: a line per
    tuned setup, the table, and the files written (``particles`` / ``iterations`` override the
    tuning files'; ``quick``: smoke budgets and 3 s worlds)."""
    wrote: list[Path] = []
    tuned: list[str] = []
    entries = []
    for name in setups:
        path, world_path = SETUPS[name]
        tuning = adjusted_tuning(
            load_tuning(ROOT / path), particles=particles, iterations=iterations
        )
        tuning = smoke_tuning(tuning) if quick else tuning
        run_dir = out / "tune" / name
        run_dir.mkdir(parents=True, exist_ok=True)
        resume = (run_dir / CHECKPOINT).exists()
        outcome = run_tuning(tuning, run_dir, backend, workers, resume=resume)
        info = {"fitness_final": outcome.fitness, "evaluations": outcome.state.evaluations}
        wrote += write_tuned_files(tuning, run_dir, outcome.vector, info)
        wrote += write_convergence(tuning, run_dir, outcome.state)
        world = load_world(ROOT / world_path) if world_path else None
        world = short_world(world) if world is not None and quick else world
        entries.append((name, tuning, outcome.vector, world))
        tuned.append(
            f"{name}: tuned, fitness {outcome.fitness:.4f} ({outcome.state.evaluations} evals)"
        )
    rows = compare(entries, seeds, backend, workers)
    title = f"hand-tuned vs PSO-tuned, {len(seeds)} held-back seeds"
    wrote += [bar_chart(out / "fig5.png", rows, title), write_comparison(out, rows)]
    wrote.append(write_comparison_markdown(out, rows))
    return tuned, [comparison_table(rows), PAPER_FIG5], wrote


def noise(
    budget: NoiseBudget,
    seeds: list[int],
    out: Path,
    quick: bool = False,
    backend: Backend = "process",
    workers: int | None = 2,
) -> tuple[list[str], list[Path]]:
    """The noise-resistance study (lfbullet.studies.pso_noise) under ``out``: its table and
    files."""
    tuning = adjusted_tuning(
        load_tuning(ROOT / SETUPS[budget.setup][0]),
        particles=budget.particles,
        iterations=budget.iterations,
        spawn=budget.spawn,
        duration_s=budget.duration_s,
    )
    tuning = smoke_tuning(tuning) if quick else tuning
    hand = hand_scores(tuning, seeds, backend, workers)
    runs = noise_study(tuning, list(range(budget.tuning_seeds)), seeds, out, backend, workers)
    text = [
        f"Noise resistance vs plain PSO at equal budget, {budget.setup} setup:",
        noise_report(tuning, runs, hand),
    ]
    return text, write_noise_outputs(tuning, runs, out)


def run(
    out: Path,
    setups: Sequence[str] = ("avoidance", "formation", "flocking"),
    seeds: int = 10,
    particles: int | None = None,
    iterations: int | None = None,
    noise_budget: NoiseBudget | None = None,
    quick: bool = False,
    backend: Backend = "process",
    workers: int | None = 2,
) -> StudySummary:
    """Fig. 5 for ``setups`` (none: skip it) and, given a ``noise_budget``, the noise study,
    both on ``seeds`` held-back seeds; writes ``summary.txt`` (their tables) under ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    held_back = held_back_seeds(seeds)
    tuned: list[str] = []
    text: list[str] = []
    wrote: list[Path] = []
    if setups:
        tuned, text, wrote = figure5(
            setups, held_back, out, particles, iterations, quick, backend, workers
        )
    if noise_budget is not None:
        lines, paths = noise(noise_budget, held_back, out / "noise", quick, backend, workers)
        text += lines
        wrote += paths
    summary = out / "summary.txt"
    summary.write_text("\n".join(text) + "\n", encoding="utf-8")
    return StudySummary("\n".join([*tuned, *text]), (*wrote, summary))
