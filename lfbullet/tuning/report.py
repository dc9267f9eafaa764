"""What a tuning run leaves behind: the tuned parameters as a file a world loads, the
convergence table and plot."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from lfbullet.render.plots import Series, save_plot
from lfbullet.results.document import atomic_write, write_csv
from lfbullet.tuning.checkpoint import TuningState
from lfbullet.tuning.encode import apply
from lfbullet.tuning.spec import Tuning


def _plain(value: Any) -> Any:
    """Dataclasses, tuples and numpy numbers as YAML-safe dicts, lists and floats."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: _plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, tuple | list):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, float | np.floating):
        return round(float(value), 6)
    return value


def tuned_params(tuning: Tuning, vector: np.ndarray) -> dict[str, dict[str, Any]]:
    """Per tuned role, its stack and the top-level parameters the vector changes (a nested
    parameter group is written whole, so loading it changes nothing else)."""
    world = apply(tuning.world, tuning.dimensions, vector)
    out: dict[str, dict[str, Any]] = {}
    for d in tuning.dimensions:
        agent = world.agents[d.role]
        entry = out.setdefault(d.role, {"stack": agent.stack})
        entry[d.fields[0]] = _plain(getattr(agent.params, d.fields[0]))
    return out


def tuned_file_name(tuning: Tuning, role: str) -> str:
    return "tuned.yaml" if len(tuning.tuned_roles) == 1 else f"tuned_{role}.yaml"


def write_tuned_files(
    tuning: Tuning, out: Path, vector: np.ndarray, info: dict[str, Any]
) -> list[Path]:
    """One ``params_file`` per tuned role (``tuned.yaml`` when there is one role)."""
    paths = []
    for role, entry in tuned_params(tuning, vector).items():
        path = out / tuned_file_name(tuning, role)
        header = (
            f"# {tuning.spec.name}: {entry['stack']} parameters of role {role} tuned by PSO\n"
            f"# (scripts/tune.py {tuning.source}). Load them in a world with\n"
            f"#   agents: {{{role}: {{stack: {entry['stack']}, params_file: {path}}}}}\n"
        )
        body = yaml.safe_dump(
            {**entry, "tuning": _plain(info)}, sort_keys=False, width=100, default_flow_style=None
        )
        atomic_write(path, header + body)
        paths.append(path)
    return paths


def write_convergence(
    tuning: Tuning, out: Path, state: TuningState, selected: float | None = None
) -> list[Path]:
    """``convergence.csv`` and ``convergence.png``: best fitness after each round (round 0 is
    the initial swarm), the best of each round's new positions and the personal bests' spread;
    ``selected`` (the tuned parameters' fitness over the final runs) as a dashed line."""
    rounds = np.arange(len(state.history))
    csv_path = out / "convergence.csv"
    write_csv(
        csv_path,
        ["iteration", "best_fitness", "round_best_fitness", "pbest_spread"],
        (
            [int(k), round(a, 6), round(b, 6), round(c, 6)]
            for k, a, b, c in zip(
                rounds, state.history, state.round_best, state.pbest_spread, strict=True
            )
        ),
    )
    history, round_best = _finite(state.history), _finite(state.round_best)
    mode = "noise-resistant" if tuning.spec.noise_resistant else "plain"
    curves = [
        Series("best personal best", rounds, history, kind="line+markers"),
        Series("round's best new", rounds, round_best, kind="markers"),
    ]
    note = "personal bests: mean of their evaluations"
    if selected is not None and np.isfinite(selected):
        ends = np.array([rounds[0], rounds[-1]], dtype=float)
        if len(rounds) == 1:
            ends = ends + np.array([-0.5, 0.5])
        curves.append(
            Series("selected", ends, np.array([selected, selected]), (200, 60, 60), "dashed")
        )
        note = (
            f"selected parameters: fitness {selected:.4f} over {tuning.spec.final_runs} final "
            f"runs; {note}"
        )
    png = save_plot(
        out / "convergence.png",
        curves,
        title=f"{tuning.spec.name}: {mode} PSO, {tuning.spec.particles} particles",
        note=note,
        xlabel="iteration (0: initial swarm)",
        ylabel=f"fitness ({tuning.spec.fitness})",
    )
    return [csv_path, png]


def _finite(values: list[float]) -> np.ndarray:
    """Values with −inf (every run of a candidate failed) as NaN, which the plot skips."""
    a = np.array(values, dtype=float)
    return np.where(np.isfinite(a), a, np.nan)
