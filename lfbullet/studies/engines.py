"""Kinematic against dynamic engine on the bundled worlds: success, collisions, path length.

Each world runs once per engine with its own seed; the table gives, per robot, whether it reached
the goal (the leader's success decides the run), its collisions by kind and its path length on
both engines with the relative difference. Used for the fidelity table of docs/kinematic.md.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

from lfbullet.metrics import robot_metrics
from lfbullet.parallel import evaluate
from lfbullet.results import write_csv
from lfbullet.simulation import Simulation
from lfbullet.studies.planners import WORLDS  # the route-planner reproduction's worlds
from lfbullet.studies.summary import StudySummary
from lfbullet.world import load_world

ENGINES = ("dynamic", "kinematic")
PATH_AGREEMENT_PCT = 3.0  # the fidelity target of docs/kinematic.md


def run_one(task: tuple[str, str]) -> list[dict[str, Any]]:
    """Per-robot metrics of one world on one engine."""
    path, engine = task
    world = load_world(path)
    world = dataclasses.replace(world, sim=dataclasses.replace(world.sim, engine=engine))
    with Simulation(world) as sim:
        result = sim.run()
    rows = []
    for i, robot in enumerate(world.robots):
        m = robot_metrics(world, result.trajectory, i)
        rows.append(
            {
                "world": world.name,
                "engine": engine,
                "robot": robot.name,
                "reached_goal": m["reached_goal"],
                "collisions": sum(m["collisions"].values()),
                "path_length_m": m["path_length_m"],
                "stop": result.stop_reason,
            }
        )
    return rows


def compare(worlds_dir: Path, backend: str, workers: int | None) -> list[dict[str, Any]]:
    """One row per (world, robot): both engines' outcome and the path-length difference."""
    tasks = [(str(worlds_dir / f"{w}.yaml"), e) for w in WORLDS for e in ENGINES]
    results = evaluate(run_one, tasks, backend, workers, progress="engines")
    by_task = dict(zip(tasks, results, strict=True))
    table = []
    for w in WORLDS:
        dyn, kin = (by_task[(str(worlds_dir / f"{w}.yaml"), e)] for e in ENGINES)
        for d, k in zip(dyn, kin, strict=True):
            table.append(
                {
                    "world": w,
                    "robot": d["robot"],
                    "success_dynamic": d["reached_goal"],
                    "success_kinematic": k["reached_goal"],
                    "collisions_dynamic": d["collisions"],
                    "collisions_kinematic": k["collisions"],
                    "path_dynamic_m": d["path_length_m"],
                    "path_kinematic_m": k["path_length_m"],
                    "path_diff_pct": 100.0 * (k["path_length_m"] / d["path_length_m"] - 1.0),
                }
            )
    return table


def markdown(table: list[dict[str, Any]]) -> str:
    """The comparison as the markdown table of BENCHMARKS.md."""
    rows = [
        "| world | robot | success dyn / kin | collisions dyn / kin | path dyn m | path kin m "
        "| diff |",
        "|---|---|---|---|---:|---:|---:|",
    ]
    for r in table:
        rows.append(
            f"| {r['world']} | {r['robot']} | {r['success_dynamic']} / {r['success_kinematic']} | "
            f"{r['collisions_dynamic']} / {r['collisions_kinematic']} | {r['path_dynamic_m']:.3f} "
            f"| {r['path_kinematic_m']:.3f} | {r['path_diff_pct']:+.1f} % |"
        )
    return "\n".join(rows)


def agree(table: list[dict[str, Any]], path_pct: float = PATH_AGREEMENT_PCT) -> bool:
    """Every robot: the same success and collisions on both engines, path within ``path_pct``."""
    return all(
        abs(r["path_diff_pct"]) <= path_pct
        and r["success_dynamic"] == r["success_kinematic"]
        and r["collisions_dynamic"] == r["collisions_kinematic"]
        for r in table
    )


def run(worlds_dir: Path, out: Path, backend: str, workers: int | None) -> StudySummary:
    """Compare the engines on the worlds in ``worlds_dir``; write the table to ``out`` (CSV)."""
    table = compare(worlds_dir, backend, workers)
    out.parent.mkdir(parents=True, exist_ok=True)
    write_csv(out, list(table[0]), ([r[k] for k in table[0]] for r in table))
    verdict = (
        f"all robots agree (success, collisions, path within {PATH_AGREEMENT_PCT:g} %): "
        f"{agree(table)}"
    )
    return StudySummary(f"{markdown(table)}\n\n{verdict}", (out,))
