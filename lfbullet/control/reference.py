"""A reference point moving along a planned path: p_d(t), ṗ_d(t), p̈_d(t) for dynamic trackers.

Li & Chen (2005) let "a moving point on the trajectory" lead the robot. Here it moves along a
:class:`~lfbullet.control.tracking.Polyline` by arc length s with a trapezoidal speed profile:
it accelerates at ``accel_mps2`` from rest to ``speed_mps``, cruises, and brakes so that it
stops at the end of the path, v(s) = min(v_max, a t, √(2 a (L − s))). A torque controller needs
the reference's acceleration, and a reference that starts at full speed would ask the robot for
an infinite one; the ramp keeps p̈_d bounded:

    ṗ_d = v t̂(s),   p̈_d = a_s t̂(s) + v² κ(s) n̂(s)

with t̂ the path tangent, n̂ its left normal, κ the curvature and a_s = dv/dt.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lfbullet.control.tracking import Polyline


@dataclass(frozen=True, slots=True)
class ReferenceState:
    """Position (m), velocity (m/s) and acceleration (m/s²) of the reference, world frame."""

    p: np.ndarray
    dp: np.ndarray
    ddp: np.ndarray
    s: float


class MovingReference:
    """The moving point p_d on ``path``, advanced one control tick at a time."""

    def __init__(
        self, path: Polyline, speed_mps: float, accel_mps2: float, start_s: float = 0.0
    ) -> None:
        if not (speed_mps > 0.0 and accel_mps2 > 0.0):
            raise ValueError("speed_mps and accel_mps2 must be > 0")
        self.path = path
        self.speed_mps = speed_mps
        self.accel_mps2 = accel_mps2
        self.s = min(max(start_s, 0.0), path.length)
        self.v = 0.0

    @property
    def finished(self) -> bool:
        """The reference has come to rest at the end of the path."""
        return self.s >= self.path.length - 1e-9 and self.v == 0.0

    def _speed(self, s: float, v_prev: float, dt: float) -> float:
        """Next tick's speed: ramp up, cruise, or brake (at most ``accel_mps2``) to stop at L."""
        a = self.accel_mps2
        # the speed from which braking at a stops exactly at L, a tick ahead of time
        braking = math.sqrt(max(2.0 * a * (self.path.length - s - v_prev * dt), 0.0))
        return max(min(self.speed_mps, v_prev + a * dt, braking), v_prev - a * dt, 0.0)

    def advance(self, dt: float) -> ReferenceState:
        """Move the point by one tick of ``dt`` seconds and return its new state."""
        v_new = self._speed(self.s, self.v, dt)
        self.s = min(self.s + 0.5 * (self.v + v_new) * dt, self.path.length)
        if v_new == 0.0 or self.s >= self.path.length - 1e-9:  # at rest: on the end, exactly
            self.s, v_new = self.path.length, 0.0
        accel = (v_new - self.v) / dt
        self.v = v_new
        return self.state(accel)

    def state(self, accel: float = 0.0) -> ReferenceState:
        """The reference now, with tangential acceleration ``accel`` (m/s²)."""
        pose, curvature = self.path.pose_at(self.s)
        c, s = math.cos(pose[2]), math.sin(pose[2])
        tangent, normal = np.array([c, s]), np.array([-s, c])
        return ReferenceState(
            p=pose[:2].copy(),
            dp=self.v * tangent,
            ddp=accel * tangent + self.v * self.v * float(curvature) * normal,
            s=self.s,
        )
