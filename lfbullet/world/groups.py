"""Robot groups: a world's ``groups:`` entries expanded into robots when it loads.

A group writes many robots of one role in a few lines, the way IR-SIM (``number`` +
``distribution``) and ARGoS (``<distribute>``: position method, count, minimum spacing) do:

- ``grid``: rows of ``columns`` robots (default: the smallest square), ``spacing_m`` apart,
  centred on ``center``, filled row by row from the lower left;
- ``random``: uniform positions in ``region`` (default: the whole arena) around ``center``,
  drawn one candidate at a time from the group's own ``seed`` and kept when it is at least
  ``spacing_m`` from every robot kept before (dart throwing on a hash grid, O(N)) and clear of
  the arena's walls and the obstacles' start footprints; refused when the region cannot hold
  them (after 50 candidates per robot);
- ``circle``: evenly on a circle of ``radius_m`` (default: neighbours ``spacing_m`` apart)
  around ``center``, the first on its +x side, counter-clockwise, each facing outward plus
  ``yaw``.

Robots are named ``<name>0``, ``<name>1``, ... in layout order and appended after the world's
own ``robots`` in group order; then the usual checks (names, overlaps, arena) apply to all.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from lfbullet.core.layout import signed_distance
from lfbullet.core.robot_model import EPUCK
from lfbullet.core.types import Pose2D, wrap_angle
from lfbullet.world.errors import WorldError
from lfbullet.world.spec import ObstacleSpec, RobotGroupSpec, RobotSpec, WorldSpec

ATTEMPTS_PER_ROBOT = 50
_RADIUS = EPUCK.body_radius_m


def expand_groups(world: WorldSpec) -> WorldSpec:
    """``world`` with every group's robots appended to ``robots`` and no groups left."""
    if not world.groups:
        return world
    robots = list(world.robots)
    for g, group in enumerate(world.groups):
        poses = _layout(group, world, f"groups[{g}]")
        robots += [
            RobotSpec(name=f"{group.name}{k}", role=group.role, pose=pose, drive=group.drive)
            for k, pose in enumerate(poses)
        ]
    return dataclasses.replace(world, robots=tuple(robots), groups=())


def group_of(world: WorldSpec, index: int) -> tuple[int, int] | None:
    """(group, k) of robot ``index`` of the expanded world ``world`` was built from, or None
    for a robot listed in ``robots`` (used to name a generated robot in an error)."""
    start = len(world.robots)
    for g, group in enumerate(world.groups):
        if index < start + group.count:
            return (g, index - start) if index >= start else None
        start += group.count
    return None


def _layout(group: RobotGroupSpec, world: WorldSpec, path: str) -> list[Pose2D]:
    cx, cy = group.center
    n = group.count
    if group.layout == "grid":
        columns = group.columns or math.ceil(math.sqrt(n))
        rows = math.ceil(n / columns)
        k = np.arange(n)
        x = cx + group.spacing_m * ((k % columns) - 0.5 * (columns - 1))
        y = cy + group.spacing_m * ((k // columns) - 0.5 * (rows - 1))
        return [Pose2D(float(a), float(b), group.yaw) for a, b in zip(x, y, strict=True)]
    if group.layout == "circle":
        radius = group.radius_m or n * group.spacing_m / (2.0 * math.pi)
        angle = 2.0 * math.pi * np.arange(n) / n
        return [
            Pose2D(
                float(cx + radius * math.cos(a)),
                float(cy + radius * math.sin(a)),
                wrap_angle(a + group.yaw),
            )
            for a in angle.tolist()
        ]
    return _random(group, world, path)


def _random(group: RobotGroupSpec, world: WorldSpec, path: str) -> list[Pose2D]:
    """Dart throwing: candidates in batches, each kept if far enough from those kept."""
    rng = np.random.default_rng(group.seed)
    half_arena = 0.5 * np.asarray(world.arena.size) - _RADIUS
    half = 0.5 * np.asarray(group.region if group.region is not None else world.arena.size)
    centre = np.asarray(group.center, dtype=float)
    low = np.maximum(centre - half, -half_arena)
    high = np.minimum(centre + half, half_arena)
    if np.any(high < low):
        raise WorldError(f"{path}.region", "the region lies outside the arena")
    spacing = max(group.spacing_m, 2.0 * _RADIUS)  # robots never start overlapping
    cell = spacing / math.sqrt(2.0)  # at most one kept robot per cell
    grid: dict[tuple[int, int], tuple[float, float]] = {}
    kept: list[tuple[float, float]] = []
    budget = ATTEMPTS_PER_ROBOT * group.count
    while len(kept) < group.count and budget > 0:
        batch = min(budget, 4096)
        budget -= batch
        candidates = rng.uniform(low, high, (batch, 2))
        clear = _clear_of_obstacles(candidates, world.obstacles)
        for x, y in candidates[clear].tolist():
            i, j = int(math.floor(x / cell)), int(math.floor(y / cell))
            if not _free(grid, i, j, x, y, spacing):
                continue
            grid[(i, j)] = (x, y)
            kept.append((x, y))
            if len(kept) == group.count:
                break
    if len(kept) < group.count:
        raise WorldError(
            f"{path}.count",
            f"only {len(kept)} of {group.count} robots fit {spacing:g} m apart in the region "
            f"({high[0] - low[0]:.3g} m × {high[1] - low[1]:.3g} m, clear of obstacles): "
            "enlarge the region or lower count or spacing_m",
        )
    return [Pose2D(x, y, group.yaw) for x, y in kept]


def _free(
    grid: dict[tuple[int, int], tuple[float, float]],
    i: int,
    j: int,
    x: float,
    y: float,
    spacing: float,
) -> bool:
    for di in (-2, -1, 0, 1, 2):
        for dj in (-2, -1, 0, 1, 2):
            other = grid.get((i + di, j + dj))
            if other is not None and math.hypot(other[0] - x, other[1] - y) < spacing:
                return False
    return True


def _clear_of_obstacles(points: np.ndarray, obstacles: tuple[ObstacleSpec, ...]) -> np.ndarray:
    clear = np.ones(len(points), dtype=bool)
    for obstacle in obstacles:
        start = obstacle.center if obstacle.center is not None else None
        if start is None and obstacle.motion is not None:
            start = obstacle.motion.waypoints[0]
        if start is None:
            continue
        clear &= signed_distance(points, obstacle, np.asarray(start)) >= _RADIUS
    return clear
