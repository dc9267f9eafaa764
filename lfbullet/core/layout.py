"""The plan-view layout of a world: arena, obstacles, obstacle motion, and their geometry.

Plain frozen values (a world file's ``arena`` and ``obstacles`` entries) that the loader builds
and that on-board planners may be handed as a known map; they live in the lowest layer so that
planning code can use them without importing the world loader.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from lfbullet.core.schema import spec_field

Vec2 = tuple[float, float]
MAX_ARENA_SIDE_M = 1000.0


@dataclass(frozen=True)
class ArenaSpec:
    size: Vec2 = spec_field(
        doc="arena width (x) and depth (y), centred on the origin",
        unit="m",
        gt=0.0,
        le=MAX_ARENA_SIDE_M,
    )
    walls: bool = spec_field(True, doc="surround the arena with walls")
    wall_thickness: float = spec_field(0.02, doc="thickness of each wall", unit="m", gt=0.0, le=1.0)
    wall_height: float = spec_field(0.1, doc="height of walls", unit="m", gt=0.0, le=10.0)


@dataclass(frozen=True)
class MotionSpec:
    waypoints: tuple[Vec2, ...] = spec_field(
        doc="points the obstacle's centre moves through (at least two)", unit="m"
    )
    speed_mps: float = spec_field(doc="constant speed along the waypoints", unit="m/s", gt=0.0)
    mode: Literal["loop", "pingpong"] = spec_field(
        "pingpong", doc="loop: back to the first waypoint; pingpong: reverse at the ends"
    )


@dataclass(frozen=True)
class ObstacleSpec:
    shape: Literal["box", "cylinder"] = spec_field(doc="box or cylinder")
    center: Vec2 | None = spec_field(
        None,
        doc="centre (required unless motion is given; then it starts at waypoints[0])",
        unit="m",
    )
    size: Vec2 | None = spec_field(None, doc="box: extent along its x and y axes", unit="m", gt=0.0)
    radius: float | None = spec_field(None, doc="cylinder: radius", unit="m", gt=0.0)
    yaw: float = spec_field(0.0, doc="box: rotation about z", unit="rad")
    height: float = spec_field(0.1, doc="height", unit="m", gt=0.0, le=10.0)
    motion: MotionSpec | None = spec_field(None, doc="makes the obstacle move along waypoints")


def signed_distance(points: np.ndarray, obstacle: ObstacleSpec, centre: np.ndarray) -> np.ndarray:
    """Distance (m) from points (N, 2) to the footprint of ``obstacle`` centred at ``centre``
    (negative inside): a circle for cylinders, an oriented rectangle for boxes."""
    rel = points - np.asarray(centre, dtype=float)
    if obstacle.shape == "cylinder":
        assert obstacle.radius is not None
        return np.hypot(rel[:, 0], rel[:, 1]) - obstacle.radius
    assert obstacle.size is not None
    c, s = np.cos(obstacle.yaw), np.sin(obstacle.yaw)
    local = np.column_stack([c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]])
    q = np.abs(local) - 0.5 * np.asarray(obstacle.size)
    outside = np.hypot(*np.maximum(q, 0.0).T)
    return outside + np.minimum(np.max(q, axis=1), 0.0)
