"""Write a run's results.json and trajectory.csv atomically (docs/architecture.md §6, contract)."""

from __future__ import annotations

import csv
import io
import json
import math
import subprocess
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from lfbullet.metrics import mission as metrics
from lfbullet.sim.faults import fault_log
from lfbullet.simulation.outcome import RunResult
from lfbullet.system.files import write_chunks_atomic, write_text_atomic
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
    entries = metrics.all_robot_metrics(world, traj)
    robots = {r.name: entry for r, entry in zip(world.robots, entries, strict=True)}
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


_COLUMNS: tuple[str, ...] = ("t", "robot", "x", "y", "yaw", "est_x", "est_y", "est_yaw")
_COLUMNS += ("wheel_left", "wheel_right", "mode")


def trajectory_csv(result: RunResult) -> str:
    """One row per control tick and robot: t, true pose, estimated pose, command, mode, and
    (when the world logs rays) ``ring_m``: the ranges of the ring scan taken that tick,
    space-separated in ray order (empty when none was taken)."""
    return "".join(trajectory_csv_chunks(result))


def trajectory_csv_chunks(result: RunResult, ticks: int = 64) -> Iterator[str]:
    """:func:`trajectory_csv`'s text in pieces of ``ticks`` ticks, so writing it never holds
    more than a piece (the file of 1000 robots × 600 s is about 1 GB).

    Each tick's rows are one %-format over the tick's numbers (every number written as
    ``f"{v:.6f}"`` would write it, a NaN as an empty cell): the row layout is made once per
    pattern of empty cells and reused while the pattern holds."""
    traj = result.trajectory
    ring = traj.ring is not None
    yield ",".join([*_COLUMNS, *(["ring_m"] if ring else [])]) + "\n"
    plain = [r.name for r in result.world.robots]
    names = [name.replace("%", "%%") for name in plain]
    layout: tuple[bytes, str] | None = None
    for start in range(0, len(traj.t), ticks):
        stop = min(start + ticks, len(traj.t))
        values = np.concatenate(
            [traj.pose[start:stop], traj.estimate[start:stop], traj.wheels[start:stop]], axis=2
        )
        missing = np.isnan(values)
        text = []
        for k in range(stop - start):
            modes = traj.modes[start + k]  # one row of the mode log (it decodes a row per lookup)
            t = f"{traj.t[start + k]:.4f}"
            if ring:
                assert traj.ring is not None
                rows = [
                    [t, name, *_cells(v), mode, _ranges(r)]
                    for name, v, mode, r in zip(
                        plain, values[k], modes, traj.ring[start + k], strict=True
                    )
                ]
                text.append(_csv_rows(rows))
                continue
            if any(_QUOTED & set(mode) for mode in set(modes)):  # csv would quote it
                rows = [
                    [t, name, *_cells(v), mode]
                    for name, v, mode in zip(plain, values[k], modes, strict=True)
                ]
                text.append(_csv_rows(rows))
                continue
            key = missing[k].tobytes()
            if layout is None or layout[0] != key:
                layout = (key, _row_format(names, missing[k]))
            cells = values[k][~missing[k]].tolist()
            args: list[object] = []
            per_row = np.count_nonzero(~missing[k], axis=1).tolist()
            at = 0
            for mode, count in zip(modes, per_row, strict=True):
                args.append(t)
                args.extend(cells[at : at + count])
                args.append(mode)
                at += count
            text.append(layout[1] % tuple(args))
        yield "".join(text)


_QUOTED = set(',"\r\n')


def _row_format(names: list[str], missing: np.ndarray) -> str:
    """The %-format of one tick's rows: t, name, the cells present (``%.6f``), mode."""
    rows = []
    for name, row in zip(names, missing.tolist(), strict=True):
        cells = ",".join("" if gap else "%.6f" for gap in row)
        rows.append(f"%s,{name},{cells},%s\n")
    return "".join(rows)


def _cells(values: np.ndarray) -> list[str]:
    return ["" if np.isnan(v) else f"{v:.6f}" for v in values]


def _csv_rows(rows: list[list[object]]) -> str:
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="\n").writerows(rows)
    return buffer.getvalue()


def _ranges(row: np.ndarray) -> str:
    return " ".join(f"{r:.4f}" for r in row[~np.isnan(row)])


def write_run(out_dir: Path, result: RunResult, parameters: dict[str, Any]) -> dict[str, Any]:
    """Write trajectory.csv then results.json (last, so its presence means the run is saved)."""
    document = build_results(result, parameters)
    write_chunks_atomic(out_dir / "trajectory.csv", trajectory_csv_chunks(result))
    atomic_write(out_dir / "results.json", json_text(document))
    return document
