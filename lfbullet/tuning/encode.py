"""Candidate vectors -> worlds, and one simulation of candidates -> their fitness values.

A candidate vector is the tuned parameters laid end to end (a list parameter takes as many
slots as it has elements). The driver prepares every simulation as an :class:`Evaluation` —
the world with its seed and spawn already drawn, the vectors and which role each goes to — so a
task is plain data and a worker needs no file and no random draw of its own. The worker writes
the vectors into the world (:func:`apply`; a stack's own checks may reject a candidate, which
then fails that task only), runs it and scores it.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from lfbullet.core.types import Pose2D, wrap_angle
from lfbullet.simulation.loop import Simulation
from lfbullet.tuning.fitness import FITNESSES
from lfbullet.tuning.spec import Dimension
from lfbullet.world import WorldError, WorldSpec
from lfbullet.world.checks import check_world

SPAWN_TRIES = 1000


def _replace_path(params: Any, fields: tuple[str, ...], value: Any) -> Any:
    head, rest = fields[0], fields[1:]
    new = value if not rest else _replace_path(getattr(params, head), rest, value)
    return dataclasses.replace(params, **{head: new})


def apply(
    world: WorldSpec, dimensions: tuple[Dimension, ...], vector: np.ndarray, role: str | None = None
) -> WorldSpec:
    """``world`` with the parameters of ``vector`` written in (into ``role`` if given, else into
    each dimension's own role); integer parameters are rounded."""
    agents = dict(world.agents)
    start = 0
    for d in dimensions:
        chunk = np.asarray(vector[start : start + d.size], dtype=float)
        start += d.size
        values = [int(round(v)) if d.integer else float(v) for v in chunk]
        current: Any = agents[role or d.role].params
        for name in d.fields:
            current = getattr(current, name)
        value = tuple(values) if isinstance(current, tuple) else values[0]
        target = role or d.role
        spec = agents[target]
        agents[target] = dataclasses.replace(
            spec, params=_replace_path(spec.params, d.fields, value)
        )
    return dataclasses.replace(world, agents=agents)


def split_role(world: WorldSpec, role: str) -> tuple[WorldSpec, tuple[str, ...], tuple[int, ...]]:
    """Give every robot of ``role`` its own copy of the role (``role-name``: agents and sensors
    entries copied), so each can run its own candidate. Returns the world, the new roles and
    the robots' indices, in robot order."""
    robots, agents, sensors = list(world.robots), dict(world.agents), dict(world.sensors)
    roles, indices = [], []
    for i, robot in enumerate(world.robots):
        if robot.role != role:
            continue
        own = f"{role}-{robot.name}"
        robots[i] = dataclasses.replace(robot, role=own)
        agents[own] = world.agents[role]
        if role in world.sensors:
            sensors[own] = world.sensors[role]
        roles.append(own)
        indices.append(i)
    agents.pop(role)
    sensors.pop(role, None)
    split = dataclasses.replace(world, robots=tuple(robots), agents=agents, sensors=sensors)
    return split, tuple(roles), tuple(indices)


def random_spawn(world: WorldSpec, rng: np.random.Generator) -> WorldSpec:
    """The team turned about its centroid by a uniform angle and moved to a uniform place, the
    first such draw with every robot inside the arena and clear of obstacles and each other."""
    xy = np.array([[r.pose.x, r.pose.y] for r in world.robots])
    centre = xy.mean(axis=0)
    half = 0.5 * np.asarray(world.arena.size)
    for _ in range(SPAWN_TRIES):
        turn = rng.uniform(-math.pi, math.pi)
        shift = rng.uniform(-half, half)
        c, s = math.cos(turn), math.sin(turn)
        moved = (xy - centre) @ np.array([[c, s], [-s, c]]) + shift
        robots = tuple(
            dataclasses.replace(
                r, pose=Pose2D(float(p[0]), float(p[1]), wrap_angle(r.pose.yaw + turn))
            )
            for r, p in zip(world.robots, moved, strict=True)
        )
        candidate = dataclasses.replace(world, robots=robots)
        try:
            check_world(candidate)
        except WorldError:
            continue
        return candidate
    raise WorldError("spawn", f"no free place for the team in {SPAWN_TRIES} random draws")


@dataclass(frozen=True)
class Evaluation:
    """One simulation: ``vectors[k]`` goes into ``roles[k]`` (None: the dimensions' own roles)
    and is scored on ``robots[k]`` (its robot alone when ``per_robot``, else the team)."""

    world: WorldSpec
    dimensions: tuple[Dimension, ...]
    vectors: np.ndarray
    roles: tuple[str | None, ...]
    robots: tuple[tuple[int, ...], ...]
    fitness: str
    per_robot: bool
    label: str


def run_evaluation(task: Evaluation) -> np.ndarray:
    """Fitness of each of the task's vectors, shape (len(vectors),)."""
    world = task.world
    for vector, role in zip(task.vectors, task.roles, strict=True):
        world = apply(world, task.dimensions, vector, role)
    with Simulation(world) as sim:
        result = sim.run()
    info = FITNESSES[task.fitness]
    if task.per_robot:
        assert info.per_robot is not None
        return info.per_robot(result, tuple(r[0] for r in task.robots))
    return np.array([info.team(result, robots) for robots in task.robots])
