"""Write a run's results.json and trajectory.csv atomically (docs/architecture.md §6, contract)."""

from __future__ import annotations

import csv
import io
import json
import math
import subprocess
from collections.abc import Iterable, Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from lfbullet.metrics import mission as metrics
from lfbullet.sim.faults import fault_log
from lfbullet.simulation.loop import RunResult
from lfbullet.system.files import write_text_atomic
from lfbullet.version import __version__
from lfbullet.world.stack_checks import world_warnings

TIMING_KEYS = ("wall_time_s", "real_time_factor", "cpu_ms_per_tick")


def version_string() -> str:
    """Package version with the git commit when run from a checkout, e.g. 0.1.0+g1a2b3c."""
    try:
        sha = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"],
            cwd=Path(__file__).resolve().parent,
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return __version__
    return f"{__version__}+g{sha}" if sha else __version__


def build_results(result: RunResult, parameters: dict[str, Any]) -> dict[str, Any]:
    """The results.json document of a run."""
    world, traj = result.world, result.trajectory
    robots = {r.name: metrics.robot_metrics(world, traj, i) for i, r in enumerate(world.robots)}
    for name, entry in robots.items():
        budget = result.budgets[name]
        if budget.get("iterations"):
            entry["planner"] = budget
        if result.agent_status[name] != "ok":
            entry["status"] = result.agent_status[name]
    rtf = result.sim_time_s / result.wall_time_s if result.wall_time_s > 0 else None
    return {
        "world": world.name,
        "seed": result.seed,
        "version": version_string(),
        "completed": result.completed,
        "interrupted": result.interrupted,
        "stop_reason": result.stop_reason,
        "sim_time_s": round(result.sim_time_s, 6),
        "wall_time_s": round(result.wall_time_s, 3),
        "real_time_factor": round(rtf, 2) if rtf is not None else None,
        "parameters": parameters,
        "team": metrics.team_metrics(world, traj, robots),
        "robots": robots,
        "radio": result.radio,
        "contacts": [asdict(c) for c in traj.contacts],
        "faults": fault_log(world.faults),
        # set-ups that load but are likely slips, then what agents noted while running
        "warnings": [*world_warnings(world), *result.warnings],
    }


def json_text(document: Any) -> str:
    """Indented JSON with every NaN or infinity written as null (a bare NaN is not JSON)."""
    return json.dumps(_finite(document), indent=2, allow_nan=False) + "\n"


def _finite(value: Any) -> Any:
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {key: _finite(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [_finite(item) for item in value]
    return value


def atomic_write(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` via a unique temp file in the same folder and a rename."""
    write_text_atomic(path, text)


def write_csv(path: Path, header: Sequence[str], rows: Iterable[Sequence[Any]]) -> None:
    """Write a CSV table atomically (studies' outputs and the like)."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(rows)
    atomic_write(path, buffer.getvalue())


def trajectory_csv(result: RunResult) -> str:
    """One row per control tick and robot: t, true pose, estimated pose, command, mode, and
    (when the world logs rays) ``ring_m``: the ranges of the ring scan taken that tick,
    space-separated in ray order (empty when none was taken)."""
    traj = result.trajectory
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(
        [
            "t",
            "robot",
            "x",
            "y",
            "yaw",
            "est_x",
            "est_y",
            "est_yaw",
            "wheel_left",
            "wheel_right",
            "mode",
            *(["ring_m"] if traj.ring is not None else []),
        ]
    )
    names = [r.name for r in result.world.robots]
    for k, t in enumerate(traj.t):
        modes = traj.modes[k]  # one row of the mode log per tick (it decodes a row per lookup)
        for i, name in enumerate(names):
            values = np.concatenate([traj.pose[k, i], traj.estimate[k, i], traj.wheels[k, i]])
            cells = ["" if np.isnan(v) else f"{v:.6f}" for v in values]
            ring = [] if traj.ring is None else [_ranges(traj.ring[k, i])]
            writer.writerow([f"{t:.4f}", name, *cells, modes[i], *ring])
    return buffer.getvalue()


def _ranges(row: np.ndarray) -> str:
    return " ".join(f"{r:.4f}" for r in row[~np.isnan(row)])


def write_run(out_dir: Path, result: RunResult, parameters: dict[str, Any]) -> dict[str, Any]:
    """Write trajectory.csv then results.json (last, so its presence means the run is saved)."""
    document = build_results(result, parameters)
    atomic_write(out_dir / "trajectory.csv", trajectory_csv(result))
    atomic_write(out_dir / "results.json", json_text(document))
    return document
