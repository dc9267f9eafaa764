"""Tutuko et al. 2019 Table III / Fig. 9 / Fig. 10: the tuned controllers compared.

Table III: every controller's step responses (x, y, θ) in the two step worlds, over seeds that
each draw a fresh start error (follower) or waypoint (leader), so the tuned controllers are
measured away from the one case they were tuned on. Fig. 10: leader–follower runs on route-planner
worlds with DPSO only (the planner's own heading driving, proportional follower) and with
Fuzzy-DPSO (tuned fuzzy leader driving and follower), compared by collisions, time to goal and
clearance kept.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any

import numpy as np

from lfbullet.metrics.mission import robot_metrics, team_metrics
from lfbullet.metrics.step_response import normalised, step_metrics
from lfbullet.render.plots import Series, save_plot
from lfbullet.render.topdown import topdown
from lfbullet.render.video import save_png
from lfbullet.simulation.loop import Simulation
from lfbullet.studies.fuzzy import (
    ROOT,
    TARGETS,
    step_world,
    tuned_file,
    with_start_error,
    with_waypoint,
)
from lfbullet.system.parallel import Backend, evaluate
from lfbullet.tuning.problem import step_responses
from lfbullet.world.spec import WorldSpec

# Row name -> (controller, tuned file kind or None for the untuned parameters).
CONTROLLERS = {
    "default proportional": ("proportional", None),
    "untuned fuzzy": ("fuzzy", None),
    "DPSO proportional": ("proportional", "proportional"),
    "Fuzzy-DPSO": ("fuzzy", "fuzzy"),
}
AXES = ("x", "y", "theta")
# Tutuko et al. 2019 Table III (rise s, overshoot %, settling s) for x, y, θ; None: "Oscillation".
PAPER_TABLE_III = {
    "No-Controller": ((0.37, 0.37, 0.37), (18, 10, 28), (None, None, None)),
    "DPSO": ((0.27, 0.27, 0.27), (2, 2, 4), (0.4, 0.4, 0.6)),
    "Fuzzy-DPSO": ((0.12, 0.12, 0.2), (2, 2, 3), (0.18, 0.18, 0.54)),
}
FIG10_WORLDS = ("static_simple", "cluttered_1", "cluttered_2", "u_trap")


def with_controller(world: WorldSpec, role: str, controller: str, tuned: str | None) -> WorldSpec:
    """``world`` with ``role`` running ``controller`` (and ``tuned_file`` ``tuned``)."""
    spec = world.agents[role]
    params = dataclasses.replace(spec.params, controller=controller, tuned_file=tuned)
    agents = {**world.agents, role: dataclasses.replace(spec, params=params)}
    return dataclasses.replace(world, agents=agents)


def scenario(target: str, seed: int) -> WorldSpec:
    """The target's step world with a start error (follower) or waypoint (leader) drawn from
    ``seed``; the world's root seed is ``seed`` too."""
    world = dataclasses.replace(step_world(target), seed=seed)
    rng = np.random.default_rng([seed, 7])
    sign = rng.choice([-1.0, 1.0], size=3)
    if target == "follower":
        error = sign * rng.uniform([0.04, 0.03, 0.2], [0.08, 0.05, 0.4])
        return with_start_error(world, tuple(float(e) for e in error))
    return with_waypoint(world, rng.uniform(0.15, 0.25), sign[0] * rng.uniform(0.3, 0.8))


def _step_task(task: tuple[WorldSpec, str]) -> dict[str, Any]:
    world, robot = task
    with Simulation(world) as sim:
        result = sim.run()
    out: dict[str, Any] = {"collisions": len(result.trajectory.contacts)}
    for axis, (t, y, target) in step_responses(result, robot).items():
        out[axis] = step_metrics(t, y, target).as_dict()
        out[axis + "_curve"] = (t, normalised(y, target))
    return out


def table_iii(
    target: str,
    seeds: list[int],
    duration_s: float | None = None,
    backend: Backend = "process",
    workers: int | None = None,
) -> dict[str, list[dict[str, Any]]]:
    """Per controller row, the per-seed step results of the target's robot; ``duration_s``
    (None: the step world's) lengthens the record so slow tails can settle inside it."""
    _, role, robot = TARGETS[target]
    tasks, rows = [], []
    for name, (controller, kind) in CONTROLLERS.items():
        tuned = None if kind is None else str(tuned_file(target, kind).relative_to(ROOT))
        for seed in seeds:
            world = with_controller(scenario(target, seed), role, controller, tuned)
            if duration_s is not None:
                sim = dataclasses.replace(world.sim, duration_s=duration_s)
                world = dataclasses.replace(world, sim=sim)
            tasks.append((world, robot))
            rows.append(name)
    results = evaluate(
        _step_task, tasks, backend, workers, progress=f"Table III, {target} step world"
    )
    table: dict[str, list[dict[str, Any]]] = {name: [] for name in CONTROLLERS}
    for name, r in zip(rows, results, strict=True):
        table[name].append(r)
    return table


def _mean(values: list[float]) -> tuple[float, int]:
    """Mean over the defined values and how many were undefined (NaN)."""
    ok = [v for v in values if not math.isnan(v)]
    return (float(np.mean(ok)) if ok else math.nan), len(values) - len(ok)


def summarise(table: dict[str, list[dict[str, Any]]]) -> dict[str, dict[str, Any]]:
    """Mean rise / overshoot / settling per controller and axis (undefined counts beside)."""
    out = {}
    for name, runs in table.items():
        entry: dict[str, Any] = {"collisions": sum(r["collisions"] for r in runs)}
        for axis in AXES:
            for key in ("rise_time_s", "overshoot_pct", "settling_time_s"):
                mean, undefined = _mean([r[axis][key] for r in runs])
                entry[f"{axis}.{key}"] = mean
                entry[f"{axis}.{key}.undefined"] = undefined
        out[name] = entry
    return out


def acceptance(table: dict[str, list[dict[str, Any]]]) -> dict[str, Any]:
    """Per axis and baseline: seeds where Fuzzy-DPSO is faster to rise and to settle, and where
    its overshoot is no worse (within 0.5 percentage points); NaN counts as worst."""
    fuzzy = table["Fuzzy-DPSO"]
    out: dict[str, Any] = {}
    worst = math.inf
    for base in ("untuned fuzzy", "DPSO proportional"):
        for axis in AXES:
            counts = {"rise": 0, "settling": 0, "overshoot": 0}
            for f, b in zip(fuzzy, table[base], strict=True):
                fv = {k: (worst if math.isnan(v) else v) for k, v in f[axis].items()}
                bv = {k: (worst if math.isnan(v) else v) for k, v in b[axis].items()}
                counts["rise"] += fv["rise_time_s"] < bv["rise_time_s"]
                counts["settling"] += fv["settling_time_s"] < bv["settling_time_s"]
                counts["overshoot"] += fv["overshoot_pct"] <= bv["overshoot_pct"] + 0.5
            out[f"vs {base} / {axis}"] = counts
    return out


def plot_responses(
    target: str, table: dict[str, list[dict[str, Any]]], out: Path, seed: int
) -> list[Path]:
    """Fig. 9 like: normalised x, y, θ responses of every controller on the first seed,
    ``seed`` (named in the title)."""
    paths = []
    for axis in AXES:
        series = [Series(name, *runs[0][axis + "_curve"]) for name, runs in table.items()]
        path = out / f"step_{target}_{axis}.png"
        save_plot(
            path,
            series,
            title=f"{target} step response, {axis} (normalised), seed {seed}",
            xlabel="t [s]",
            ylabel="s(t)",
        )
        paths.append(path)
    return paths


def _fig10_task(task: tuple[WorldSpec, str, str]) -> dict[str, Any]:
    world, mode, png = task
    with Simulation(world) as sim:
        result = sim.run()
    traj = result.trajectory
    robots = {r.name: robot_metrics(world, traj, i) for i, r in enumerate(world.robots)}
    team = team_metrics(world, traj, robots)
    save_png(png, topdown(world, traj, planner=f"{mode}"))
    return {
        "world": world.name,
        "mode": mode,
        "seed": world.seed,
        "success": team.get("success"),
        "time_to_goal_s": team.get("time_to_goal_s"),
        "collisions": sum(team["collisions"].values()),
        "min_clearance_m": min(r["min_clearance_m"] for r in robots.values()),
        "leader_min_clearance_m": robots[world.robots[0].name]["min_clearance_m"],
        "formation_error_mean_m": next(
            (r["formation_error_m"]["mean"] for r in robots.values() if "formation_error_m" in r),
            None,
        ),
        "sim_time_s": result.sim_time_s,
        "wall_time_s": round(result.wall_time_s, 1),
    }


def fuzzy_dpso_world(world: WorldSpec) -> WorldSpec:
    """The world with the tuned fuzzy leader driving and tuned fuzzy followers."""
    for role, target in (("leader", "leader"), ("follower", "follower")):
        if role in world.agents:
            tuned = str(tuned_file(target, "fuzzy").relative_to(ROOT))
            world = with_controller(world, role, "fuzzy", tuned)
    return world


def fig10(
    worlds: tuple[str, ...],
    seeds: list[int],
    out: Path,
    backend: Backend = "process",
    workers: int | None = None,
    duration_s: float | None = None,
) -> list[dict[str, Any]]:
    """DPSO only vs Fuzzy-DPSO on route-planner worlds: one row per world, mode and seed;
    ``duration_s`` cuts every run short (None: the worlds' own)."""
    from lfbullet.world import load_world

    tasks = []
    for name in worlds:
        for seed in seeds:
            base = load_world(ROOT / "worlds" / f"{name}.yaml", seed_override=seed)
            if duration_s is not None:
                sim = dataclasses.replace(base.sim, duration_s=duration_s)
                base = dataclasses.replace(base, sim=sim)
            for mode, world in (("DPSO", base), ("Fuzzy-DPSO", fuzzy_dpso_world(base))):
                png = out / f"fig10_{name}_{mode}_s{seed}.png"
                tasks.append((world, mode, str(png)))
    return evaluate(_fig10_task, tasks, backend, workers, progress="Fig. 10")


def fig10_summary(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Per world and mode over its seeds: successes, total collisions, mean time to goal and
    mean minimum clearance (team, leader)."""
    out = []
    for key in dict.fromkeys((r["world"], r["mode"]) for r in rows):
        mine = [r for r in rows if (r["world"], r["mode"]) == key]
        times = [r["time_to_goal_s"] for r in mine if r["time_to_goal_s"] is not None]
        out.append(
            {
                "world": key[0],
                "mode": key[1],
                "runs": len(mine),
                "successes": sum(bool(r["success"]) for r in mine),
                "collisions": sum(r["collisions"] for r in mine),
                "time_to_goal_s": float(np.mean(times)) if times else math.nan,
                "min_clearance_m": float(np.mean([r["min_clearance_m"] for r in mine])),
                "leader_min_clearance_m": float(
                    np.mean([r["leader_min_clearance_m"] for r in mine])
                ),
            }
        )
    return out
