"""Tutuko et al. 2019's comparison of OPSO, GPSO and DPSO route planning for a leader–follower team.

Every bundled Tutuko et al. 2019 world × {opso, gpso, gpso_inertia, dpso} × cost mode {geodesic,
paper, global (known static map); optionally global_sensed} × seeds runs through
:func:`lfbullet.system.parallel.evaluate`; the first seed of each cell is run with tracemalloc to
measure the per-tick peak memory, and the leader planner's fixed state (the arrays it keeps
between ticks) is read off every run. The paper-local and global modes use the paper's 50
particles, geodesic the world's swarm. GPSO appears twice: Krohling's (2004) inertia-free
Gaussian swarm and the Gaussian swarm with inertia the paper describes.

Iterations are counted as the paper's Table I counts them, per planning event: in the global
mode an event is one route search (up to 1000 iterations, ended by convergence), in the geodesic
and paper modes every tick is a planning event of ``iterations_per_tick`` iterations, whose
iterations to convergence come from the frozen-problem probes
(:mod:`lfbullet.studies.planner_claims`).

Output (``runs/study_planners/``): ``runs.csv`` (one row per run and robot), ``table.md`` (one
block in the layout of the paper's Table I per cost mode, its figures beside ours, which of the
paper's claims each mode reproduces, the paper's other claims, then one row per world, planner
and mode), ``sweep.csv`` / the sweep table (swarm sizes 10–50, §IV-C, geodesic cost) and
``panels/<cost>_<world>.png`` (the variants side by side, top-down).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from lfbullet.planning.astar import shortest_path_length
from lfbullet.planning.route import RoutePlanner
from lfbullet.results.document import build_results, write_csv
from lfbullet.simulation.loop import Simulation
from lfbullet.simulation.outcome import RunOptions
from lfbullet.studies import planner_claims as claims
from lfbullet.studies.planner_setup import (
    COSTS,
    GLOBAL_ITERATIONS_PER_TICK,
    PAPER_PARTICLES,
    PLANNERS,
    REPO,
    STATIC,
    SWEEP_SIZES,
    SWEEP_WORLDS,
    WORLDS,
    configured,
)
from lfbullet.studies.planner_tables import (
    BLOCKS,
    _modes,
    per_world,
    ratio_table,
    sweep_table,
    table_i,
)
from lfbullet.system.parallel import Backend, evaluate
from lfbullet.world import load_world
from lfbullet.world.spec import WorldSpec

COLUMNS = (
    "world",
    "cost",
    "planner",
    "particles",
    "seed",
    "robot",
    "role",
    "success",
    "reached_goal",
    "time_to_goal_s",
    "planner_iterations",
    "iterations_per_tick",
    "plan_events",
    "event_iterations",
    "event_convergence",
    "state_kb",
    "path_length_m",
    "shortest_m",
    "path_ratio",
    "smoothness_rad_per_m",
    "collisions_obstacle",
    "collisions_wall",
    "collisions_robot",
    "collisions_moving_obstacle",
    "peak_memory_kb",
    "cpu_ms_per_tick",
    "status",
)


def leader_shortest_path(world: WorldSpec) -> float | None:
    """The A* yardstick from the leader's start into the goal disc (None: no goal or no path)."""
    if world.goal is None:
        return None
    leader = next((r for r in world.robots if r.role == "leader"), world.robots[0])
    start = (leader.pose.x, leader.pose.y)
    return shortest_path_length(
        world.arena, world.obstacles, start, world.goal.position, world.goal.tolerance
    )


Task = tuple[str, str, str, int, int | None, bool]
"""(world, planner, cost, seed, particles or None, trace memory)."""


def run_one(task: Task) -> list[dict[str, Any]]:
    """One run: rows of COLUMNS, one per robot (planner columns taken from the leader)."""
    name, planner, cost, seed, particles, trace = task
    if particles is None and cost != "geodesic":
        particles = PAPER_PARTICLES
    world = configured(load_world(REPO / "worlds" / f"{name}.yaml", seed), planner, cost, particles)
    leader_index = next(i for i, r in enumerate(world.robots) if r.role == "leader")
    with Simulation(world, RunOptions(trace_memory=trace)) as sim:
        result = sim.run()
        route = getattr(sim.agents[leader_index], "planner", None)
    events: int | str = ""
    per_event: float | str = ""
    converged: float | str = ""
    state_kb: float | str = ""
    if isinstance(route, RoutePlanner):
        state_kb = round(route.state_bytes() / 1024.0, 1)
        if route.route_cost is not None:
            events = route.events.started
            if route.events.ended:
                per_event, converged = (round(v, 1) for v in route.events.per_event())
    leader_params = world.agents[world.robots[leader_index].role].params
    doc = build_results(result, {"planner": planner})
    shortest = leader_shortest_path(world)
    leader_entry = next(e for e in doc["robots"].values() if e["role"] == "leader")
    iterations = leader_entry.get("planner", {}).get("iterations", 0)
    rows = []
    for robot, e in doc["robots"].items():
        budget = result.budgets[robot]
        length = e["path_length_m"]
        rows.append(
            {
                "world": name,
                "cost": cost,
                "planner": planner,
                "particles": particles or world.agents["leader"].params.particles,
                "seed": seed,
                "robot": robot,
                "role": e["role"],
                "success": doc["team"].get("success", False),
                "reached_goal": e.get("reached_goal", False),
                "time_to_goal_s": e.get("time_to_goal_s", ""),
                "planner_iterations": iterations,
                "iterations_per_tick": getattr(leader_params, "iterations_per_tick", ""),
                "plan_events": events,
                "event_iterations": per_event,
                "event_convergence": converged,
                "state_kb": state_kb if e["role"] == "leader" else "",
                "path_length_m": length,
                "shortest_m": round(shortest, 4) if shortest else "",
                "path_ratio": round(length / shortest, 4) if shortest else "",
                "smoothness_rad_per_m": e["smoothness_rad_per_m"],
                **{f"collisions_{k}": v for k, v in e["collisions"].items()},
                "peak_memory_kb": budget.get("peak_memory_kb", "") if trace else "",
                "cpu_ms_per_tick": budget.get("cpu_ms_per_tick", ""),
                "status": e.get("status", "ok"),
            }
        )
    return rows


def panels(
    out: Path, seed: int, costs: tuple[str, ...] = COSTS, worlds: tuple[str, ...] = WORLDS
) -> None:
    """The variants side by side, top-down, one seed per world and cost mode (re-run, cheap)."""
    from lfbullet.render.panels import side_by_side
    from lfbullet.render.topdown import topdown
    from lfbullet.render.video import save_png

    (out / "panels").mkdir(parents=True, exist_ok=True)
    for cost in costs:
        for name in worlds:
            images = []
            for planner in PLANNERS:
                world = configured(
                    load_world(REPO / "worlds" / f"{name}.yaml", seed), planner, cost
                )
                with Simulation(world) as sim:
                    result = sim.run()
                images.append(topdown(world, result.trajectory, planner, long_side_px=600))
            save_png(
                out / "panels" / f"{cost}_{name}.png",
                side_by_side(
                    images, [p.upper() for p in PLANNERS], title=f"{name}, {cost}, seed {seed}"
                ),
            )


def main(
    out: Path,
    seeds: int = 10,
    workers: int = 2,
    sweep_seeds: int = 3,
    probe_seeds: int = 2,
    with_panels: bool = True,
    backend: Backend = "process",
    worlds: tuple[str, ...] = WORLDS,
    costs: tuple[str, ...] = COSTS,
    planners: tuple[str, ...] = PLANNERS,
    trace_memory: bool = True,
) -> str:
    """The whole study over ``worlds`` (default: all of Table I's) and cost modes (``costs``,
    COSTS and optionally global_sensed); memory is traced on seed 0 unless ``trace_memory`` is
    False (a smoke run); returns table.md's text."""

    out.mkdir(parents=True, exist_ok=True)
    tasks: list[Task] = [
        (w, p, c, s, None, trace_memory and s == 0)
        for w in worlds
        for c in costs
        for p in planners
        for s in range(seeds)
    ]
    runs = evaluate(run_one, tasks, backend, workers, progress="study_planners runs")
    rows = [row for result in runs for row in result]
    write_csv(out / "runs.csv", COLUMNS, ([r.get(c, "") for c in COLUMNS] for r in rows))
    sweep: list[Task] = [
        (w, p, "geodesic", s, n, False)
        for w in SWEEP_WORLDS
        for p in PLANNERS
        for n in SWEEP_SIZES
        for s in range(sweep_seeds)
    ]
    swept = evaluate(run_one, sweep, backend, workers, progress="study_planners sweep")
    sweep_rows = [row for result in swept for row in result]
    write_csv(out / "sweep.csv", COLUMNS, ([r.get(c, "") for c in COLUMNS] for r in sweep_rows))
    # Per-tick modes are probed on frozen tick problems; a global event counts its own.
    local = tuple(c for c in costs if not c.startswith("global"))
    probes = claims.probe_all(worlds, local, probe_seeds, workers, backend) if local else []
    table_worlds = tuple(w for ws in BLOCKS.values() for w in ws)
    text = "\n".join(
        [
            "# OPSO / GPSO / DPSO route planning for a leader–follower pair (Tutuko et al. 2019)",
            "",
            f"{seeds} seeds per world, planner and cost mode; per-tick memory measured with "
            "tracemalloc on seed 0 of each; paper figures in parentheses. GPSO is Krohling's "
            "(2004) inertia-free Gaussian swarm, GPSO_INERTIA the Gaussian swarm with inertia "
            "the paper describes; both are set beside the paper's GPSO column. Swarm: "
            f"{PAPER_PARTICLES} particles in the paper and global modes, the world's in "
            f"geodesic; global runs {GLOBAL_ITERATIONS_PER_TICK} iterations a tick on the "
            "known static map (global_sensed: on the sensed obstacle memory).",
            "",
            *(table_i(rows, cost, probes) for cost in _modes(rows)),
            claims.claims_by_mode(rows, probes, _modes(rows), table_worlds, STATIC),
            claims.claims_table(rows, probes, STATIC),
            ratio_table(rows, worlds),
            per_world(rows, worlds),
            sweep_table(sweep_rows) if sweep_rows else "",
        ]
    )
    (out / "table.md").write_text(text)
    if with_panels:
        panels(out, 0, worlds=worlds)
    return text
