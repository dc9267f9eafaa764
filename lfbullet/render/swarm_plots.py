"""Swarm metrics over time, one PNG per team in the run directory (``swarm_<team>.png``).

Plots the team's formation or flocking metric per tick with its terms (see
:mod:`lfbullet.metrics.swarm`), smoothed over 1 s so the per-tick velocity term's jitter does not
hide the trend (the time averages in results.json use the raw series).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lfbullet.metrics.swarm import team_series
from lfbullet.render.plots import Series, save_plot
from lfbullet.simulation.recorder import Trajectory
from lfbullet.world.spec import WorldSpec


def moving_average(values: np.ndarray, window: int) -> np.ndarray:
    """Centred moving average over ``window`` samples (edges use the samples there are)."""
    window = min(window, len(values))  # np.convolve's "same" is max(M, N) long otherwise
    if window <= 1:
        return values
    kernel = np.ones(window)
    total = np.convolve(values, kernel, mode="same")
    count = np.convolve(np.ones_like(values), kernel, mode="same")
    return total / count


def save_swarm_plots(out_dir: Path, world: WorldSpec, traj: Trajectory) -> list[Path]:
    """Write one metric-over-time plot per swarm team; returns the files written."""
    teams = world.formation.teams if world.formation else ()
    if len(traj.t) < 2:
        return []
    window = max(1, round(world.sim.control_hz))
    written = []
    for team in teams:
        series = team_series(world, traj, team)
        kind = "flocking" if team.leader is None else "formation"
        curves = [Series(kind, series.t, moving_average(series.value, window), width=3)]
        curves += [
            Series(name, series.t, moving_average(term, window), width=1)
            for name, term in series.terms.items()
        ]
        path = out_dir / f"swarm_{team.name}.png"
        save_plot(
            path,
            curves,
            title=f"{world.name}: team {team.name}, {kind} metric "
            f"(mean {float(np.mean(series.value)):.3f})",
            xlabel="t [s]",
            ylabel="metric (1 s average)",
            ylim=(0.0, 1.05),
        )
        written.append(path)
    return written
