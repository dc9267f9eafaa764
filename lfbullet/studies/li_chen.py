"""Li & Chen 2005 path-planning study: coefficients and a Fig. 2b-like convergence.

Writes ``convergence.csv`` (per iteration: best a5, a3 and fitness, and the swarm's mean, min
and max of a5 and a3, the paper's particle traces) and ``paths.csv`` (our polynomial and the
paper's, sampled on the start-goal axis) into the output directory, and, when the render
module is importable, ``paths.png`` (top-down: both polynomials, the obstacles and their ρ_eff
circles, equal axes) and ``convergence.png`` (a5 and a3 over iterations beside the paper's).
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

import numpy as np

from lfbullet.planning.polynomial import (
    LI_CHEN_OBSTACLES,
    PAPER_A3,
    PAPER_A5,
    LiChenProblem,
    PolynomialPath,
    make_swarm,
)
from lfbullet.results.document import write_csv
from lfbullet.studies.summary import StudySummary

CONVERGENCE_COLUMNS = (
    "iteration", "best_a5", "best_a3", "best_fitness",
    "mean_a5", "min_a5", "max_a5", "mean_a3", "min_a3", "max_a3",
)  # fmt: skip


def _plots(out: Path, problem: LiChenProblem, conv: np.ndarray, paths: np.ndarray) -> list[Path]:
    """paths.png and convergence.png via lfbullet.render (skipped if it is not importable)."""
    try:
        from lfbullet.render.plots import Series, line_plot, save_plot
        from lfbullet.render.video import save_png
    except ImportError:
        return []
    ring = np.linspace(0.0, 2.0 * np.pi, 121)
    series = []
    for i, (ox, oy) in enumerate(problem.obstacles):
        label = "obstacle, rho_eff" if i == 0 else ""
        circle_x, circle_y = (
            ox + problem.rho_eff * np.cos(ring),
            oy + problem.rho_eff * np.sin(ring),
        )
        series.append(Series(label, circle_x, circle_y, color=(150, 150, 150), width=1))
    series.append(
        Series("", problem.obstacles[:, 0], problem.obstacles[:, 1], (90, 90, 90), "markers")
    )
    series.append(Series("ours", paths[:, 0], paths[:, 1], width=3))
    # The paper's curve goes last and dashed, so where the two agree ours shows through it.
    series.append(Series("paper", paths[:, 0], paths[:, 2], color=(200, 60, 60), kind="dashed"))
    written = [
        save_plot(out / "paths.png", series, size=(900, 500), xlim=(-0.1, 4.1), ylim=(-1.0, 1.0),
                  equal_aspect=True,
                  title="Li & Chen 2005: PSO quintic path", xlabel="x [m]", ylabel="y [m]")
    ]  # fmt: skip
    it = conv[:, 0]
    panels = []
    for name, col, first, paper in (("a5", 1, 4, PAPER_A5), ("a3", 2, 7, PAPER_A3)):
        swarm = conv[:, first : first + 3]  # mean, min, max of the swarm
        panels.append(line_plot(
            [Series(f"best {name}", it, conv[:, col]),
             Series("swarm mean", it, swarm[:, 0], color=(120, 170, 220), width=1),
             Series("swarm min/max", it, swarm[:, 1], color=(200, 200, 200), width=1),
             Series("", it, swarm[:, 2], color=(200, 200, 200), width=1),
             Series(f"paper {name}", it[[0, -1]], [paper, paper], (200, 60, 60), "dashed")],
            size=(900, 340), ylim=(0.5 * paper, 1.5 * paper),
            title=f"convergence of {name} (cf. Fig. 2b)", xlabel="iteration", ylabel=name,
        ))  # fmt: skip
    written.append(save_png(out / "convergence.png", np.vstack(panels)))
    return written


def run(
    seed: int = 0,
    iterations: int = 1200,
    out_dir: str | Path = "runs/li_chen",
    crosspoints: Literal["foot", "particle"] = "foot",
) -> StudySummary:
    """Plan with Li & Chen 2005's settings; write the CSVs and plots; ours beside theirs."""
    problem = LiChenProblem(LI_CHEN_OBSTACLES, crosspoints=crosspoints)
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
    write_csv(out / "convergence.csv", CONVERGENCE_COLUMNS, rows)
    a5, a3 = (float(v) for v in stats.best_position[:2])
    ours = PolynomialPath(a5, a3, problem.length)
    paper = PolynomialPath(PAPER_A5, PAPER_A3, problem.length)
    x = np.linspace(0.0, problem.length, 401)
    paths = np.c_[x, ours.y(x), paper.y(x)]
    write_csv(out / "paths.csv", ("x", "y_ours", "y_paper"), paths)
    pngs = _plots(out, problem, np.asarray(rows, dtype=float), paths)
    paper_fit = float(problem(problem.particle(PAPER_A5, PAPER_A3))[0])
    lines = [
        f"Li & Chen 2005, seed {seed}, {iterations} iterations, N = 20, constriction ring, "
        f"cross points: {crosspoints}",
        f"{'':8}{'a5':>10}{'a4':>10}{'a3':>10}{'a2':>10}{'fitness':>10}  clearance (m)",
    ]
    for name, path, fitness in (("ours", ours, stats.best_value), ("paper", paper, paper_fit)):
        a5, a4, a3, a2 = path.coefficients()[:4]
        clear = " ".join(f"{c:.3f}" for c in path.clearance(LI_CHEN_OBSTACLES))
        lines.append(
            f"{name:8}{a5:>10.5f}{a4:>10.5f}{a3:>10.5f}{a2:>10.5f}{fitness:>10.5f}  {clear}"
        )
    lines.append(
        "(paper row: a4, a2 from the boundary conditions; the paper prints -0.3892, -1.3687)"
    )
    return StudySummary("\n".join(lines), (out / "convergence.csv", out / "paths.csv", *pngs))
