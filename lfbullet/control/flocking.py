"""Reynolds flocking from relative positions, and the migration urge (pure numpy).

Reynolds, "Flocks, herds and schools: a distributed behavioral model", SIGGRAPH 1987, with the
rules as the EPFL Distributed Intelligent Systems course e-puck controllers write them. Robot i
sees its K flock mates at relative positions x_k (robot frame, from range r_k and bearing β_k:
x_k = r_k [cos β_k, sin β_k]) and, for alignment, their relative velocities ẋ_k:

    cohesion    c = x̄            if ||x̄|| > T_c, else 0       (x̄ = mean_k x_k)
    separation  s = −Σ_{||x_k|| < T_s} x_k / ||x_k||²          (magnitude 1/r, away from the mate)
    alignment   a = mean_k ẋ_k                                 (off by default, as in the paper)
    migration   m = w_m (g − p̂)                                (goal g, own estimate p̂)
                (w_m doubles within ``boost_radius`` of g and again within half of it)
    v* = w_c c + w_s s + w_a a + m          (desired velocity, m/s, robot frame)

The course code's separation subtracts 1/x per component; the vector form above has the same
magnitude and points straight away from the mate. The course weights are in its own speed
units; here they carry SI units, converted by the course's wheel mapping (u = 0.2 · 6.28 ·
||v*|| m/s): cohesion 0.06 → 0.075 1/s, separation 0.002 → 0.0025 m²/s, alignment 0.1 → 0.126,
migration 0.001 → 0.00126 1/s. Its thresholds are 0.20 m (cohesion) and a squared distance of
0.15 m² (separation, 0.387 m).

The desired velocity becomes a unicycle command as in the course: u = ||v*|| cos β*,
ω = K_ω β*, β* = atan2(v*_y, v*_x) (the robot turns towards v* and slows while it does).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lfbullet.core.schema import spec_field
from lfbullet.core.types import Pose2D, Twist


@dataclass(frozen=True)
class FlockingParams:
    cohesion_weight: float = spec_field(
        0.075, doc="gain on the offset to the mates' centroid", unit="1/s", ge=0.0
    )
    cohesion_threshold_m: float = spec_field(
        0.20, doc="cohesion acts only when the mates' centroid is farther", unit="m", ge=0.0
    )
    separation_weight: float = spec_field(
        0.0025, doc="gain on the 1/r push away from close mates", unit="m²/s", ge=0.0
    )
    separation_threshold_m: float = spec_field(
        0.387, doc="mates closer than this push the robot away", unit="m", ge=0.0
    )
    alignment_weight: float = spec_field(
        0.0, doc="gain on the mates' mean relative velocity (0: off, as in the paper)", ge=0.0
    )
    migration_weight: float = spec_field(
        0.00126, doc="gain on the offset to the migration goal", unit="1/s", ge=0.0
    )


def relative_positions(ranges: np.ndarray, bearings: np.ndarray) -> np.ndarray:
    """(..., K, 2) robot-frame positions of K mates from their ranges and bearings."""
    return np.stack([ranges * np.cos(bearings), ranges * np.sin(bearings)], axis=-1)


def reynolds_velocity(
    rel: np.ndarray, params: FlockingParams, rel_velocity: np.ndarray | None = None
) -> np.ndarray:
    """Cohesion + separation (+ alignment) desired velocity (..., 2), m/s, robot frame.

    ``rel`` is (..., K, 2); K = 0 (no mate heard) gives zero. Batched over leading axes.
    """
    count = rel.shape[-2]
    if count == 0:
        return np.zeros(rel.shape[:-2] + (2,))
    centroid = rel.sum(axis=-2) / count
    far = (centroid**2).sum(axis=-1) > params.cohesion_threshold_m**2
    cohesion = centroid * far[..., None]
    dist_sq = np.maximum((rel**2).sum(axis=-1), 1e-6)
    push = (dist_sq < params.separation_threshold_m**2) / dist_sq  # 1/r² for close mates
    separation = -(rel * push[..., None]).sum(axis=-2)
    out = params.cohesion_weight * cohesion + params.separation_weight * separation
    if params.alignment_weight > 0.0 and rel_velocity is not None:
        out = out + params.alignment_weight * rel_velocity.mean(axis=-2)
    return out


def to_robot_frame(vector_world: np.ndarray, yaw: float) -> np.ndarray:
    """A world-frame vector (2,) in the frame of a robot with heading ``yaw``."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array(
        [c * vector_world[0] + s * vector_world[1], -s * vector_world[0] + c * vector_world[1]]
    )


def migration_velocity(pose: Pose2D, goal: tuple[float, float], weight: float) -> np.ndarray:
    """Migration urge w_m (g − p̂) in the robot frame (m/s), from the robot's own estimate."""
    offset = np.array([goal[0] - pose.x, goal[1] - pose.y])
    return weight * to_robot_frame(offset, pose.yaw)


def boosted_weight(weight: float, distance: float, radius: float) -> float:
    """w, 2w within ``radius`` of the goal, 4w within half of it (the course leader's schedule,
    so the urge does not fade as the goal nears; ``radius`` 0 keeps w)."""
    if distance <= 0.5 * radius:
        return 4.0 * weight
    return 2.0 * weight if distance <= radius else weight


def velocity_to_twist(velocity: np.ndarray, heading_gain: float) -> Twist:
    """u = ||v|| cos β, ω = K_ω β, β = atan2(v_y, v_x): steer towards a robot-frame velocity."""
    bearing = math.atan2(velocity[1], velocity[0])
    speed = math.hypot(velocity[0], velocity[1])
    return Twist(v=speed * math.cos(bearing), omega=heading_gain * bearing)


def detour_side(rival_bearing: float, deadband: float = 0.15) -> float:
    """Which way to pass another team's leader heard at ``rival_bearing`` (robot frame, left
    positive): +1 left, −1 right. Away from it — right when it is on the left, left when on the
    right — and right when it is dead ahead (|bearing| < ``deadband``), so two leaders meeting
    head-on both keep right and pass each other whichever of them applies the rule."""
    if abs(rival_bearing) < deadband:
        return -1.0
    return -1.0 if rival_bearing > 0.0 else 1.0


def detour_goal(
    pose: Pose2D, goal: tuple[float, float], distance_m: float, side: float
) -> tuple[float, float]:
    """The goal moved ``distance_m`` sideways of the robot's line to it (``side`` +1: to its
    left, −1: to its right), the crossing rule's temporary target."""
    dx, dy = goal[0] - pose.x, goal[1] - pose.y
    norm = math.hypot(dx, dy)
    if norm < 1e-9:
        return goal
    return (goal[0] - side * distance_m * dy / norm, goal[1] + side * distance_m * dx / norm)
