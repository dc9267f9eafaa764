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

import numpy as np

from lfbullet.planning.astar import shortest_path_length
from lfbullet.planning.route import RoutePlanner
from lfbullet.results.document import build_results, write_csv
from lfbullet.simulation.loop import Simulation
from lfbullet.simulation.outcome import RunOptions
from lfbullet.studies import planner_claims as claims
from lfbullet.studies.planner_setup import (
    COSTS,
    GLOBAL_ITERATIONS_PER_TICK,
    GLOBAL_SENSED,
    PAPER_PARTICLES,
    PLANNERS,
    REPO,
    configured,
)
from lfbullet.system.parallel import Backend, evaluate
from lfbullet.world import load_world
from lfbullet.world.spec import WorldSpec

WORLDS = (
    "static_simple",
    "rectangular_room",
    "cluttered_1",
    "cluttered_2",
    "u_trap",
    "moving_1",
    "moving_2",
    "moving_3",
    "moving_4",
    "static_and_moving",
    "dense_clutter",
    "deep_u",
)
STATIC = (*WORLDS[:5], "dense_clutter", "deep_u")
SWEEP_SIZES = (10, 20, 30, 40, 50)
SWEEP_WORLDS = ("cluttered_2", "u_trap")

# Tutuko et al. 2019 Table I: (block, planner) -> (leader, follower) for resource kB, time s,
# iterations.
PAPER_TABLE_I = {
    ("moving", "opso"): {"kb": (28.6, 28.8), "time": (23.32, 23.32), "iters": (1032, 1032)},
    ("moving", "gpso"): {"kb": (21.7, 21.8), "time": (16.84, 16.84), "iters": (771, 771)},
    ("moving", "dpso"): {"kb": (16.8, 17.0), "time": (14.94, 14.94), "iters": (599, 599)},
    ("static_and_moving", "opso"): {
        "kb": (28.7, 28.6),
        "time": (81.42, 81.42),
        "iters": (1035, 1035),
    },
    ("static_and_moving", "gpso"): {"kb": (22.0, 21.2), "time": (74.0, 74.0), "iters": (760, 771)},
    ("static_and_moving", "dpso"): {"kb": (20.1, 21.1), "time": (20.6, 20.6), "iters": (718, 718)},
}
PAPER_COLUMN = {"gpso_inertia": "gpso"}  # both Gaussian variants are set beside the paper's GPSO
BLOCKS = {
    "moving": ("moving_1", "moving_2", "moving_3", "moving_4"),
    "static_and_moving": ("static_and_moving",),
}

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


def _mean(rows: list[dict[str, Any]], key: str, only_success: bool = False) -> float:
    values = [
        float(r[key]) for r in rows if r[key] != "" and (r["reached_goal"] or not only_success)
    ]
    return float(np.mean(values)) if values else float("nan")


def _cell(rows: list[dict[str, Any]]) -> dict[str, float]:
    return {
        "success": float(np.mean([bool(r["success"]) for r in rows])) if rows else float("nan"),
        "time": _mean(rows, "time_to_goal_s", True),
        "iters": _mean(rows, "planner_iterations", True),
        "length": _mean(rows, "path_length_m", True),
        "ratio": _mean(rows, "path_ratio", True),
        "smooth": _mean(rows, "smoothness_rad_per_m", True),
        "static_hits": float(
            sum(int(r["collisions_obstacle"]) + int(r["collisions_wall"]) for r in rows)
        ),
        "moving_hits": float(sum(int(r["collisions_moving_obstacle"]) for r in rows)),
        "robot_hits": float(sum(int(r["collisions_robot"]) for r in rows)),
        "kb": _mean(rows, "peak_memory_kb"),
        "cpu": _mean(rows, "cpu_ms_per_tick"),
        "state": _mean(rows, "state_kb"),
        "events": _mean(rows, "plan_events", True),
        "per_event": _mean(rows, "event_iterations", True),
        "converged": _mean(rows, "event_convergence", True),
        "per_tick": _mean(rows, "iterations_per_tick"),
    }


def _probe_median(
    probes: list[dict[str, Any]], worlds: tuple[str, ...], cost: str, p: str
) -> float:
    """Median iterations to converge of the frozen per-tick problems (NaN: none converged)."""
    its = [
        r["iterations"]
        for r in probes
        if r["world"] in worlds
        and r["cost"] == cost
        and r["planner"] == p
        and r["iterations"] is not None
    ]
    return float(np.median(its)) if its else float("nan")


def _data_cell(cell: dict[str, float], probe: float, cost: str) -> str:
    """Iterations per planning event / to convergence: a global event, or one tick's search."""
    if cost.startswith("global"):
        per_event, converged = cell["per_event"], cell["converged"]
    else:
        per_event, converged = cell["per_tick"], probe
    if per_event != per_event:
        return "–"
    return f"{per_event:.0f} / {cell_text(converged, 0)}"


def cell_text(x: float, digits: int = 2) -> str:
    """A table cell: x to ``digits`` decimals, a dash for NaN (no data)."""
    return "–" if x != x else f"{x:.{digits}f}"


def _select(rows: list[dict[str, Any]], **match: Any) -> list[dict[str, Any]]:
    """Rows whose columns equal ``match`` (``world`` may be a tuple of worlds)."""
    out = []
    for r in rows:
        ok = True
        for key, value in match.items():
            ok &= r[key] in value if isinstance(value, tuple) else r[key] == value
        if ok:
            out.append(r)
    return out


def table_i(
    rows: list[dict[str, Any]], cost: str, probes: list[dict[str, Any]] | None = None
) -> str:
    """Markdown in the layout of Tutuko et al. 2019 Table I for one cost mode, with theirs.

    Data is iterations per planning event / iterations to convergence (the paper's "Data
    (iteration)" beside it); the run's total iterations and planning events are rows of their
    own. Resource is the per-tick peak (tracemalloc), State the arrays the leader's planner keeps.
    """
    out = [f"## Table I layout, cost: {cost} — ours (paper)", ""]
    for block, worlds in BLOCKS.items():
        if not _select(rows, world=worlds, cost=cost):
            continue
        out += [
            f"### {block.replace('_', ' ')} obstacles ({', '.join(worlds)})",
            "",
            "| | "
            + " | ".join(f"{p.upper()} leader | {p.upper()} follower" for p in PLANNERS)
            + " |",
            "|---|" + "---:|" * (2 * len(PLANNERS)),
        ]
        cells = {
            (p, role): _cell(_select(rows, world=worlds, cost=cost, planner=p, role=role))
            for p in PLANNERS
            for role in ("leader", "follower")
        }
        probe = {p: _probe_median(probes or [], worlds, cost, p) for p in PLANNERS}
        for label, key, digits in (
            ("Resource (kB per tick)", "kb", 1),
            ("State (kB, leader planner)", "state", 0),
            ("Time (s)", "time", 2),
            ("Data (iterations per planning event / to convergence)", "iters", 0),
            ("Planning events per run", "events", 1),
            ("Iterations per run", "run_iters", 0),
            ("Success rate", "success", 2),
            ("Static hits", "static_hits", 0),
            ("Moving-obstacle hits", "moving_hits", 0),
        ):
            line = f"| {label} |"
            for p in PLANNERS:
                paper = PAPER_TABLE_I[(block, PAPER_COLUMN.get(p, p))].get(key)
                for i, role in enumerate(("leader", "follower")):
                    c = cells[(p, role)]
                    if key == "iters":
                        ours = _data_cell(c, probe[p], cost) if role == "leader" else "–"
                    elif key == "run_iters":
                        ours = cell_text(c["iters"], 0) if role == "leader" else "–"
                    elif key in ("state", "events"):
                        ours = cell_text(c[key], digits) if role == "leader" else "–"
                    else:
                        ours = cell_text(c[key], digits)
                    line += f" {ours} ({paper[i]}) |" if paper else f" {ours} |"
            out.append(line)
        out.append("")
    return "\n".join(out)


MODES = (*COSTS, GLOBAL_SENSED)


def _modes(rows: list[dict[str, Any]]) -> tuple[str, ...]:
    present = {r["cost"] for r in rows}
    return tuple(m for m in MODES if m in present)


def ratio_table(rows: list[dict[str, Any]], worlds: tuple[str, ...]) -> str:
    """Leader successes / runs and the range of path / A* shortest, per world, mode, variant."""
    out = [
        "## Leader success and path / A* shortest",
        "",
        "Each cell: runs at the goal / runs, then the range (mean) of the leader's path over A*'s "
        "shortest path among them.",
        "",
        "| world | cost | " + " | ".join(PLANNERS) + " |",
        "|---|---|" + "---:|" * len(PLANNERS),
    ]
    for w in worlds:
        for cost in _modes(rows):
            cells = []
            for p in PLANNERS:
                picked = _select(rows, world=w, cost=cost, planner=p, role="leader")
                if not picked:
                    cells.append("–")
                    continue
                ok = [float(r["path_ratio"]) for r in picked if r["success"] and r["path_ratio"]]
                cell = f"{len(ok)}/{len(picked)}"
                if ok:
                    cell += f", {min(ok):.3f}–{max(ok):.3f} ({np.mean(ok):.3f})"
                cells.append(cell)
            if any(c != "–" for c in cells):
                out.append(f"| {w} | {cost} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def per_world(rows: list[dict[str, Any]], worlds: tuple[str, ...] = WORLDS) -> str:
    head = (
        "| world | cost | planner | role | success | time (s) | iterations | events | per event "
        "| path (m) | path/shortest | smoothness (rad/m) | static hits | moving hits | robot hits "
        "| peak kB/tick | state kB | ms/tick |"
    )
    out = ["## Per world", "", head, "|---|---|---|---|" + "---:|" * 14]
    for w in worlds:
        for cost in _modes(rows):
            for p in PLANNERS:
                for role in ("leader", "follower"):
                    c = _cell(_select(rows, world=w, cost=cost, planner=p, role=role))
                    if c["success"] != c["success"]:
                        continue
                    values = [w, cost, p, role, cell_text(c["success"]), cell_text(c["time"])]
                    values += [
                        cell_text(c["iters"], 0),
                        cell_text(c["events"], 1),
                        cell_text(c["per_event"], 0),
                        cell_text(c["length"]),
                        cell_text(c["ratio"], 3),
                    ]
                    values += [cell_text(c["smooth"])]
                    values += [f"{c[k]:.0f}" for k in ("static_hits", "moving_hits", "robot_hits")]
                    values += [cell_text(c["kb"], 1), cell_text(c["state"], 0)]
                    values += [cell_text(c["cpu"])]
                    out.append("| " + " | ".join(values) + " |")
    return "\n".join(out) + "\n"


def sweep_table(rows: list[dict[str, Any]]) -> str:
    out = [
        "## Swarm size sweep (§IV-C), leader, cost: geodesic",
        "",
        "| world | planner | particles | success | time (s) | iterations | path/shortest |",
        "|---|---|---:|---:|---:|---:|---:|",
    ]
    for w in SWEEP_WORLDS:
        for p in PLANNERS:
            for n in SWEEP_SIZES:
                c = _cell(_select(rows, world=w, planner=p, particles=n, role="leader"))
                values = [
                    w,
                    p,
                    str(n),
                    cell_text(c["success"]),
                    cell_text(c["time"]),
                    cell_text(c["iters"], 0),
                ]
                out.append("| " + " | ".join([*values, cell_text(c["ratio"], 3)]) + " |")
    return "\n".join(out) + "\n"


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
