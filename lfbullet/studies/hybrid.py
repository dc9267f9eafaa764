"""The hybrid-formation study (docs/hybrid.md): leader-following alone, potential field alone,
the hybrid and the hybrid with online PSO, in the paper's scene with and without the leader
failing mid-way, over many seeds, beside the paper's 100 % success, 120 s and path length 202.

Every (world, variant, seed) run goes through :func:`lfbullet.system.parallel.evaluate`. Output
(``runs/study_hybrid/``): ``runs.csv`` (one row per run), ``table.md`` (per world and variant:
success rate, time to goal, path length, formation error, collisions by kind, the paper's
fitness with a 95 % interval, and for the failure world the virtual leader's delay and the
formation's recovery time).
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from lfbullet.metrics.mission import COLLISION_KINDS
from lfbullet.results.document import build_results, write_csv
from lfbullet.simulation.loop import Simulation
from lfbullet.studies.hybrid_metrics import recovery_time, seed_fitness, team_error
from lfbullet.studies.statistics import interval95
from lfbullet.studies.summary import StudySummary
from lfbullet.system.parallel import evaluate
from lfbullet.world import load_world
from lfbullet.world.spec import WorldSpec

REPO = Path(__file__).resolve().parents[2]
WORLDS = ("hybrid_formation", "hybrid_formation_leader_failure")
VARIANTS = ("leader_following", "potential_field", "hybrid", "hybrid_pso", "paper_only")
PAPER = {"success_pct": 100.0, "time_s": 120.0, "path_length": 202.0}  # units of 202 not given
# A smoke run's sim seconds per cell (under 20 s of CPU in all): the failure world runs past
# its leader's motor failure at 15 s.
QUICK_S = {"hybrid_formation": 5.0, "hybrid_formation_leader_failure": 15.5}
FAILING = frozenset({"motor_failure", "robot_removed"})
LEADS = ("lead", "at_goal")


@dataclasses.dataclass(frozen=True)
class Task:
    world: WorldSpec
    variant: str
    seed: int


def variant_world(world: WorldSpec, variant: str, seed: int) -> WorldSpec:
    """``world`` with every hybrid_formation role set to ``variant`` and root seed ``seed``.
    ``paper_only``: the hybrid with the safety barrier off, no vortex, no wait_gain, no
    detours and no standing for a silent mate (``hold_s`` 0) — the paper's leader-following +
    saturated field + speed-up + virtual leader."""
    agents = {}
    for role, spec in world.agents.items():
        params = spec.params
        if spec.stack == "hybrid_formation":
            paper = variant == "paper_only"
            strategy = "hybrid" if variant.startswith("hybrid") or paper else variant
            pso = dataclasses.replace(params.pso, enabled=variant == "hybrid_pso")
            params = dataclasses.replace(params, strategy=strategy, pso=pso)
            if paper:  # the paper's components alone: none of the product's additions
                barrier = dataclasses.replace(params.barrier, enabled=False)
                team = dataclasses.replace(params.team, hold_s=0.0)
                params = dataclasses.replace(
                    params,
                    barrier=barrier,
                    team=team,
                    vortex_share=0.0,
                    wait_gain=0.0,
                    detour=False,
                    reform_s=0.0,
                    reassign=False,
                )
        agents[role] = dataclasses.replace(spec, params=params)
    return dataclasses.replace(world, agents=agents, seed=seed)


def run_task(task: Task) -> dict[str, Any]:
    """One run and its study row."""
    world = variant_world(task.world, task.variant, task.seed)
    sim = Simulation(world)
    start = time.perf_counter()
    try:
        result = sim.run()
    finally:
        sim.close()
    doc = build_results(result, {})
    traj, names = result.trajectory, [r.name for r in world.robots]
    dt = 1.0 / world.sim.control_hz
    fault = min((f.start_s for f in world.faults if f.kind in FAILING), default=math.inf)
    blackouts = [f for f in world.faults if f.kind == "radio_blackout"]
    disturbed = min([fault, *(f.start_s for f in blackouts)])
    failed = {f.robot for f in world.faults if f.kind in FAILING}
    working = np.ones((len(traj.t), len(names)), dtype=bool)
    for f in world.faults:
        if f.kind in FAILING:
            hit = [i for i, n in enumerate(names) if f.robot in (None, n)]
            working[np.ix_(traj.t >= f.start_s - 1e-9, hit)] = False
    offsets = world.formation.offsets if world.formation else {}
    slots = np.array([offsets.get(n, (0.0, 0.0)) for n in names], dtype=float)
    error = team_error(traj.pose[:, :, :2], slots, working, _tip(world, traj.modes, traj.t, fault))
    team = doc["team"]
    success = bool(team.get("success"))
    time_s = team.get("time_to_goal_s", result.sim_time_s)
    arrived = [
        n for n in names if doc["robots"][n].get("time_to_goal_s") == team.get("time_to_goal_s")
    ]
    row: dict[str, Any] = {
        "world": world.name,
        "variant": task.variant,
        "seed": task.seed,
        "success": success,
        "time_s": round(float(time_s), 3),
        "path_length_m": doc["robots"][arrived[0]]["path_length_m"] if success else math.nan,
        "path_ratio": _path_ratio(world, doc, arrived[0]) if success else math.nan,
        "formation_error_m": round(float(np.mean(error)), 5),
        "fitness": round(
            seed_fitness(
                float(time_s) if success else world.sim.duration_s, dt, team["collisions"]
            ),
            2,
        ),
        "wall_s": round(time.perf_counter() - start, 1),
        "pso_iterations": sum(
            doc["robots"][n].get("planner", {}).get("iterations", 0) for n in names
        ),
    }
    for kind in COLLISION_KINDS:
        row[f"collisions_{kind}"] = team["collisions"][kind]
    modes = np.array(traj.modes, dtype=object)[:-1]  # the last row is the end marker
    changes = (modes[1:] != modes[:-1]).sum(axis=0)
    keep = [i for i, n in enumerate(names) if n not in failed and None not in failed]
    row["max_mode_changes"] = int(changes[keep].max()) if keep else 0  # working robots
    if math.isfinite(fault):
        k = next((k for k, m in enumerate(traj.modes) if "virtual" in m), None)
        row["virtual_delay_s"] = round(float(traj.t[k]) - fault, 3) if k is not None else math.inf
    if math.isfinite(disturbed):
        recovery, before = recovery_time(traj.t, error, disturbed, dt)
        row["recovery_s"] = round(recovery, 3)
        row["formation_error_before_m"] = round(before, 5)
    if blackouts:
        back = max(f.end_s if f.end_s is not None else math.inf for f in blackouts)
        alive = working[: len(modes)]
        leaders = (np.isin(modes, LEADS) & alive).sum(axis=1)
        row["leader_settle_s"] = round(settle_time(traj.t[: len(modes)], leaders, back), 3)
    return row


def _tip(world: WorldSpec, modes: Any, t: np.ndarray, fault: float) -> int | None:
    """The robot whose slot a re-forming team takes as its tip — the one leading just before
    the first failure — or None if the team does not re-form (no failure, or ``reassign``
    off: the study's error is then against the robots' own slots)."""
    reform = any(
        a.stack == "hybrid_formation" and a.params.strategy == "hybrid" and a.params.reassign
        for a in world.agents.values()
    )
    if not (reform and math.isfinite(fault)):
        return None
    k = max(0, int(np.searchsorted(t, fault - 1e-9)) - 1)
    leading = [i for i, m in enumerate(modes[k]) if m == "lead"]
    return leading[0] if leading else None


def settle_time(t: np.ndarray, leaders: np.ndarray, back_s: float) -> float:
    """Seconds after ``back_s`` (the radio back) from which exactly one working robot leads on
    every tick to the run's end; 0 if the run ended first, inf if never."""
    after = np.flatnonzero(t >= back_s - 1e-9)
    if not len(after):
        return 0.0
    wrong = after[leaders[after] != 1]
    if not len(wrong):
        return 0.0
    last = int(wrong[-1])
    return math.inf if last + 1 >= len(t) else float(t[last + 1] - back_s)


def _path_ratio(world: WorldSpec, doc: dict[str, Any], name: str) -> float:
    """The path of robot ``name`` over the straight line from its start to the goal."""
    robot = next(r for r in world.robots if r.name == name)
    goal = world.goal.position if world.goal is not None else (0.0, 0.0)
    straight = math.hypot(goal[0] - robot.pose.x, goal[1] - robot.pose.y)
    return round(float(doc["robots"][name]["path_length_m"]) / max(straight, 1e-9), 4)


COLUMNS = (
    "world",
    "variant",
    "seed",
    "success",
    "time_s",
    "path_length_m",
    "path_ratio",
    "formation_error_m",
    *(f"collisions_{k}" for k in COLLISION_KINDS),
    "fitness",
    "pso_iterations",
    "wall_s",
    "virtual_delay_s",
    "recovery_s",
    "formation_error_before_m",
    "max_mode_changes",
    "leader_settle_s",
    "scenario",
)


def mean_cell(values: list[float], digits: int = 1) -> str:
    mean, half = interval95(values)
    if math.isnan(mean):
        return "–"
    return f"{mean:.{digits}f}" + ("" if math.isnan(half) else f" ± {half:.{digits}f}")


def _recovered(cell: list[dict[str, Any]], within_s: float = 10.0) -> str:
    """How many runs' formation error was back (see recovery_time) within ``within_s``."""
    times = [t for r in cell if isinstance(t := r.get("recovery_s"), float) and not math.isnan(t)]
    if not times:
        return "–"
    back = sum(t <= within_s for t in times)
    return f"{back}/{len(times)} within {within_s:g} s (median {np.median(times):.1f})"


def load_rows(path: Path) -> list[dict[str, Any]]:
    """The rows of a study's runs.csv, typed as :func:`run_task` returns them."""
    import csv

    def typed(key: str, text: str) -> Any:
        if key in ("world", "variant", "scenario") or text == "":
            return text if text != "" else math.nan
        if key == "success":
            return text == "True"
        ints = key in ("seed", "max_mode_changes") or key.startswith("collisions_")
        return int(text) if ints else float(text)

    with path.open(encoding="utf-8") as handle:
        return [{k: typed(k, v) for k, v in row.items()} for row in csv.DictReader(handle)]


def table(rows: list[dict[str, Any]]) -> str:
    """The study's markdown table: one line per world and variant, the paper's figures first."""
    head = (
        "| world | variant | runs | success % | time s | path m | path / straight line | "
        "formation error m | "
        "collisions robot / obstacle / wall / moving | fitness | virtual delay s | "
        "formation back |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n"
        f"| paper (Fig. 3) | hybrid + online PSO | – | {PAPER['success_pct']:.0f} | "
        f"{PAPER['time_s']:.0f} (scene not given) | {PAPER['path_length']:.0f} (no unit) "
        "| – | – | – | – | – | – |\n"
    )
    lines = []
    for world in WORLDS:
        for variant in VARIANTS:
            cell = [r for r in rows if r["world"] == world and r["variant"] == variant]
            if not cell:
                continue
            ok = [r for r in cell if r["success"]]
            collisions = " / ".join(
                f"{np.mean([r[f'collisions_{k}'] for r in cell]):.2f}"
                for k in ("robot", "obstacle", "wall", "moving_obstacle")
            )
            lines.append(
                f"| {world} | {variant} | {len(cell)} | {100.0 * len(ok) / len(cell):.0f} | "
                f"{mean_cell([r['time_s'] for r in ok])} | "
                f"{mean_cell([r['path_length_m'] for r in ok], 2)} | "
                f"{mean_cell([r.get('path_ratio', math.nan) for r in ok], 2)} | "
                f"{mean_cell([r['formation_error_m'] for r in cell], 3)} | {collisions} | "
                f"{mean_cell([r['fitness'] for r in cell], 0)} | "
                f"{mean_cell([r.get('virtual_delay_s', math.nan) for r in cell], 2)} | "
                f"{_recovered(cell)} |"
            )
    return head + "\n".join(lines) + "\n" + pso_gain(rows)


def pso_gain(rows: list[dict[str, Any]]) -> str:
    """Per world: the fitness change online PSO brings over fixed parameters, seed by seed."""
    out = []
    for world in WORLDS:
        fixed = {
            r["seed"]: r["fitness"] for r in rows if (r["world"], r["variant"]) == (world, "hybrid")
        }
        tuned = {
            r["seed"]: r["fitness"]
            for r in rows
            if (r["world"], r["variant"]) == (world, "hybrid_pso")
        }
        seeds = sorted(fixed.keys() & tuned.keys())
        if len(seeds) < 2:
            continue
        change = [tuned[s] - fixed[s] for s in seeds]
        mean, half = interval95(change)
        lower = sum(c < 0 for c in change)
        out.append(
            f"\nOnline PSO against fixed parameters, {world}: fitness {mean:+.0f} ± {half:.0f} "
            f"(paired over {len(seeds)} seeds, 95 % interval; lower in {lower})."
        )
    return "".join(out) + ("\n" if out else "")


# Cells in the order they run: the acceptance comparisons first, so a study cut short still
# answers them (runs.csv and table.md are rewritten after every cell).
ORDER = (
    ("hybrid_formation", "hybrid"),
    ("hybrid_formation_leader_failure", "hybrid"),
    ("hybrid_formation_leader_failure", "leader_following"),
    ("hybrid_formation", "hybrid_pso"),
    ("hybrid_formation", "leader_following"),
    ("hybrid_formation", "potential_field"),
    ("hybrid_formation_leader_failure", "potential_field"),
    ("hybrid_formation_leader_failure", "hybrid_pso"),
    ("hybrid_formation_leader_failure", "paper_only"),
    ("hybrid_formation", "paper_only"),
)


def run(
    out: Path,
    seeds: int = 20,
    backend: str = "process",
    workers: int | None = 2,
    worlds: tuple[str, ...] = WORLDS,
    variants: tuple[str, ...] = VARIANTS,
    quick: bool = False,
) -> StudySummary:
    """Run the study cell by cell, rewriting ``runs.csv`` and ``table.md`` under ``out`` after
    each; the table at the end. ``quick``: one short seed per cell (:data:`QUICK_S`; a smoke
    run)."""
    specs = {w: load_world(REPO / "worlds" / f"{w}.yaml") for w in worlds}
    if quick:
        seeds = 1
        specs = {
            w: dataclasses.replace(
                spec, sim=dataclasses.replace(spec.sim, duration_s=QUICK_S.get(w, 10.0))
            )
            for w, spec in specs.items()
        }
    rows: list[dict[str, Any]] = []
    saved = (out / "runs.csv", out / "table.md")
    for world, variant in [(w, v) for w, v in ORDER if w in worlds and v in variants]:
        tasks = [Task(specs[world], variant, s) for s in range(seeds)]
        rows += evaluate(
            run_task,
            tasks,
            backend=backend,  # type: ignore[arg-type]
            workers=workers,
            progress=f"study_hybrid {world} {variant}",
            describe=lambda t: f"{t.world.name} {t.variant} seed {t.seed}",
        )
        save_rows(rows, COLUMNS, table, *saved)
    return StudySummary(table(rows), saved)


def save_rows(
    rows: list[dict[str, Any]],
    columns: tuple[str, ...],
    render: Callable[[list[dict[str, Any]]], str],
    csv_path: Path,
    table_path: Path,
) -> None:
    """Rewrite the study's CSV and its table from every row so far (after each cell, so a study
    cut short keeps what it ran)."""
    write_csv(csv_path, columns, ([r.get(c, "") for c in columns] for r in rows))
    table_path.write_text(render(rows), encoding="utf-8")


def remake_table(out: Path) -> StudySummary:
    """Rewrite ``table.md`` under ``out`` from the ``runs.csv`` a (maybe cut short) study left."""
    text = table(load_rows(out / "runs.csv"))
    (out / "table.md").write_text(text, encoding="utf-8")
    return StudySummary(text, (out / "table.md",))
