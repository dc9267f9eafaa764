"""PSO tuning of avoidance, formation and flocking (Fig. 5 of the EPFL DIS course report on
e-puck localization, flocking and formations; Pugh, Zhang & Martinoli 2005 for the PSO).

Two experiments, both scored on *held-back* seeds (at or above ``SEED_LIMIT``; tuning draws its
seeds below it), with every tuned robot running the same parameters:

- :func:`compare` (Fig. 5): for each setup, the fitness of the world's hand-tuned parameters
  and of the PSO-tuned ones over N held-back seeds, mean ± 95 % interval (Student t), as bars.
- :func:`noise_study`: the same tuning run from several tuning seeds with noise resistance on
  and off at equal evaluation budgets; the spread of the final parameters across tuning seeds
  (standard deviation per dimension over the box width, averaged over dimensions) and their
  held-back fitness.

Every simulation goes through :func:`lfbullet.parallel.evaluate`.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy import stats

from lfbullet.parallel import Backend, add_parallel_arguments, evaluate
from lfbullet.render.plots import Series, save_plot
from lfbullet.results import write_csv
from lfbullet.tuner.encode import Evaluation, random_spawn, run_evaluation
from lfbullet.tuner.report import write_convergence, write_tuned_files
from lfbullet.tuner.run import SEED_LIMIT, TuningOutcome, run_tuning
from lfbullet.tuner.spec import Tuning, check_tuning, load_tuning, short_world, smoke_tuning
from lfbullet.world import WorldSpec, load_world


def held_back_seeds(n: int) -> list[int]:
    """Seeds no tuning run ever draws (tuning seeds are below ``SEED_LIMIT``)."""
    return [SEED_LIMIT + k for k in range(n)]


def interval95(values: np.ndarray) -> tuple[float, float]:
    """(mean, half-width of the 95 % Student-t interval of the mean)."""
    v = np.asarray(values, dtype=float)
    if v.size < 2:
        return float(v.mean()), float("nan")
    half = stats.t.ppf(0.975, v.size - 1) * v.std(ddof=1) / math.sqrt(v.size)
    return float(v.mean()), float(half)


def score(
    tuning: Tuning,
    vector: np.ndarray,
    seeds: list[int],
    world: WorldSpec | None = None,
    backend: Backend = "process",
    workers: int | None = None,
    progress: str | None = None,
) -> np.ndarray:
    """Team fitness of ``vector`` (all tuned robots run it) in ``world`` (default: the tuning's
    world) on each seed; with ``spawn: random`` the seed also draws the start."""
    world = world or tuning.world
    dims = check_tuning(tuning.spec, world)
    tuned = tuple(i for i, r in enumerate(world.robots) if r.role in tuning.tuned_roles)
    tasks = []
    for seed in seeds:
        w = dataclasses.replace(world, seed=seed)
        if tuning.spec.spawn == "random":
            w = random_spawn(w, np.random.default_rng(seed))
        tasks.append(
            Evaluation(
                w,
                dims,
                np.asarray(vector, float)[None, :],
                (None,),
                (tuned,),
                tuning.spec.fitness,
                False,
                f"seed {seed}",
            )
        )
    runs = evaluate(
        run_evaluation,
        tasks,
        backend=backend,
        workers=workers,
        progress=progress,
        describe=lambda t: t.label,
    )
    return np.array([float(r[0]) for r in runs])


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
        hand = check_tuning(tuning.spec, world or tuning.world)
        hand_vector = np.concatenate([d.hand for d in hand])
        common = dict(world=world, backend=backend, workers=workers)
        out.append(
            Comparison(
                name,
                score(tuning, hand_vector, seeds, progress=f"{name} hand-tuned", **common),
                score(tuning, vector, seeds, progress=f"{name} PSO-tuned", **common),
            )
        )
    return out


def comparison_table(rows: list[Comparison]) -> str:
    """Mean ± 95 % interval of each, and of the paired difference (same seeds and spawns)."""
    lines = [
        f"{'setup':12s} {'hand-tuned':>18s} {'PSO-tuned':>18s} {'tuned − hand (paired)':>24s}"
        "  (mean ± 95 % interval over held-back seeds)"
    ]
    for row in rows:
        cells = [
            "{:.4f} ± {:.4f}".format(*interval95(v))
            for v in (row.hand, row.tuned, row.tuned - row.hand)
        ]
        lines.append(
            f"{row.setup:12s} {cells[0]:>18s} {cells[1]:>18s} {cells[2]:>24s}  n={row.hand.size}"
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


@dataclass(frozen=True)
class NoiseStudyRow:
    noise_resistant: bool
    vectors: np.ndarray
    """(tuning seeds, dims) final parameters."""
    held_back: np.ndarray
    """(tuning seeds,) mean held-back fitness of each final vector."""
    evaluations: int
    """Evaluations per tuning run (equal for both rows)."""

    def spread(self, tuning: Tuning) -> float:
        """Mean over dimensions of the across-seed standard deviation / box width."""
        lower, upper = tuning.box()
        return float(np.mean(self.vectors.std(axis=0, ddof=1) / (upper - lower)))


def noise_study(
    tuning: Tuning,
    tuning_seeds: list[int],
    test_seeds: list[int],
    out: Path,
    backend: Backend = "process",
    workers: int | None = None,
) -> list[NoiseStudyRow]:
    """Tune from each tuning seed with noise resistance on and off (same budget)."""
    rows = []
    for noisy in (True, False):
        vectors, held, evaluations = [], [], 0
        for seed in tuning_seeds:
            spec = dataclasses.replace(tuning.spec, seed=seed, noise_resistant=noisy)
            run_dir = out / f"{'nr' if noisy else 'plain'}_seed{seed}"
            run_dir.mkdir(parents=True, exist_ok=True)
            result: TuningOutcome = run_tuning(
                dataclasses.replace(tuning, spec=spec),
                run_dir,
                backend,
                workers,
                resume=(run_dir / "checkpoint.json").exists(),
            )
            vectors.append(result.vector)
            held.append(
                float(score(tuning, result.vector, test_seeds, None, backend, workers).mean())
            )
            evaluations = result.state.evaluations
        rows.append(NoiseStudyRow(noisy, np.array(vectors), np.array(held), evaluations))
    return rows


def noise_table(tuning: Tuning, rows: list[NoiseStudyRow]) -> str:
    lines = [
        f"{'PSO':16s} {'parameter spread':>17s} {'held-back fitness across tuning seeds':>40s}"
    ]
    for row in rows:
        mean, sd = row.held_back.mean(), row.held_back.std(ddof=1) if row.held_back.size > 1 else 0
        name = "noise-resistant" if row.noise_resistant else "plain"
        lines.append(
            f"{name:16s} {row.spread(tuning):17.4f} {f'{mean:.4f} (sd {sd:.4f})':>40s}"
            f"  [{row.evaluations} evaluations each, {len(row.vectors)} tuning seeds]"
        )
    return "\n".join(lines)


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
}
PAPER_FIG5 = (
    "Paper (Fig. 5, bars not given numerically): with the PSO weights 'the performance of the "
    "flocking and the formation with obstacle avoidance increased drastically'."
)


def _with_budget(tuning: Tuning, iterations: int | None, particles: int | None) -> Tuning:
    changes = {k: v for k, v in (("iterations", iterations), ("particles", particles)) if v}
    if not changes:
        return tuning
    return dataclasses.replace(tuning, spec=dataclasses.replace(tuning.spec, **changes))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="PSO tuning study: Fig. 5 and noise resistance")
    ap.add_argument(
        "--setups",
        nargs="*",
        default=list(SETUPS),
        choices=list(SETUPS),
        help="setups for Fig. 5 (none: skip it)",
    )
    ap.add_argument("--seeds", type=int, default=10, help="held-back seeds per bar (>= 10)")
    ap.add_argument("--iterations", type=int, help="Fig. 5: override the files' iterations")
    ap.add_argument("--particles", type=int, help="Fig. 5: override the files' swarm size")
    ap.add_argument("--noise", action="store_true", help="run the noise-resistance study")
    ap.add_argument("--noise-setup", default="avoidance", choices=list(SETUPS))
    ap.add_argument("--tuning-seeds", type=int, default=4, help="noise study: tuning seeds")
    ap.add_argument("--noise-iterations", type=int, default=4, help="noise study budget")
    ap.add_argument("--noise-particles", type=int, help="noise study swarm size")
    ap.add_argument("--out", type=Path, default=Path("runs/study_pso_tuning"))
    ap.add_argument("--quick", action="store_true", help="smoke run: tiny budgets, 3 s worlds")
    add_parallel_arguments(ap, workers=2)
    args = ap.parse_args(argv)
    if args.quick:
        args.seeds, args.tuning_seeds = 3, 2
    args.out.mkdir(parents=True, exist_ok=True)
    seeds = held_back_seeds(args.seeds)
    text, wrote = [], []
    entries = []
    for name in args.setups:
        path, world_path = SETUPS[name]
        tuning = _with_budget(load_tuning(ROOT / path), args.iterations, args.particles)
        tuning = smoke_tuning(tuning) if args.quick else tuning
        run_dir = args.out / "tune" / name
        run_dir.mkdir(parents=True, exist_ok=True)
        resume = (run_dir / "checkpoint.json").exists()
        outcome = run_tuning(tuning, run_dir, args.backend, args.workers, resume=resume)
        info = {"fitness_final": outcome.fitness, "evaluations": outcome.state.evaluations}
        wrote += write_tuned_files(tuning, run_dir, outcome.vector, info)
        wrote += write_convergence(tuning, run_dir, outcome.state)
        world = load_world(ROOT / world_path) if world_path else None
        world = short_world(world) if world is not None and args.quick else world
        entries.append((name, tuning, outcome.vector, world))
        print(f"{name}: tuned, fitness {outcome.fitness:.4f} ({outcome.state.evaluations} evals)")
    if entries:
        rows = compare(entries, seeds, args.backend, args.workers)
        text += [comparison_table(rows), PAPER_FIG5]
        title = f"hand-tuned vs PSO-tuned, {args.seeds} held-back seeds"
        wrote += [bar_chart(args.out / "fig5.png", rows, title), write_comparison(args.out, rows)]
    if args.noise:
        base = load_tuning(ROOT / SETUPS[args.noise_setup][0])
        tuning = _with_budget(base, args.noise_iterations, args.noise_particles)
        tuning = smoke_tuning(tuning) if args.quick else tuning
        seeds_t = list(range(args.tuning_seeds))
        rows_n = noise_study(tuning, seeds_t, seeds, args.out / "noise", args.backend, args.workers)
        text += [
            f"Noise resistance, {args.noise_setup} setup, equal budgets:",
            noise_table(tuning, rows_n),
        ]
    summary = args.out / "summary.txt"
    summary.write_text("\n".join(text) + "\n", encoding="utf-8")
    print("\n".join(text))
    print("wrote " + ", ".join(str(p) for p in [*wrote, summary]))
    return 0
