"""Li & Chen 2005 (seed 002) path-planning study: coefficients and a Fig. 2b-like convergence.

Writes ``convergence.csv`` (per iteration: best a5, a3 and fitness, and the swarm's mean, min
and max of a5 and a3, the paper's particle traces) and ``paths.csv`` (our polynomial and the
paper's, sampled on the start-goal axis) into the output directory for the render module.
"""

from __future__ import annotations

import csv
import os
from pathlib import Path

import numpy as np

from lfbullet.planning.polynomial import (
    LI_CHEN_OBSTACLES,
    PAPER_A3,
    PAPER_A5,
    LiChenProblem,
    PolynomialPath,
    make_swarm,
)

CONVERGENCE_COLUMNS = (
    "iteration", "best_a5", "best_a3", "best_fitness",
    "mean_a5", "min_a5", "max_a5", "mean_a3", "min_a3", "max_a3",
)  # fmt: skip


def _write_csv(path: Path, header: tuple[str, ...], rows: list) -> None:
    tmp = path.with_suffix(path.suffix + ".tmp")
    with tmp.open("w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(header)
        writer.writerows(rows)
    os.replace(tmp, path)


def run(seed: int = 0, iterations: int = 1200, out_dir: str | Path = "runs/li_chen") -> dict:
    """Plan with the seed-002 settings, write the CSVs, print ours beside the paper's."""
    problem = LiChenProblem(LI_CHEN_OBSTACLES)
    swarm = make_swarm(problem, np.random.default_rng(seed), budget=iterations)
    rows = []
    for _ in range(iterations):
        stats = swarm.step(1)
        a = swarm.x[:, :2]
        rows.append([
            stats.iterations, *stats.best_position[:2], stats.best_value,
            a[:, 0].mean(), a[:, 0].min(), a[:, 0].max(),
            a[:, 1].mean(), a[:, 1].min(), a[:, 1].max(),
        ])  # fmt: skip
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    _write_csv(out / "convergence.csv", CONVERGENCE_COLUMNS, rows)
    ours = PolynomialPath(*map(float, stats.best_position[:2]), problem.length)
    paper = PolynomialPath(PAPER_A5, PAPER_A3, problem.length)
    x = np.linspace(0.0, problem.length, 401)
    _write_csv(out / "paths.csv", ("x", "y_ours", "y_paper"), np.c_[x, ours.y(x), paper.y(x)])
    paper_fit = float(problem(problem.particle(PAPER_A5, PAPER_A3))[0])
    result = {
        "seed": seed, "iterations": iterations,
        "ours": {"a5": ours.a5, "a3": ours.a3, "fitness": stats.best_value,
                 "coefficients": ours.coefficients().tolist(),
                 "clearance_m": ours.clearance(LI_CHEN_OBSTACLES).tolist()},
        "paper": {"a5": PAPER_A5, "a3": PAPER_A3, "fitness": paper_fit,
                  "coefficients": paper.coefficients().tolist(),
                  "clearance_m": paper.clearance(LI_CHEN_OBSTACLES).tolist()},
    }  # fmt: skip
    print(f"Li & Chen 2005, seed {seed}, {iterations} iterations, N = 20, constriction ring")
    print(f"{'':8}{'a5':>10}{'a3':>10}{'fitness':>10}  clearance (m)")
    for name in ("ours", "paper"):
        r = result[name]
        clear = " ".join(f"{c:.3f}" for c in r["clearance_m"])
        print(f"{name:8}{r['a5']:>10.5f}{r['a3']:>10.5f}{r['fitness']:>10.5f}  {clear}")
    print(f"wrote {out / 'convergence.csv'} and {out / 'paths.csv'}")
    return result
