"""Reports of Tutuko et al. 2019 §IV-D for scripts/tune_fuzzy.py and scripts/study_fuzzy.py:
the Fuzzy-DPSO sweep's convergence CSV / PNG (Fig. 8), its tuned input MFs (Table II) and the
text of Table III."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from lfbullet.control.fuzzy import memberships
from lfbullet.render.plots import Series, save_plot
from lfbullet.results.document import write_csv
from lfbullet.studies.fuzzy import SweepEntry
from lfbullet.studies.fuzzy_table import (
    AXES,
    PAPER_TABLE_III,
)

# Table II of Tutuko et al. 2019: the first particles' 7 input-MF numbers and their fitness (as
# printed).
PAPER_TABLE_II = (
    ("S1", "-1.5, -1, -1, 1.1, 1.3, 1.2, 1.5", 2.0),
    ("S13", "-1.3, -0.2, -0.6, 0.1, 1.7, 1.1, 1.7", 1.61),
    ("S45", "0.4, 1, 0.4, 0.7, 1.58, 0.3, 1.58", 1.4),
    ("S50", "-1.3, -0.3, -1.2, 1.2, 1.4, 1.7, 1.4", 1.61),
)


def _cost_curve(entry: SweepEntry) -> tuple[np.ndarray, np.ndarray]:
    """(x, best cost): the hand-tuned start's cost at x = 0 (when the swarm started from one),
    then the swarm's best after each round at x = 1, 2, ..."""
    history = -np.asarray(entry.result.history, float)  # cost = minus the tuner's fitness
    start = None if entry.result.start_fitness is None else -entry.result.start_fitness
    costs = history if start is None else np.concatenate([[start], history])
    return np.arange(len(costs)), costs


def write_convergence(entries: list[SweepEntry], out: Path) -> list[Path]:
    """convergence.csv and one convergence_<target>_<kind>.png per tuned (target, kind)."""
    out.mkdir(parents=True, exist_ok=True)
    write_csv(
        out / "convergence.csv",
        ["target", "controller", "population", "iteration", "best_cost"],
        (
            [e.target, e.kind, e.population, i, f"{-f:.5f}"]
            for e in entries
            for i, f in enumerate(e.result.history)
        ),
    )
    paths = []
    for target, kind in dict.fromkeys((e.target, e.kind) for e in entries):
        mine = [e for e in entries if e.target == target and e.kind == kind]
        series = [
            Series(f"{e.population} particles", *_cost_curve(e), kind="line+markers") for e in mine
        ]
        path = out / f"convergence_{target}_{kind}.png"
        save_plot(
            path,
            series,
            title=f"DPSO tuning of the {kind} {target} controller (Fig. 8)",
            xlabel="round (0: the hand-tuned start, then the swarm's best after each round)",
            ylabel="best step cost [s]",
        )
        paths.append(path)
    return paths


def write_memberships(entries: list[SweepEntry], out: Path) -> list[Path]:
    """The tuned e_d and e_θ membership functions of each population (Fig. 8 a–e)."""
    paths = []
    for e in entries:
        if e.kind != "fuzzy":
            continue
        points = e.result.best_vector.reshape(4, 7)
        for var, name in ((0, "e_d"), (1, "e_theta")):
            lo, hi = points[var].min(), points[var].max()
            x = np.linspace(lo - 0.1 * (hi - lo + 1e-9), hi + 0.1 * (hi - lo + 1e-9), 400)
            mu = memberships(points[var], x)
            series = [Series(t, x, mu[:, k]) for k, t in enumerate("NZP")]
            path = out / f"mf_{e.target}_p{e.population}_{name}.png"
            save_plot(
                path,
                series,
                title=f"{e.target}: tuned {name} MFs, {e.population} particles",
                xlabel=name,
                ylabel="membership",
                size=(640, 360),
                ylim=(0.0, 1.05),
            )
            paths.append(path)
    return paths


def table_ii(entries: list[SweepEntry]) -> str:
    """Per population: the tuned e_d input MFs (7 numbers) and the best cost, beside the paper's."""
    lines = ["Table II (ours: tuned e_d input MFs N(a,b) Z(c,d,e) P(f,g) and best step cost [s])"]
    for e in entries:
        if e.kind == "fuzzy":
            mf = ", ".join(f"{v:.3f}" for v in e.result.best_vector[:7])
            cost = -e.result.best_fitness
            lines.append(f"  {e.target:8s} {e.population:2d} particles: {mf}   cost {cost:.3f}")
    lines.append("Paper's Table II (input MFs, fitness; universes not stated):")
    lines += [f"  {name:3s} {mf}   {fit}" for name, mf, fit in PAPER_TABLE_II]
    return "\n".join(lines)


def _cell(value: float, undefined: int, digits: int) -> str:
    text = "osc" if math.isnan(value) else f"{value:.{digits}f}"
    return text + (f"({undefined}!)" if undefined and not math.isnan(value) else "")


def format_table_iii(
    target: str, summary: dict[str, dict], n_seeds: int, duration_s: float | None = None
) -> str:
    """Our Table III (means over seeds; "osc": never settled; (k!): k seeds undefined)."""
    head = (
        f"{'controller':22s} {'rise x/y/θ [s]':24s} {'overshoot x/y/θ [%]':24s} settling x/y/θ [s]"
    )
    record = "" if duration_s is None else f", {duration_s:g} s records"
    title = f"Table III, {target} step world, mean over {n_seeds} seeds (5 % settling band{record})"
    lines = [title, head]
    for name, s in summary.items():
        cols = []
        for key, digits in (("rise_time_s", 2), ("overshoot_pct", 1), ("settling_time_s", 2)):
            cells = [_cell(s[f"{a}.{key}"], s[f"{a}.{key}.undefined"], digits) for a in AXES]
            cols.append(" / ".join(cells))
        lines.append(
            f"{name:22s} {cols[0]:24s} {cols[1]:24s} {cols[2]}   collisions {s['collisions']}"
        )
    lines.append("Paper's Table III (Tutuko et al. 2019; plant and units not stated):")
    for name, (rise, over, settle) in PAPER_TABLE_III.items():
        st = " / ".join("osc" if v is None else f"{v}" for v in settle)
        lines.append(
            f"{name:22s} {' / '.join(map(str, rise)):24s} {' / '.join(map(str, over)):24s} {st}"
        )
    return "\n".join(lines)
