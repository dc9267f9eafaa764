"""Kinematic tracking of a reference point moving along a planned path (Kanayama et al. 1990).

The path is a waypoint polyline (dense for a smooth planned curve); a reference point moves along
it at a set speed, and the Kanayama law steers the robot onto the reference pose:

    v = v_r cos e_θ + k_x e_x,   ω = ω_r + v_r (k_y e_y + k_θ sin e_θ)

with (e_x, e_y) the reference position in the robot frame and e_θ its heading minus the robot's.
Linearised about the reference, e_y obeys ë + v_r k_θ ė + v_r² k_y e = 0, so k_θ = 2 √k_y is
critically damped. Saturation is left to ``control/wheels.py``; the reference waits while the
robot is more than ``max_lead_m`` behind, so it does not run away when the wheels saturate.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfbullet.core.schema import spec_field
from lfbullet.core.types import Pose2D, Twist, wrap_angles


@dataclass(frozen=True)
class KanayamaGains:
    k_x: float = spec_field(1.0, doc="along-track gain", unit="1/s", ge=0.0)
    k_y: float = spec_field(400.0, doc="cross-track gain", unit="1/m^2", ge=0.0)
    k_theta: float = spec_field(
        40.0, doc="heading gain (2 √k_y: critically damped)", unit="1/m", ge=0.0
    )


def kanayama(
    pose: np.ndarray,
    reference: np.ndarray,
    v_r: np.ndarray,
    omega_r: np.ndarray,
    gains: KanayamaGains,
) -> tuple[np.ndarray, np.ndarray]:
    """(v, ω) arrays steering poses (..., 3) onto reference poses (..., 3) moving at (v_r, ω_r)."""
    x, y, yaw = np.moveaxis(np.asarray(pose, dtype=float), -1, 0)
    xr, yr, yaw_r = np.moveaxis(np.asarray(reference, dtype=float), -1, 0)
    c, s = np.cos(yaw), np.sin(yaw)
    e_x, e_y = c * (xr - x) + s * (yr - y), c * (yr - y) - s * (xr - x)
    e_theta = wrap_angles(yaw_r - yaw)
    v = v_r * np.cos(e_theta) + gains.k_x * e_x
    omega = omega_r + v_r * (gains.k_y * e_y + gains.k_theta * np.sin(e_theta))
    return v, omega


class Polyline:
    """A waypoint polyline parametrised by arc length s, with a continuous heading.

    The heading is interpolated linearly between the segments' midpoints, so the curvature is
    piecewise constant there and a dense polyline of a smooth curve gives that curve's heading
    and curvature.
    """

    def __init__(self, points: np.ndarray) -> None:
        pts = np.asarray(points, dtype=float)
        steps = np.diff(pts, axis=0)
        lengths = np.hypot(steps[:, 0], steps[:, 1])
        keep = lengths > 0.0
        if not keep.any():
            raise ValueError("a path needs two distinct points")
        pts = np.vstack([pts[:1], pts[1:][keep]])
        steps, lengths = steps[keep], lengths[keep]
        self.points = pts
        self.s = np.concatenate([[0.0], np.cumsum(lengths)])
        self.length = float(self.s[-1])
        self._mid_s = self.s[:-1] + 0.5 * lengths
        self._mid_heading = np.unwrap(np.arctan2(steps[:, 1], steps[:, 0]))
        # Curvature between consecutive midpoints, zero before the first and after the last.
        bends = np.diff(self._mid_heading) / np.diff(self._mid_s)
        self._curvature = np.concatenate([[0.0], bends, [0.0]])

    def pose_at(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Poses (..., 3) and curvatures (1/m) at arc lengths s, clamped to the path."""
        s = np.clip(np.asarray(s, dtype=float), 0.0, self.length)
        x = np.interp(s, self.s, self.points[:, 0])
        y = np.interp(s, self.s, self.points[:, 1])
        heading = np.interp(s, self._mid_s, self._mid_heading)
        curvature = self._curvature[np.searchsorted(self._mid_s, s, side="right")]
        return np.stack([x, y, wrap_angles(heading)], axis=-1), curvature


class PathTracker:
    """Drives one robot along a polyline behind a reference point moving at ``speed_mps``."""

    def __init__(
        self,
        points: np.ndarray,
        speed_mps: float,
        gains: KanayamaGains | None = None,
        max_lead_m: float = 0.1,
    ) -> None:
        self.path = Polyline(points)
        self.speed_mps = speed_mps
        self.gains = gains or KanayamaGains()
        self.max_lead_m = max_lead_m
        self.progress_m = 0.0

    @property
    def finished(self) -> bool:
        """The reference has reached the end of the path."""
        return self.progress_m >= self.path.length

    def command(self, pose: Pose2D, dt: float) -> Twist:
        """Advance the reference by one tick (unless the robot lags) and return the Twist."""
        robot = np.array([pose.x, pose.y, pose.yaw])
        ref, _ = self.path.pose_at(self.progress_m)
        if np.hypot(ref[0] - pose.x, ref[1] - pose.y) <= self.max_lead_m:
            self.progress_m = min(self.progress_m + self.speed_mps * dt, self.path.length)
        ref, curvature = self.path.pose_at(self.progress_m)
        v_r = 0.0 if self.finished else self.speed_mps
        v, omega = kanayama(robot, ref, v_r, v_r * curvature, self.gains)
        return Twist(v=float(v), omega=float(omega))
