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
from pathlib import Path
from typing import Any

import numpy as np

from lfbullet.metrics.mission import COLLISION_KINDS
from lfbullet.results.document import build_results, write_csv
from lfbullet.simulation.loop import Simulation
from lfbullet.studies.hybrid_metrics import recovery_time, seed_fitness, shape_error
from lfbullet.studies.statistics import interval95
from lfbullet.studies.summary import StudySummary
from lfbullet.system.parallel import evaluate
from lfbullet.world import load_world
from lfbullet.world.spec import WorldSpec

REPO = Path(__file__).resolve().parents[2]
WORLDS = ("hybrid_formation", "hybrid_formation_leader_failure")
VARIANTS = ("leader_following", "potential_field", "hybrid", "hybrid_pso")
PAPER = {"success_pct": 100.0, "time_s": 120.0, "path_length": 202.0}  # units of 202 not given
FAILING = frozenset({"motor_failure", "robot_removed"})


@dataclasses.dataclass(frozen=True)
class Task:
    world: WorldSpec
    variant: str
    seed: int


def variant_world(world: WorldSpec, variant: str, seed: int) -> WorldSpec:
    """``world`` with every hybrid_formation role set to ``variant`` and root seed ``seed``."""
    agents = {}
    for role, spec in world.agents.items():
        params = spec.params
        if spec.stack == "hybrid_formation":
            strategy = "hybrid" if variant.startswith("hybrid") else variant
            pso = dataclasses.replace(params.pso, enabled=variant == "hybrid_pso")
            params = dataclasses.replace(params, strategy=strategy, pso=pso)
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
    failed = {f.robot for f in world.faults if f.kind in FAILING}
    working = np.ones((len(traj.t), len(names)), dtype=bool)
    for i, name in enumerate(names):
        if name in failed or None in failed:
            working[traj.t >= fault, i] = False
    offsets = world.formation.offsets if world.formation else {}
    slots = np.array([offsets.get(n, (0.0, 0.0)) for n in names], dtype=float)
    error = shape_error(traj.pose[:, :, :2], slots, working)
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
    if math.isfinite(fault):
        k = next((k for k, m in enumerate(traj.modes) if "virtual" in m), None)
        row["virtual_delay_s"] = round(float(traj.t[k]) - fault, 3) if k is not None else math.inf
        recovery, before = recovery_time(traj.t, error, fault, dt)
        row["recovery_s"] = round(recovery, 3)
        row["formation_error_before_m"] = round(before, 5)
    return row


COLUMNS = (
    "world",
    "variant",
    "seed",
    "success",
    "time_s",
    "path_length_m",
    "formation_error_m",
    *(f"collisions_{k}" for k in COLLISION_KINDS),
    "fitness",
    "pso_iterations",
    "wall_s",
    "virtual_delay_s",
    "recovery_s",
    "formation_error_before_m",
)


def _cell(values: list[float], digits: int = 1) -> str:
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
        if key in ("world", "variant") or text == "":
            return text if text != "" else math.nan
        if key == "success":
            return text == "True"
        return int(text) if key == "seed" or key.startswith("collisions_") else float(text)

    with path.open(encoding="utf-8") as handle:
        return [{k: typed(k, v) for k, v in row.items()} for row in csv.DictReader(handle)]


def table(rows: list[dict[str, Any]]) -> str:
    """The study's markdown table: one line per world and variant, the paper's figures first."""
    head = (
        "| world | variant | runs | success % | time s | path m | formation error m | "
        "collisions robot / obstacle / wall / moving | fitness | virtual delay s | "
        "formation back |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n"
        f"| paper (Fig. 3) | hybrid + online PSO | – | {PAPER['success_pct']:.0f} | "
        f"{PAPER['time_s']:.0f} | {PAPER['path_length']:.0f} (units not given) "
        "| – | – | – | – | – |\n"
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
                f"{_cell([r['time_s'] for r in ok])} | "
                f"{_cell([r['path_length_m'] for r in ok], 2)} | "
                f"{_cell([r['formation_error_m'] for r in cell], 3)} | {collisions} | "
                f"{_cell([r['fitness'] for r in cell], 0)} | "
                f"{_cell([r.get('virtual_delay_s', math.nan) for r in cell], 2)} | "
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
    each; the table at the end. ``quick``: one seed of 20 s per cell (a smoke run)."""
    specs = {w: load_world(REPO / "worlds" / f"{w}.yaml") for w in worlds}
    if quick:
        seeds = 1
        specs = {
            w: dataclasses.replace(spec, sim=dataclasses.replace(spec.sim, duration_s=20.0))
            for w, spec in specs.items()
        }
    rows: list[dict[str, Any]] = []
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
        write_csv(out / "runs.csv", COLUMNS, ([r.get(c, "") for c in COLUMNS] for r in rows))
        (out / "table.md").write_text(table(rows), encoding="utf-8")
    return StudySummary(table(rows), (out / "runs.csv", out / "table.md"))


def remake_table(out: Path) -> StudySummary:
    """Rewrite ``table.md`` under ``out`` from the ``runs.csv`` a (maybe cut short) study left."""
    text = table(load_rows(out / "runs.csv"))
    (out / "table.md").write_text(text, encoding="utf-8")
    return StudySummary(text, (out / "table.md",))
