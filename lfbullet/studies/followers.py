"""Follower safety: who touched whom, and how well the followers held formation.

Every world with a formation follower runs for each seed (and, where the leader plans its route,
for each planner variant and cost mode asked for) through :func:`lfbullet.system.parallel.evaluate`.
A follower's contacts are split by what it touched — a static obstacle or wall, a moving
obstacle, the leader, another follower, another robot — because the acceptance of the follower
work differs by kind: never a static obstacle or a team mate, no mover in the moving worlds. Its
formation error is the distance from its slot in the leader's frame
(:mod:`lfbullet.metrics.mission`).

Output (``out/``): ``runs.csv`` (one row per run and robot), ``contacts.csv`` (one row per
contact episode, with time and place, to trace a failure) and ``table.md`` (one row per world,
planner and cost mode; with ``baseline``, an earlier ``runs.csv``, the formation error's change
against it and whether it is inside the bound).
"""

from __future__ import annotations

import csv
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from lfbullet.results.document import build_results, write_csv
from lfbullet.simulation.loop import Simulation
from lfbullet.studies.planner_setup import configured
from lfbullet.studies.planner_tables import cell_text
from lfbullet.studies.summary import StudySummary
from lfbullet.system.files import bundled_worlds
from lfbullet.system.parallel import Backend, evaluate
from lfbullet.world import load_world
from lfbullet.world.spec import WorldSpec

FOLLOWER_STACK = "formation_follower"
CONTACT_KINDS = ("static", "mover", "leader", "follower", "robot")
ERROR_BOUND = 0.20  # formation error may rise at most 20 % over the baseline
OWN = "own"  # the world file's own planner or cost mode
NONE = "–"  # the planner and cost columns of a world whose leader plans no route

COLUMNS = (
    "world",
    "planner",
    "cost",
    "seed",
    "robot",
    "role",
    "team_success",
    "time_to_goal_s",
    *(f"contacts_{k}" for k in CONTACT_KINDS),
    "formation_error_mean_m",
    "formation_error_max_m",
    "min_clearance_m",
)
CONTACT_COLUMNS = ("world", "planner", "cost", "seed", "t_s", "robot", "touched", "x", "y")


@dataclass(frozen=True)
class FollowerRun:
    """One run: the world file, the leader's planner and cost mode (or ``own``) and the seed."""

    world: str
    planner: str
    cost: str
    seed: int


def has_followers(world: WorldSpec) -> bool:
    return any(spec.stack == FOLLOWER_STACK for spec in world.agents.values())


def route_planner(world: WorldSpec) -> tuple[str, str] | None:
    """The (planner, cost) of the world's route-planning stack; None when no stack plans one."""
    for spec in world.agents.values():
        if hasattr(spec.params, "planner"):
            return spec.params.planner, spec.params.cost
    return None


def follower_worlds() -> dict[str, Path]:
    """The bundled worlds that have a formation follower, by name."""
    return {name: p for name, p in bundled_worlds().items() if has_followers(load_world(p))}


def tasks_for(
    worlds: dict[str, Path], seeds: int, planners: Sequence[str], costs: Sequence[str]
) -> list[FollowerRun]:
    """Every world × seed, × planners × costs where the world's leader plans a route (``own``:
    the world file's value)."""
    out = []
    for path in worlds.values():
        own = route_planner(load_world(path))
        if own is None:
            variants = [(NONE, NONE)]
        else:
            variants = [
                (own[0] if p == OWN else p, own[1] if c == OWN else c)
                for p in planners
                for c in costs
            ]
        out += [
            FollowerRun(str(path), p, c, s)
            for p, c in dict.fromkeys(variants)
            for s in range(seeds)
        ]
    return out


def touched(world: WorldSpec, robot: int, kind: str, other: int) -> str:
    """What robot ``robot`` touched, as one of CONTACT_KINDS (robots by the other's role)."""
    if kind in ("obstacle", "wall"):
        return "static"
    if kind == "moving_obstacle":
        return "mover"
    role = world.robots[other].role
    return role if role in ("leader", "follower") else "robot"


def run_one(task: FollowerRun) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """One run: its rows of COLUMNS (one per robot) and of CONTACT_COLUMNS (one per robot and
    contact episode; a robot–robot contact is listed for both robots)."""
    world = load_world(task.world, task.seed)
    if task.planner != NONE:
        world = configured(world, task.planner, task.cost)
    with Simulation(world) as sim:
        result = sim.run()
    doc = build_results(result, {})
    key = {"world": world.name, "planner": task.planner, "cost": task.cost, "seed": task.seed}
    counts = [dict.fromkeys(CONTACT_KINDS, 0) for _ in world.robots]
    contacts = []
    for c in result.trajectory.contacts:
        pairs = [(c.robot, c.other)] + ([(c.other, c.robot)] if c.kind == "robot" else [])
        for index, other in pairs:
            what = touched(world, index, c.kind, other)
            counts[index][what] += 1
            place = {"x": round(c.xy[0], 3), "y": round(c.xy[1], 3)}
            name = world.robots[index].name
            contacts.append({**key, "t_s": round(c.t, 3), "robot": name, "touched": what, **place})
    rows = []
    for i, robot in enumerate(world.robots):
        entry = doc["robots"][robot.name]
        error = entry.get("formation_error_m", {})
        rows.append(
            {
                **key,
                "robot": robot.name,
                "role": robot.role,
                "team_success": doc["team"].get("success", ""),
                "time_to_goal_s": doc["team"].get("time_to_goal_s", ""),
                **{f"contacts_{k}": v for k, v in counts[i].items()},
                "formation_error_mean_m": error.get("mean", ""),
                "formation_error_max_m": error.get("max", ""),
                "min_clearance_m": entry["min_clearance_m"],
            }
        )
    return rows, contacts


Cell = tuple[str, str, str]
"""(world, planner, cost)."""


def _cells(rows: Sequence[dict[str, Any]]) -> dict[Cell, list[dict[str, Any]]]:
    cells: dict[Cell, list[dict[str, Any]]] = {}
    for r in rows:
        cells.setdefault((r["world"], r["planner"], r["cost"]), []).append(r)
    return cells


def _followers(rows: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    return [r for r in rows if r["role"] == "follower"]


NAN = float("nan")


def mean_formation_error(rows: Sequence[dict[str, Any]]) -> float:
    """Mean over the followers and seeds of each follower's mean formation error (m)."""
    values = [float(e) for r in _followers(rows) if (e := r["formation_error_mean_m"]) != ""]
    return float(np.mean(values)) if values else NAN


def read_rows(path: Path) -> list[dict[str, Any]]:
    """A runs.csv written by this study (numbers stay text; the readers convert)."""
    with path.open(newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def table(rows: Sequence[dict[str, Any]], baseline: Sequence[dict[str, Any]] = ()) -> str:
    """table.md: per world, planner and cost, the followers' contacts by kind and formation
    error (against ``baseline`` rows when given)."""
    before = {cell: mean_formation_error(r) for cell, r in _cells(baseline).items()}
    head = "| world | planner | cost | runs | team success | "
    head += " | ".join(f"{k} contacts" for k in CONTACT_KINDS) + " | formation error (m) |"
    if before:
        head += f" baseline (m) | change | within +{ERROR_BOUND:.0%} |"
    out = [
        "# Follower safety",
        "",
        "Contacts are episodes (a touch that lasts counts once) of the followers only; the "
        "leader's own contacts are the route planner's study. Formation error: mean over the "
        "followers and seeds of the distance from the slot (m).",
        "",
        head,
        "|---|---|---|" + "---:|" * (head.count("|") - 4),
    ]
    for (world, planner, cost), cell in sorted(_cells(rows).items()):
        followers = _followers(cell)
        seeds = {r["seed"] for r in cell}
        outcomes = [str(r["team_success"]) == "True" for r in cell if r["role"] == "leader"]
        outcomes = outcomes if any(r["team_success"] != "" for r in cell) else []
        hits = [sum(int(r[f"contacts_{k}"]) for r in followers) for k in CONTACT_KINDS]
        error = mean_formation_error(cell)
        success = float(np.mean(outcomes)) if outcomes else NAN
        line = f"| {world} | {planner} | {cost} | {len(seeds)} | {cell_text(success)} | "
        line += " | ".join(str(h) for h in hits) + f" | {cell_text(error, 4)} |"
        if before:
            base = before.get((world, planner, cost), NAN)
            change = error / base - 1.0
            ok = "–" if change != change else ("yes" if change <= ERROR_BOUND else "NO")
            line += (
                f" {cell_text(base, 4)} | {'–' if change != change else f'{change:+.0%}'} | {ok} |"
            )
        out.append(line)
    return "\n".join(out) + "\n"


def main(
    out: Path,
    worlds: dict[str, Path],
    seeds: int,
    planners: Sequence[str] = (OWN,),
    costs: Sequence[str] = (OWN,),
    backend: Backend = "process",
    workers: int | None = 2,
    baseline: Path | None = None,
) -> StudySummary:
    """Run the study into ``out``: table.md's text and the files written."""
    tasks = tasks_for(worlds, seeds, planners, costs)
    runs = evaluate(run_one, tasks, backend, workers, progress="study_followers")
    rows = [row for result, _ in runs for row in result]
    contacts = [c for _, result in runs for c in result]
    out.mkdir(parents=True, exist_ok=True)
    write_csv(out / "runs.csv", COLUMNS, ([r[c] for c in COLUMNS] for r in rows))
    write_csv(
        out / "contacts.csv", CONTACT_COLUMNS, ([c[k] for k in CONTACT_COLUMNS] for c in contacts)
    )
    text = table(rows, read_rows(baseline) if baseline else ())
    (out / "table.md").write_text(text, encoding="utf-8")
    return StudySummary(text, (out / "runs.csv", out / "contacts.csv", out / "table.md"))
