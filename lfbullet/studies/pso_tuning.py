"""PSO tuning of avoidance, formation and flocking (Fig. 5 of the EPFL DIS course report on
e-puck localization, flocking and formations; Pugh, Zhang & Martinoli 2005 for the PSO).

Two experiments, both scored on *held-back* seeds (at or above ``SEED_LIMIT``; tuning draws its
seeds below it), with every tuned robot running the same parameters:

- :func:`compare` (Fig. 5): for each setup, the fitness of the world's hand-tuned parameters
  and of the PSO-tuned ones over N held-back seeds, mean ± 95 % interval (Student t), as bars.
- ``--noise``: noise-resistant vs plain PSO at equal budget over several tuning seeds
  (:mod:`lfbullet.studies.pso_noise`).

Every simulation goes through :func:`lfbullet.parallel.evaluate`.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lfbullet.parallel import Backend, add_parallel_arguments
from lfbullet.render.plots import Series, save_plot
from lfbullet.results import write_csv
from lfbullet.studies.pso_noise import hand_scores, noise_report, noise_study, write_noise_outputs
from lfbullet.studies.tuning_scores import (
    adjusted_tuning,
    hand_vector,
    held_back_seeds,
    interval95,
    score,
)
from lfbullet.tuner.report import write_convergence, write_tuned_files
from lfbullet.tuner.run import CHECKPOINT, run_tuning
from lfbullet.tuner.spec import Tuning, load_tuning, short_world, smoke_tuning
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


def bar_chart(path: Path, rows: list[Comparison], title: str) -> Path:
    """Fig. 5: a bar per setup and parameter set, with its 95 % interval as a whisker."""
    series = []
    for k, (label, pick) in enumerate((("hand-tuned", "hand"), ("PSO-tuned", "tuned"))):
        bx, by, wx, wy = [], [], [], []
        for i, row in enumerate(rows):
            mean, half = interval95(getattr(row, pick))
            left, right = i + (k - 1) * 0.36 + 0.02, i + k * 0.36 - 0.02
            bx += [left, left, right, right, np.nan]
            by += [0.0, mean, mean, 0.0, np.nan]
            mid = 0.5 * (left + right)
            wx += [mid, mid, np.nan, mid - 0.05, mid + 0.05, np.nan, mid - 0.05, mid + 0.05, np.nan]
            lo, hi = mean - half, mean + half
            wy += [lo, hi, np.nan, lo, lo, np.nan, hi, hi, np.nan]
        series.append(Series(label, np.array(bx), np.array(by)))
        series.append(Series("", np.array(wx), np.array(wy), color=(40, 40, 40), width=1))
    names = ", ".join(f"{i}: {r.setup}" for i, r in enumerate(rows))
    return save_plot(
        path,
        series,
        title=title,
        xlabel=f"setup ({names})",
        ylabel="fitness",
        xlim=(-0.6, len(rows) - 0.4),
    )


def write_comparison(out: Path, rows: list[Comparison]) -> Path:
    path = out / "fig5.csv"
    body = []
    for row in rows:
        for k, (h, t) in enumerate(zip(row.hand, row.tuned, strict=True)):
            body.append([row.setup, k, round(float(h), 6), round(float(t), 6)])
    write_csv(path, ["setup", "held_back_seed_index", "hand_tuned", "pso_tuned"], body)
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


def _figure5(args: argparse.Namespace, seeds: list[int]) -> tuple[list[str], list[Path]]:
    """Tune (or resume) each setup, then score hand-tuned vs tuned: the table and the bars."""
    wrote: list[Path] = []
    entries = []
    for name in args.setups:
        path, world_path = SETUPS[name]
        tuning = adjusted_tuning(
            load_tuning(ROOT / path), particles=args.particles, iterations=args.iterations
        )
        tuning = smoke_tuning(tuning) if args.quick else tuning
        run_dir = args.out / "tune" / name
        run_dir.mkdir(parents=True, exist_ok=True)
        resume = (run_dir / CHECKPOINT).exists()
        outcome = run_tuning(tuning, run_dir, args.backend, args.workers, resume=resume)
        info = {"fitness_final": outcome.fitness, "evaluations": outcome.state.evaluations}
        wrote += write_tuned_files(tuning, run_dir, outcome.vector, info)
        wrote += write_convergence(tuning, run_dir, outcome.state)
        world = load_world(ROOT / world_path) if world_path else None
        world = short_world(world) if world is not None and args.quick else world
        entries.append((name, tuning, outcome.vector, world))
        print(f"{name}: tuned, fitness {outcome.fitness:.4f} ({outcome.state.evaluations} evals)")
    rows = compare(entries, seeds, args.backend, args.workers)
    title = f"hand-tuned vs PSO-tuned, {args.seeds} held-back seeds"
    wrote += [bar_chart(args.out / "fig5.png", rows, title), write_comparison(args.out, rows)]
    return [comparison_table(rows), PAPER_FIG5], wrote


def _noise(args: argparse.Namespace, seeds: list[int]) -> tuple[list[str], list[Path]]:
    """The noise-resistance study (lfbullet.studies.pso_noise): its table and files."""
    tuning = adjusted_tuning(
        load_tuning(ROOT / SETUPS[args.noise_setup][0]),
        particles=args.noise_particles,
        iterations=args.noise_iterations,
        spawn=args.noise_spawn,
        duration_s=args.noise_duration,
    )
    tuning = smoke_tuning(tuning) if args.quick else tuning
    out = args.out / "noise"
    hand = hand_scores(tuning, seeds, args.backend, args.workers)
    runs = noise_study(
        tuning, list(range(args.tuning_seeds)), seeds, out, args.backend, args.workers
    )
    text = [
        f"Noise resistance vs plain PSO at equal budget, {args.noise_setup} setup:",
        noise_report(tuning, runs, hand),
    ]
    return text, write_noise_outputs(tuning, runs, out)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="PSO tuning study: Fig. 5 and noise resistance")
    ap.add_argument(
        "--setups",
        nargs="*",
        default=["avoidance", "formation", "flocking"],
        choices=list(SETUPS),
        help="setups for Fig. 5 (none: skip it)",
    )
    ap.add_argument("--seeds", type=int, default=10, help="held-back seeds per bar (>= 10)")
    ap.add_argument("--iterations", type=int, help="Fig. 5: override the files' iterations")
    ap.add_argument("--particles", type=int, help="Fig. 5: override the files' swarm size")
    ap.add_argument("--noise", action="store_true", help="run the noise-resistance study")
    ap.add_argument("--noise-setup", default="flocking", choices=list(SETUPS))
    ap.add_argument("--tuning-seeds", type=int, default=8, help="noise study: tuning seeds")
    ap.add_argument(
        "--noise-iterations",
        type=int,
        default=8,
        help="noise study: noise-resistant iterations (plain PSO makes twice as many)",
    )
    ap.add_argument("--noise-particles", type=int, default=6, help="noise study swarm size")
    ap.add_argument(
        "--noise-spawn",
        choices=("random", "fixed"),
        default="random",
        help="noise study spawn mode (random: the noisy evaluations of the course project)",
    )
    ap.add_argument(
        "--noise-duration", type=float, default=10.0, help="noise study world length [s]"
    )
    ap.add_argument("--out", type=Path, default=Path("runs/study_pso_tuning"))
    ap.add_argument("--quick", action="store_true", help="smoke run: tiny budgets, 3 s worlds")
    add_parallel_arguments(ap, workers=2)
    args = ap.parse_args(argv)
    for option, value, least in (
        ("--seeds", args.seeds, 2),
        ("--tuning-seeds", args.tuning_seeds, 2),
        ("--particles", args.particles, 2),
        ("--noise-particles", args.noise_particles, 2),
        ("--iterations", args.iterations, 1),
        ("--noise-iterations", args.noise_iterations, 1),
    ):
        if value is not None and value < least:
            ap.error(f"{option}: must be at least {least}, got {value}")
    if args.noise_duration <= 0:
        ap.error(f"--noise-duration: must be positive, got {args.noise_duration:g}")
    if args.quick:
        args.seeds, args.tuning_seeds = 3, 2
    args.out.mkdir(parents=True, exist_ok=True)
    seeds = held_back_seeds(args.seeds)
    text: list[str] = []
    wrote: list[Path] = []
    for wanted, part in ((bool(args.setups), _figure5), (args.noise, _noise)):
        if wanted:
            lines, paths = part(args, seeds)
            text += lines
            wrote += paths
    summary = args.out / "summary.txt"
    summary.write_text("\n".join(text) + "\n", encoding="utf-8")
    print("\n".join(text))
    print("wrote " + ", ".join(str(p) for p in [*wrote, summary]))
    return 0
