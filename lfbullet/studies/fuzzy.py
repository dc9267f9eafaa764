"""Tutuko et al. 2019 §IV-D: Fuzzy-DPSO membership tuning (Fig. 8, Table II) and the controller
comparison by step response (Table III, Fig. 9).

Two step worlds (``worlds/step_follower.yaml``: a follower off its slot behind a straight-driving
leader; ``worlds/step_leader.yaml``: a leader sent to a waypoint) are the tuning targets. DPSO
tunes the 28-number fuzzy membership vector (repaired every iteration) with swarm populations
10–50, and the two proportional gains for the "DPSO-tuned proportional" baseline, maximising
minus :class:`~lfbullet.tuning.problem.StepCost`. The tuned controllers are written to
``worlds/tuned/`` as files a world loads with ``tuned_file:``. The comparison
(:mod:`lfbullet.studies.fuzzy_table`) then measures every controller over seeds that each draw a
fresh start error or waypoint.

Each candidate is scored on fixed tuning cases (:func:`tuning_scenarios`; none of them is a
Table III draw): the follower on four start errors at once (behind or ahead of its slot,
heading towards it or away), the leader on two waypoints, with a cost
(:data:`COST`) whose overshoot hinge and ITAE term make θ overshoot expensive.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from lfbullet.control.formation import ProportionalController
from lfbullet.control.fuzzy import FuzzyConfig, repair
from lfbullet.core.se2 import to_world
from lfbullet.core.types import Pose2D
from lfbullet.system.files import DATA_ROOT
from lfbullet.system.parallel import Backend
from lfbullet.tuning.problem import RoleOverride, StepCost, TuningProblem, TuningResult, tune
from lfbullet.world import load_world
from lfbullet.world.spec import WorldSpec
from lfbullet.world.tuned_files import save_tuned

ROOT = DATA_ROOT  # the checkout (or the installed package) holding worlds/
# target -> (world file, tuned role, robot whose response is scored)
TARGETS = {
    "follower": ("step_follower.yaml", "follower", "f1"),
    "leader": ("step_leader.yaml", "leader", "leader"),
}
POPULATIONS = (10, 20, 30, 40, 50)
# Default DPSO iterations per target: each evaluation is one simulation per case (four for the
# follower, two for the leader's cheaper runs); the follower needs 12 moves to get past its
# untuned start (the whole default sweep is ~12 min on 2 cores).
ITERATIONS = {"follower": 12, "leader": 6}
# Follower start errors (e_x, e_y, e_θ) from its slot in the leader's frame (m, m, rad): up to
# the mirror y -> -y, θ -> -θ there are four kinds — behind or ahead of the slot, heading
# towards it or away (θ must turn past the leader's heading to close e_y, so these are the ones
# where θ overshoot is at stake) — and Table III draws all four: one case of each.
FOLLOWER_STARTS = (
    (-0.06, -0.04, 0.3),
    (0.06, 0.04, 0.3),
    (-0.05, -0.035, -0.35),
    (0.05, 0.035, -0.35),
)
# Leader waypoints (distance m, bearing rad) besides the step world's own (0.233 m, +0.54 rad):
# one on the other side.
LEADER_WAYPOINTS = ((0.19, -0.45),)
# StepCost weights per target: rise + settling (s) per axis, 0.05 s per % overshoot plus a hinge
# beyond free_pct, and 0.5 × ITAE (s²). The follower's x and y overshoots, which nothing forces,
# cost 1 s per % beyond 0.5 %; its θ overshoot is largely geometric (it must turn past the
# leader's heading to close e_y), so its θ hinge is softer (0.3 s per %: ~18 s at 60 %, which
# still makes a turn-harder controller pay for its extra θ overshoot). The leader can reach its
# waypoint without turning past its final heading, so its hinge is steep on every axis.
COST: dict[str, dict[str, Any]] = {
    "follower": {"free_pct": 0.5, "excess_s_per_pct": (1.0, 1.0, 0.3), "itae_per_s": 0.5},
    "leader": {"free_pct": 0.5, "excess_s_per_pct": 0.5, "itae_per_s": 0.5},
}
GAIN_BOUNDS = (np.array([0.1, 0.1]), np.array([10.0, 15.0]))  # k_d (1/s), k_θ (1/s)
UNTUNED_GAINS = ProportionalController()
# The fuzzy search space: per variable (e_d, e_θ, v, ω) three numbers in [0, 1] — the half-width
# z of Z (fraction of the universe's half-width h), where P starts inside Z (f = a·(z - gap)) and
# where its core begins (g = f + b·(1 - f)). N mirrors P and Z is centred, so zero error always
# gives zero rates (an asymmetric set would leave a steady-state offset), and every point of the
# box is already a valid, overlapping set that :func:`~lfbullet.control.fuzzy.repair` keeps.
_GAP = 0.04  # repair()'s minimum overlap (0.02 of the universe width) in units of h
# An input's P starting inside Z leaves a dead band (only Z fires, so the rate is 0): a ≤ 0.25
# for e_d and e_θ keeps it small; the outputs may use the whole range.
SYMMETRIC_LOWER = np.tile([0.05, 0.0, 0.0], 4)
SYMMETRIC_UPPER = np.array([1.0, 0.25, 1.0] * 2 + [1.0, 1.0, 1.0] * 2)


def symmetric_vector(u: np.ndarray, halves: np.ndarray) -> np.ndarray:
    """(..., 12) numbers (z, a, b per variable) -> repaired (..., 28) membership vectors
    N(-g, -f) Z(-z, 0, z) P(f, g) with f = a (z - gap), g = f + b (1 - f), all times h."""
    u = np.clip(np.asarray(u, dtype=float), SYMMETRIC_LOWER, SYMMETRIC_UPPER)
    z, a, b = np.moveaxis(u.reshape(*u.shape[:-1], 4, 3), -1, 0)
    f = a * np.maximum(z - _GAP, 0.0)
    g = f + b * (1.0 - f)
    h = np.asarray(halves, dtype=float)
    z, f, g = z * h, f * h, g * h
    points = np.stack([-g, -f, -z, np.zeros_like(z), z, f, g], axis=-1)
    return repair(points.reshape(*u.shape[:-1], 28), h)


def symmetric_fractions(vector: np.ndarray, halves: np.ndarray) -> np.ndarray:
    """The (z, a, b) of a symmetric 28-vector (inverse of :func:`symmetric_vector`)."""
    p = np.asarray(vector, dtype=float).reshape(4, 7) / np.asarray(halves)[:, None]
    z, f, g = p[:, 4], p[:, 5], p[:, 6]
    return np.column_stack([z, f / (z - _GAP), (g - f) / (1.0 - f)]).ravel()


def step_world(target: str) -> WorldSpec:
    return load_world(ROOT / "worlds" / TARGETS[target][0])


def with_start_error(world: WorldSpec, error: tuple[float, float, float]) -> WorldSpec:
    """The follower step world with f1 started ``error`` (e_x, e_y, e_θ) off its slot."""
    leader = world.robots[0].pose
    assert world.formation is not None  # the follower step world has f1's slot
    ox, oy = world.formation.offsets["f1"]
    ex, ey, et = error
    x, y = to_world(leader, ox + ex, oy + ey)
    pose = Pose2D(x, y, leader.yaw + et)
    robots = (world.robots[0], replace(world.robots[1], pose=pose))
    return replace(world, robots=robots)


def with_waypoint(world: WorldSpec, distance: float, bearing: float) -> WorldSpec:
    """The leader step world with the waypoint ``distance`` away at ``bearing`` from the start."""
    start = world.robots[0].pose
    waypoint = (
        start.x + distance * math.cos(start.yaw + bearing),
        start.y + distance * math.sin(start.yaw + bearing),
    )
    spec = world.agents["leader"]
    params = replace(spec.params, waypoint=waypoint)
    return replace(world, agents={**world.agents, "leader": replace(spec, params=params)})


def tuning_scenarios(target: str) -> tuple[WorldSpec, ...]:
    """The fixed cases a candidate is simulated in (module docstring)."""
    world = step_world(target)
    if target == "follower":
        return tuple(with_start_error(world, e) for e in FOLLOWER_STARTS)
    return (world, *(with_waypoint(world, d, b) for d, b in LEADER_WAYPOINTS))


def fuzzy_config(world: WorldSpec, target: str) -> FuzzyConfig:
    """The fuzzy configuration (universes) of the target's tuned role."""
    return world.agents[TARGETS[target][1]].params.fuzzy


def make_problem(target: str, kind: str, scenarios: tuple[WorldSpec, ...]) -> TuningProblem:
    """The tuning problem of the target's role with a fuzzy or a proportional controller."""
    _, role, robot = TARGETS[target]
    encode = RoleOverride(role, kind)
    if kind == "fuzzy":
        config = fuzzy_config(scenarios[0], target)
        return TuningProblem(
            lower=SYMMETRIC_LOWER,
            upper=SYMMETRIC_UPPER,
            encode=encode,
            scenarios=scenarios,
            fitness=StepCost(robot, **COST[target]).fitness,
            repair=partial(symmetric_vector, halves=config.halves),
            start=symmetric_fractions(config.vector(), config.halves),
        )
    return TuningProblem(
        lower=GAIN_BOUNDS[0],
        upper=GAIN_BOUNDS[1],
        encode=encode,
        scenarios=scenarios,
        fitness=StepCost(robot, **COST[target]).fitness,
        start=np.array([UNTUNED_GAINS.k_d, UNTUNED_GAINS.k_theta]),
    )


@dataclass(frozen=True)
class SweepEntry:
    target: str
    kind: str
    population: int
    result: TuningResult
    wall_s: float
    file: Path


BUNDLED_TUNED = ROOT / "worlds" / "tuned"


def tuned_file(
    target: str, kind: str, population: int | None = None, folder: Path = BUNDLED_TUNED
) -> Path:
    """<folder>/<fuzzy|proportional>_<target>[_p<N>].yaml; no N: the one worlds use. The
    bundled files (worlds/tuned/) are only read here; a tuning run writes under its --out."""
    suffix = f"_p{population}" if population is not None else ""
    return folder / f"{kind}_{target}{suffix}.yaml"


def tune_target(
    target: str,
    kind: str,
    population: int,
    iterations: int,
    seed: int,
    out_dir: Path,
    backend: Backend = "process",
    workers: int | None = None,
) -> SweepEntry:
    """Tune one controller of one target; write its tuned file into ``out_dir``; return the
    record."""
    scenarios = tuning_scenarios(target)
    world = scenarios[0]
    problem = make_problem(target, kind, scenarios)
    start = time.perf_counter()
    result = tune(
        problem,
        population,
        iterations,
        seed,
        backend=backend,
        workers=workers,
        label=f"tuning {kind} {target}, population {population}",
    )
    wall = time.perf_counter() - start
    controller: FuzzyConfig | ProportionalController
    if kind == "fuzzy":
        controller = replace(
            fuzzy_config(world, target), params=tuple(float(x) for x in result.best_vector)
        )
    else:
        controller = ProportionalController(*map(float, result.best_vector))
    info = {
        "target": target,
        "world": f"worlds/{TARGETS[target][0]}",
        "scenarios": len(scenarios),
        "cost": dict(COST[target]),
        "population": population,
        "iterations": iterations,
        "seed": seed,
        # the step cost (s), minus the fitness the tuner maximised
        "start_cost": _round(None if result.start_fitness is None else -result.start_fitness),
        "best_cost": _round(-result.best_fitness),
        "history": [_round(-h) for h in result.history],
        "simulations": result.simulations,
        "wall_time_s": round(wall, 1),
    }
    header = (
        f"{kind} controller of the {target} step world, tuned by DPSO "
        f"(population {population}, {iterations} iterations, seed {seed}):\n"
        f"PYTHONPATH=. python scripts/tune_fuzzy.py --targets {target} --kinds {kind} "
        f"--populations {population} --iterations {iterations} --seed {seed}\n"
        "Load it in a world with  tuned_file: <path of this file>"
    )
    path = save_tuned(tuned_file(target, kind, population, out_dir), controller, info, header)
    return SweepEntry(target, kind, population, result, wall, path)


def _shown_cost(fitness: float | None) -> str:
    """The step cost (s), minus the tuner's fitness, for a progress line."""
    return "-" if fitness is None else f"{-fitness:.3f}"


def _round(x: float | None) -> float | None:
    return None if x is None or not math.isfinite(x) else round(float(x), 4)


def sweep(
    targets: tuple[str, ...],
    kinds: tuple[str, ...],
    populations: tuple[int, ...],
    iterations: int | None,
    seed: int,
    out_dir: Path,
    proportional_population: int = 20,
    backend: Backend = "process",
    workers: int | None = None,
    report: Callable[[str], None] | None = None,
) -> list[SweepEntry]:
    """Tune every (target, kind); fuzzy over ``populations``, proportional at one population;
    ``iterations`` None: :data:`ITERATIONS` of each target. ``report`` gets a line per tuning
    as it ends (scripts/tune_fuzzy.py prints them).

    The best fuzzy population of each target (lowest cost) is also written as
    ``fuzzy_<target>.yaml`` and the proportional one as ``proportional_<target>.yaml``: the
    files the comparison and the Fig. 10 worlds load once copied into worlds/tuned/
    (``tune_fuzzy.py --update-bundled``). Everything is written under ``out_dir``.
    """
    entries = []
    for target in targets:
        for kind in kinds:
            pops = populations if kind == "fuzzy" else (proportional_population,)
            mine = []
            for n in pops:
                moves = ITERATIONS[target] if iterations is None else iterations
                entry = tune_target(target, kind, n, moves, seed, out_dir, backend, workers)
                r = entry.result
                if report is not None:
                    report(
                        f"{target:8s} {kind:12s} population {n:2d}: cost "
                        f"{_shown_cost(r.start_fitness)} -> {_shown_cost(r.best_fitness)} "
                        f"({r.simulations} simulations, {entry.wall_s:.0f} s)"
                    )
                mine.append(entry)
            best = max(mine, key=lambda e: e.result.best_fitness)
            tuned_file(target, kind, folder=out_dir).write_text(
                best.file.read_text(encoding="utf-8")
            )
            entries.extend(mine)
    return entries
