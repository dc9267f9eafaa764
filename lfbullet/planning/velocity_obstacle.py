"""A safe motion among tracked moving obstacles, team mates and static ring hits.

:func:`choose_motion` is a velocity obstacle (Fiorini & Shiller 1998, "Motion planning in dynamic
environments using velocity obstacles") over heading AND speed, for a differential-drive robot:
each candidate is a heading φ and a speed s, and its motion over ``horizon_s`` is the one the robot
will really drive — turn towards φ at ω = clip(k·wrap(φ − θ), ±ω_max), forward speed s·max(0, cos(φ
− θ)) — as in generalised velocity obstacles (Wilkie, van den Berg & Manocha 2009, "Generalized
velocity obstacles"). A candidate is admissible when it keeps every mover (constant velocity) at
least ``clearance_m``, team mates (radioed) ``mate_clearance_m`` and every static ring hit
``static_clearance_m`` from the robot's centre — or, for an obstacle already closer than that,
never closer than now. Among the candidates the robot takes the one with the least penalty w/t_c +
‖u − u*‖ (van den Berg, Lin & Manocha 2008, "Reciprocal velocity obstacles for real-time
multi-agent navigation": t_c the time to the first violation, ∞ if none; u the candidate's velocity
vector, u* the preferred one): the admissible candidate closest to the preferred velocity, or, if
none is, the one that violates the clearance latest. Passing behind a crossing mover is such a
candidate; waiting is another. The controller's own command is kept when it is admissible and no
mover is already closer than ``clearance_m``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfbullet.core.types import Pose2D, wrap_angles
from lfbullet.perception.movers import MoverParams


@dataclass(frozen=True)
class Motion:
    """A chosen forward speed (m/s, negative: reversing) and turn rate (rad/s)."""

    v: float
    omega: float


@dataclass(frozen=True)
class Surroundings:
    """What the velocity obstacle keeps clear of, world frame: tracked movers and team mates
    (positions (k, 2) m, constant velocities (k, 2) m/s) and static ring hits (k, 2)."""

    movers: np.ndarray
    mover_velocities: np.ndarray
    mates: np.ndarray
    mate_velocities: np.ndarray
    static_points: np.ndarray


def choose_motion(
    pose: Pose2D,
    wanted: Motion,
    preferred: np.ndarray,
    limits: tuple[float, float, float],
    around: Surroundings,
    params: MoverParams,
) -> Motion | None:
    """The velocity-obstacle choice of the module docstring; None when ``wanted`` is admissible.

    ``wanted`` is the controller's own command, ``preferred`` (2,) the world-frame velocity u*
    it aims at; ``limits`` = (fastest forward candidate, reverse candidate speed ≥ 0, turn-rate
    limit). Movers are kept ``clearance_m`` away over ``horizon_s``, team mates
    ``mate_clearance_m`` and static hits ``static_clearance_m`` over ``static_horizon_s``.
    """
    if len(around.movers) == 0:
        return None
    fastest, reverse, max_turn = limits
    p = params
    k = p.turn_gain
    # Candidates: the wanted motion as (speed, heading θ + ω*/k: the first turn rate is ω*),
    # a grid of headings × speeds, stopping, and backing straight off at one and two times
    # the reverse speed.
    grid_heading = pose.yaw + np.linspace(-p.heading_span_rad, p.heading_span_rad, p.headings)
    grid_speed = fastest * np.arange(1, p.speeds + 1) / p.speeds
    wanted_heading = pose.yaw + float(np.clip(wanted.omega / k, -0.5 * np.pi, 0.5 * np.pi))
    speed = np.concatenate(
        [[wanted.v], np.repeat(grid_speed, p.headings), [0.0, -reverse, -2.0 * reverse]]
    )
    heading = np.concatenate([[wanted_heading], np.tile(grid_heading, p.speeds), [pose.yaw] * 3])
    here = np.array([pose.x, pose.y])
    still = np.zeros_like(around.static_points)
    sets = (
        (around.movers, around.mover_velocities, p.clearance_m, np.inf),
        (around.mates, around.mate_velocities, p.mate_clearance_m, p.static_horizon_s),
        (around.static_points, still, p.static_clearance_m, p.static_horizon_s),
    )
    obstacles = [o for o in sets if len(o[0])]
    first = _first_violations(pose, speed, heading, p, max_turn, here, obstacles)
    inside = np.hypot(*(around.movers - here).T).min() < p.clearance_m
    if np.isinf(first[0]) and not inside:
        return None
    u = speed[:, None] * np.column_stack([np.cos(heading), np.sin(heading)])
    penalty = p.collision_weight_m / first + np.hypot(*(u - preferred).T)
    best = int(np.argmin(penalty))
    if speed[best] < 0.0:
        return Motion(float(speed[best]), 0.0)
    error = float(wrap_angles(heading[best] - pose.yaw))
    omega = float(np.clip(k * error, -max_turn, max_turn))
    return Motion(float(speed[best]) * max(0.0, float(np.cos(error))), omega)


Obstacles = list[tuple[np.ndarray, np.ndarray, float, float]]
"""Obstacle sets: positions (o, 2) m, constant velocities (o, 2) m/s, clearance m, look-ahead s."""


def _first_violations(
    pose: Pose2D,
    speed: np.ndarray,
    heading: np.ndarray,
    params: MoverParams,
    max_turn: float,
    here: np.ndarray,
    obstacles: Obstacles,
) -> np.ndarray:
    """Per candidate, the first time (s; ∞: never) within its set's look-ahead that an obstacle
    comes closer than its set's clearance — or than it is at the first step, if it already is.

    The candidates' motion is predicted step by step over ``horizon_s``: turn towards the heading
    at clip(k·error, ±max_turn) while driving speed·max(0, cos error); reversing is straight
    back. Each step is checked as it is predicted, so a tick holds (candidates × obstacles)
    arrays, never the whole (candidates × obstacles × steps) look-ahead."""
    steps = max(1, int(round(params.horizon_s / params.step_s)))
    dt = params.horizon_s / steps
    times = dt * np.arange(1, steps + 1)
    first = np.full(len(speed), np.inf)
    sets = [o for o in obstacles if times[0] <= o[3]]
    if not sets:
        return first
    # Positions as complex numbers x + iy: one operation per step for both coordinates.
    z0 = np.concatenate([o[0] for o in sets]) @ np.array([1.0, 1j])
    vz = np.concatenate([o[1] for o in sets]) @ np.array([1.0, 1j])
    horizon = np.concatenate([np.full(len(o[0]), o[3]) for o in sets])
    clearance = np.concatenate([np.full(len(o[0]), o[2]) for o in sets])
    allowed = np.minimum(clearance, np.abs(z0 + vz * times[0] - complex(*here)) - 1e-3)
    yaw = np.full(len(speed), pose.yaw)
    z = np.full(len(speed), complex(pose.x, pose.y))
    reversing = speed < 0.0
    k = params.turn_gain
    for t in times:
        error = np.where(reversing, 0.0, wrap_angles(heading - yaw))
        v = np.where(reversing, speed, speed * np.maximum(0.0, np.cos(error)))
        yaw = yaw + np.clip(k * error, -max_turn, max_turn) * dt
        z += v * dt * np.exp(1j * yaw)
        live = horizon >= t
        gap = np.abs(np.subtract.outer(z, z0[live] + vz[live] * t))  # (candidates, obstacles)
        first[np.any(gap < allowed[live], axis=1) & np.isinf(first)] = t
    return first
