"""Plan-view geometry of world obstacles, shared by the loader's checks, metrics and A*."""

from __future__ import annotations

import numpy as np

from lfbullet.world.spec import ObstacleSpec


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
