"""Noise-resistant vs plain PSO at equal budget: do the final parameters vary less across
tuning seeds? (Pugh, Zhang & Martinoli 2005, "Particle swarm optimization for unsupervised
robotic learning", IEEE SIS.)

One tuning is run from K tuning seeds with noise resistance on and off. Plain PSO makes twice
the iterations (course ``ITS_COEFF``), so both spend n + 2·n·iterations evaluations, then the
same final selection. The two variants share each seed's initial swarm. Per variant, the
*spread* of the K final vectors x_k is

    spread = (1/d) Σ_j sd_k(x_kj) / (upper_j − lower_j)

the across-seed standard deviation (ddof 1) of each parameter over its box width, averaged over
the d parameters: 0 when every seed ends at the same point, 1/√12 ≈ 0.289 for uniform draws in
the box. The difference Δ = spread(noise-resistant) − spread(plain) gets a 95 % bootstrap
percentile interval (tuning seeds resampled with replacement within each variant) and a
two-sided permutation p-value (the 2K final vectors split at random into two groups of K).
Every final vector is also scored on the held-back seeds (mean over them; the table gives mean
± sd over tuning seeds), in the tuning's own world and spawn mode, beside the hand-tuned
values' fitness and its seed-to-seed sd, the evaluation noise the swarm has to see through.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lfbullet.render.plots import Series, save_plot
from lfbullet.results.document import write_csv
from lfbullet.studies.tuning_scores import hand_vector, score
from lfbullet.system.parallel import Backend
from lfbullet.tuning.checkpoint import CHECKPOINT
from lfbullet.tuning.run import run_tuning
from lfbullet.tuning.spec import Tuning

RESAMPLES = 10_000
STATS_SEED = 12
"""Seed of the bootstrap and permutation draws (the statistics are reproducible)."""


def spread(vectors: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> float:
    """Mean over parameters of the across-seed sd (ddof 1) over the box width (module doc)."""
    return float(np.mean(np.std(vectors, axis=0, ddof=1) / (upper - lower)))


@dataclass(frozen=True)
class SpreadTest:
    difference: float
    """spread(a) − spread(b)."""
    low: float
    high: float
    """95 % bootstrap percentile interval of the difference."""
    p_value: float
    """Two-sided permutation p-value of |difference| (exchangeable groups)."""


def spread_difference(
    a: np.ndarray, b: np.ndarray, lower: np.ndarray, upper: np.ndarray, rng: np.random.Generator
) -> SpreadTest:
    """spread(a) − spread(b) with its bootstrap interval and permutation p-value."""
    k, m = len(a), len(b)
    observed = spread(a, lower, upper) - spread(b, lower, upper)
    boot = np.empty(RESAMPLES)
    for r in range(RESAMPLES):
        boot[r] = spread(a[rng.integers(k, size=k)], lower, upper) - spread(
            b[rng.integers(m, size=m)], lower, upper
        )
    pooled = np.concatenate([a, b])
    extreme = 0
    for _ in range(RESAMPLES):
        order = rng.permutation(k + m)
        d = spread(pooled[order[:k]], lower, upper) - spread(pooled[order[k:]], lower, upper)
        extreme += abs(d) >= abs(observed) - 1e-12
    low, high = np.percentile(boot, [2.5, 97.5])
    return SpreadTest(observed, float(low), float(high), (extreme + 1) / (RESAMPLES + 1))


@dataclass(frozen=True)
class NoiseRun:
    """One tuning run of the study and the held-back score of its final vector."""

    noise_resistant: bool
    tuning_seed: int
    vector: np.ndarray
    held_back: np.ndarray
    """Fitness of ``vector`` on each held-back seed."""
    history: np.ndarray
    """Best (mean) personal-best fitness after each round."""
    pbest_spread: np.ndarray
    """Spread of the personal bests after each round (convergence: tends to 0)."""
    evaluations: int
    """Evaluations of the tuning, without the final selection (equal for both variants)."""


def noise_study(
    tuning: Tuning,
    tuning_seeds: list[int],
    test_seeds: list[int],
    out: Path,
    backend: Backend = "process",
    workers: int | None = None,
) -> list[NoiseRun]:
    """Tune from each tuning seed with noise resistance on and off (resuming finished or
    interrupted runs from their checkpoints under ``out``)."""
    runs = []
    for noisy in (True, False):
        for seed in tuning_seeds:
            spec = dataclasses.replace(tuning.spec, seed=seed, noise_resistant=noisy)
            run_dir = out / f"{'nr' if noisy else 'plain'}_seed{seed}"
            run_dir.mkdir(parents=True, exist_ok=True)
            result = run_tuning(
                dataclasses.replace(tuning, spec=spec),
                run_dir,
                backend,
                workers,
                resume=(run_dir / CHECKPOINT).exists(),
            )
            label = f"{'noise-resistant' if noisy else 'plain'} seed {seed}, held-back"
            held = score(tuning, result.vector, test_seeds, None, backend, workers, label)
            state = result.state
            runs.append(
                NoiseRun(
                    noisy,
                    seed,
                    result.vector,
                    held,
                    np.array(state.history),
                    np.array(state.pbest_spread),
                    state.evaluations,
                )
            )
    return runs


def _split(runs: list[NoiseRun]) -> tuple[list[NoiseRun], list[NoiseRun]]:
    return [r for r in runs if r.noise_resistant], [r for r in runs if not r.noise_resistant]


def noise_report(tuning: Tuning, runs: list[NoiseRun], hand: np.ndarray) -> str:
    """The comparison table: spread, its difference (bootstrap interval, permutation p),
    held-back fitness mean ± sd over tuning seeds, final pbest spread; ``hand`` is the
    hand-tuned values' fitness on the held-back seeds."""
    lower, upper = tuning.box()
    nr, plain = _split(runs)
    spec = tuning.spec
    lines = [
        f"{spec.name}: {spec.particles} particles, {len(nr)} tuning seeds per variant, "
        f"{nr[0].evaluations} evaluations per run for both (noise-resistant {spec.iterations} "
        f"iterations, plain {2 * spec.iterations}) + {spec.final_runs} selection runs per "
        f"personal best; spawn {spec.spawn}, {tuning.world.sim.duration_s:g} s world; "
        f"{hand.size} held-back seeds",
        f"evaluation noise: hand-tuned fitness {hand.mean():.4f}, sd over held-back seeds "
        f"{hand.std(ddof=1):.4f}",
        f"{'PSO':16s} {'parameter spread':>16s} {'held-back fitness, mean ± sd':>30s} "
        f"{'final pbest spread':>22s}",
    ]
    for name, group in (("noise-resistant", nr), ("plain", plain)):
        held = np.array([r.held_back.mean() for r in group])
        final = np.mean([r.pbest_spread[-1] for r in group])
        vectors = np.array([r.vector for r in group])
        lines.append(
            f"{name:16s} {spread(vectors, lower, upper):16.4f} "
            f"{f'{held.mean():.4f} ± {held.std(ddof=1):.4f}':>30s} {final:22.4f}"
        )
    test = spread_difference(
        np.array([r.vector for r in nr]),
        np.array([r.vector for r in plain]),
        lower,
        upper,
        np.random.default_rng(STATS_SEED),
    )
    lines.append(
        f"spread difference (noise-resistant − plain): {test.difference:+.4f}, 95 % bootstrap "
        f"interval [{test.low:+.4f}, {test.high:+.4f}], permutation p = {test.p_value:.3f}"
    )
    lines.append(
        "spread: mean over parameters of the across-seed sd / (upper − lower); "
        "uniform in the box: 0.289"
    )
    return "\n".join(lines)


def write_noise_outputs(tuning: Tuning, runs: list[NoiseRun], out: Path) -> list[Path]:
    """``noise_runs.csv`` (final vector and held-back mean per run), ``noise_convergence.png``
    (best personal-best fitness) and ``noise_pbest_spread.png`` (the personal bests' spread),
    both against evaluations spent, mean over tuning seeds per variant."""
    names = [f"{d.role}.{'.'.join(d.fields)}" for d in tuning.dimensions]
    columns = [
        f"{n}[{i}]" if d.size > 1 else n
        for d, n in zip(tuning.dimensions, names, strict=True)
        for i in range(d.size)
    ]
    csv_path = out / "noise_runs.csv"
    write_csv(
        csv_path,
        ["variant", "tuning_seed", "held_back_mean", "final_pbest_spread", *columns],
        (
            [
                "noise_resistant" if r.noise_resistant else "plain",
                r.tuning_seed,
                round(float(r.held_back.mean()), 6),
                round(float(r.pbest_spread[-1]), 6),
                *(round(float(v), 6) for v in r.vector),
            ]
            for r in runs
        ),
    )
    n = tuning.spec.particles
    paths = [csv_path]
    for name, pick, ylabel in (
        ("noise_convergence.png", "history", f"best personal best ({tuning.spec.fitness})"),
        ("noise_pbest_spread.png", "pbest_spread", "personal-best spread (over box diagonal)"),
    ):
        series = []
        for label, group in zip(("noise-resistant", "plain"), _split(runs), strict=True):
            curve = np.mean([getattr(r, pick) for r in group], axis=0)
            per_round = 2 * n if group[0].noise_resistant else n
            x = n + per_round * np.arange(curve.size)
            series.append(Series(label, x.astype(float), curve, kind="line+markers"))
        paths.append(
            save_plot(
                out / name,
                series,
                title=f"{tuning.spec.name}: mean over {len(runs) // 2} tuning seeds",
                xlabel="evaluations",
                ylabel=ylabel,
            )
        )
    return paths


def hand_scores(
    tuning: Tuning, test_seeds: list[int], backend: Backend, workers: int | None
) -> np.ndarray:
    """The hand-tuned values' fitness on the held-back seeds (the evaluation noise's scale)."""
    return score(tuning, hand_vector(tuning), test_seeds, None, backend, workers, "hand-tuned")
