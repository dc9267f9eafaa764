"""Read a finished run directory back: its world, trajectory and results (for re-rendering).

A run directory (docs/architecture.md §6) holds results.json, trajectory.csv and world.yaml. The
CSV has no
moving-obstacle columns: their centres are recomputed from the world's waypoint paths, which is
exactly how the simulation moved them.
"""

from __future__ import annotations

import csv
import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from lfbullet.sim.paths import obstacle_paths
from lfbullet.simulation.recorder import Contact, Trajectory
from lfbullet.system.files import UnreadableFile, read_limited_text
from lfbullet.world import load_world
from lfbullet.world.spec import WorldSpec

RESULTS_LIMIT_BYTES = 1 << 28  # a results.json is read only up to this size


@dataclass(frozen=True)
class RecordedRun:
    world: WorldSpec
    trajectory: Trajectory
    results: dict[str, Any]

    @property
    def planner(self) -> str | None:
        return self.results.get("parameters", {}).get("planner")


def _float(cell: str) -> float:
    return float(cell) if cell else float("nan")


def read_trajectory(path: Path, world: WorldSpec, contacts: list[dict[str, Any]]) -> Trajectory:
    """A :class:`Trajectory` from a run's trajectory.csv (one row per tick and robot)."""
    with path.open(encoding="utf-8", newline="") as handle:
        rows = list(csv.DictReader(handle))
    n = len(world.robots)
    if not rows or len(rows) % n:
        raise ValueError(f"{path}: expected a multiple of {n} rows (one per robot per tick)")
    columns = ("x", "y", "yaw", "est_x", "est_y", "est_yaw", "wheel_left", "wheel_right")
    values = np.array([[_float(row[c]) for c in columns] for row in rows]).reshape(-1, n, 8)
    t = np.array([float(row["t"]) for row in rows[::n]])
    modes = [[row["mode"] for row in rows[k : k + n]] for k in range(0, len(rows), n)]
    paths = obstacle_paths(world.obstacles)
    moving = np.array([[p.position(float(s)) for p in paths] for s in t]).reshape(len(t), -1, 2)
    return Trajectory(
        ring=_ring_log(rows, n) if "ring_m" in rows[0] else None,
        t=t,
        pose=values[:, :, 0:3],
        estimate=values[:, :, 3:6],
        wheels=values[:, :, 6:8],
        modes=modes,
        moving=moving,
        contacts=tuple(
            Contact(t=c["t"], robot=c["robot"], kind=c["kind"], other=c["other"], xy=tuple(c["xy"]))
            for c in contacts
        ),
    )


def _ring_log(rows: list[dict[str, str]], n: int) -> np.ndarray:
    """(T, N, R) ranges from the ``ring_m`` cells, NaN-padded (see results.trajectory_csv)."""
    scans = [np.array(row["ring_m"].split(), dtype=np.float32) for row in rows]
    width = max((len(s) for s in scans), default=0)
    log = np.full((len(rows), width), np.nan, np.float32)
    for k, scan in enumerate(scans):
        log[k, : len(scan)] = scan
    return log.reshape(-1, n, width)


def load_run(run_dir: str | Path) -> RecordedRun:
    """The world (with the run's seed), trajectory and results.json of ``run_dir``.

    Raises FileNotFoundError naming the missing file, WorldError for a bad world.yaml, or
    ValueError naming results.json or trajectory.csv when one is damaged (one line).
    """
    run_dir = Path(run_dir)
    for name in ("results.json", "trajectory.csv", "world.yaml"):
        if not (run_dir / name).is_file():
            raise FileNotFoundError(f"{run_dir}: not a run directory (no {name})")
    results = read_results(run_dir / "results.json")
    seed = results.get("seed")
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int) or seed < 0):
        raise ValueError(f"{run_dir / 'results.json'}: seed: not a non-negative integer: {seed!r}")
    world = load_world(run_dir / "world.yaml", seed_override=seed)
    parameters = results.get("parameters")
    duration = parameters.get("duration_s") if isinstance(parameters, dict) else None
    if isinstance(duration, int | float) and not isinstance(duration, bool) and duration > 0:
        world = dataclasses.replace(world, sim=dataclasses.replace(world.sim, duration_s=duration))
    path = run_dir / "trajectory.csv"
    try:
        contacts = results.get("contacts", [])
        traj = read_trajectory(path, world, contacts if isinstance(contacts, list) else [])
    except (KeyError, IndexError, TypeError, ValueError) as exc:
        message = str(exc) if str(exc).startswith(str(path)) else f"{path}: damaged ({exc!r})"
        raise ValueError(message) from None
    return RecordedRun(world, traj, results)


def read_results(path: Path) -> dict[str, Any]:
    """results.json as a dict; ValueError naming the file when it is not a JSON object."""
    try:
        results = json.loads(read_limited_text(path, RESULTS_LIMIT_BYTES))
    except UnreadableFile as exc:
        raise ValueError(f"{path}: {exc}") from None
    except json.JSONDecodeError as exc:
        raise ValueError(
            f"{path}: not valid JSON ({exc.msg} at line {exc.lineno}, column {exc.colno})"
        ) from None
    if not isinstance(results, dict):
        raise ValueError(f"{path}: not a results document (a JSON object)")
    return results
