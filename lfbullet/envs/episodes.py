"""Random start poses and goals per episode: the world's ``rl.random_start_goal``.

With it on, each reset draws the learned robots' start poses (uniform position, any heading)
and the goal anew from the reset's seed (the ``rl/start_goal`` stream of
:class:`lfbullet.core.rng.RngBank`), so a policy must learn to reach a goal rather than replay
one path. Positions are uniform over the arena and kept :data:`CLEARANCE_M` from every wall and
static obstacle; starts keep twice that from each other and from the robots that are not drawn,
and lie at least ``rl.min_goal_distance_m`` from the goal. The same seed gives the same draw.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

import numpy as np

from lfbullet.core.layout import signed_distance
from lfbullet.core.rng import RngBank
from lfbullet.core.robot_model import EPUCK
from lfbullet.core.types import Pose2D
from lfbullet.world import WorldSpec

# The robot's shell (0.037 m) plus 8 cm: a start that does not touch, a goal a robot can reach.
CLEARANCE_M = EPUCK.body_radius_m + 0.08
MAX_TRIES = 10_000


class StartGoalError(ValueError):
    """No start and goal fit the world's arena and obstacles."""


def _clear(world: WorldSpec, points: np.ndarray) -> np.ndarray:
    """Which of ``points`` (N, 2) keep CLEARANCE_M from every static obstacle."""
    ok = np.ones(len(points), bool)
    for obstacle in world.obstacles:
        if obstacle.motion is None and obstacle.center is not None:
            ok &= signed_distance(points, obstacle, np.asarray(obstacle.center)) >= CLEARANCE_M
    return ok


def draw_start_goal(
    world: WorldSpec, names: Sequence[str], rng: np.random.Generator
) -> tuple[dict[str, Pose2D], tuple[float, float]]:
    """Start poses for robots ``names`` and a goal position, drawn from ``rng`` (module
    docstring); :class:`StartGoalError` when the arena has no room for them."""
    half = 0.5 * np.asarray(world.arena.size, float) - CLEARANCE_M
    if (half <= 0).any():
        raise StartGoalError(f"{world.source}: the arena is too small for random starts")
    least = world.rl.min_goal_distance_m
    fixed = np.array(
        [[r.pose.x, r.pose.y] for r in world.robots if r.name not in names], float
    ).reshape(-1, 2)
    for _ in range(MAX_TRIES):
        points = rng.uniform(-half, half, size=(len(names) + 1, 2))
        yaws = rng.uniform(-math.pi, math.pi, size=len(names))
        if not _clear(world, points).all():
            continue
        goal, starts = points[0], points[1:]
        if (np.hypot(*(starts - goal).T) < least).any():
            continue
        others = np.vstack([fixed, starts])
        gaps = np.linalg.norm(starts[:, None, :] - others[None, :, :], axis=2)
        own = np.arange(len(starts)) + len(fixed)
        gaps[np.arange(len(starts)), own] = np.inf
        if (gaps < 2 * CLEARANCE_M).any():
            continue
        poses = {
            n: Pose2D(float(x), float(y), float(a))
            for n, (x, y), a in zip(names, starts, yaws, strict=True)
        }
        return poses, (float(goal[0]), float(goal[1]))
    raise StartGoalError(
        f"{world.source}: no start {least} m or more from a goal, clear of the obstacles, found "
        f"in {MAX_TRIES} draws (lower rl.min_goal_distance_m or make room)"
    )


def episode_world(world: WorldSpec, names: Sequence[str], seed: int) -> WorldSpec:
    """``world`` with robots ``names`` on start poses and the goal drawn from ``seed``."""
    if world.goal is None:
        raise StartGoalError(f"{world.source}: rl.random_start_goal needs a goal")
    poses, goal = draw_start_goal(world, names, RngBank(seed).get("rl/start_goal"))
    robots = tuple(
        dataclasses.replace(r, pose=poses[r.name]) if r.name in poses else r for r in world.robots
    )
    return dataclasses.replace(
        world, robots=robots, goal=dataclasses.replace(world.goal, position=goal)
    )
