"""Waypoint motion of moving obstacles: pure geometry, shared by both engines and the renderer."""

from __future__ import annotations

import math

import numpy as np

from lfbullet.world.spec import MotionSpec, ObstacleSpec


class WaypointPath:
    """Constant-speed motion along a polyline, looping or ping-ponging; pure geometry."""

    def __init__(self, motion: MotionSpec) -> None:
        points = np.asarray(motion.waypoints, dtype=float)
        if motion.mode == "loop":
            points = np.vstack([points, points[:1]])
        else:
            points = np.vstack([points, points[-2::-1]])
        seg = np.diff(points, axis=0)
        lengths = np.hypot(seg[:, 0], seg[:, 1])
        self._points = points
        self._cum = np.concatenate([[0.0], np.cumsum(lengths)])
        self._period_m = float(self._cum[-1])
        self._speed = motion.speed_mps

    def position(self, t: float) -> tuple[float, float]:
        """Centre at sim time ``t`` (s)."""
        if self._period_m <= 0.0:
            return float(self._points[0, 0]), float(self._points[0, 1])
        s = math.fmod(self._speed * t, self._period_m)
        i = int(np.searchsorted(self._cum, s, side="right")) - 1
        i = min(max(i, 0), len(self._points) - 2)
        seg_len = self._cum[i + 1] - self._cum[i]
        f = 0.0 if seg_len <= 0 else (s - self._cum[i]) / seg_len
        p = self._points[i] + f * (self._points[i + 1] - self._points[i])
        return float(p[0]), float(p[1])


def obstacle_paths(obstacles: tuple[ObstacleSpec, ...] | list[ObstacleSpec]) -> list[WaypointPath]:
    """The path of every moving obstacle, in world-file order."""
    return [WaypointPath(o.motion) for o in obstacles if o.motion is not None]
