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

from lfbullet.planning.movers import MoverParams
from lfbullet.types import Pose2D, wrap_angles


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
    path = _predict(pose, speed, heading, k, max_turn, p)  # (candidates, steps, 2)
    times = p.horizon_s / path.shape[1] * np.arange(1, path.shape[1] + 1)
    near = times <= p.static_horizon_s
    here = np.array([pose.x, pose.y])
    still = np.zeros_like(around.static_points)
    first = np.full(len(speed), np.inf)
    for xy, velocity, clearance, steps in (
        (around.movers, around.mover_velocities, p.clearance_m, times > -1.0),
        (around.mates, around.mate_velocities, p.mate_clearance_m, near),
        (around.static_points, still, p.static_clearance_m, near),
    ):
        if len(xy) and np.any(steps):
            tracks = xy[:, None, :] + velocity[:, None, :] * times[None, steps, None]
            hit_at = _first_violation(path[:, steps], here, tracks, clearance, times[steps])
            first = np.minimum(first, hit_at)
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


def _first_violation(
    path: np.ndarray, here: np.ndarray, tracks: np.ndarray, clearance: float, times: np.ndarray
) -> np.ndarray:
    """Per candidate path (c, s, 2), the first time an obstacle track (o, s, 2) comes closer
    than ``clearance`` — or than it is now, if it already is (∞: never)."""
    now = np.hypot(*(tracks[:, 0] - here).T)
    allowed = np.minimum(clearance, now - 1e-3)
    gap = np.hypot(*np.moveaxis(path[:, None] - tracks[None], -1, 0))  # (cand, obst, steps)
    bad = np.any(gap < allowed[None, :, None], axis=1)  # (cand, steps)
    return np.where(bad.any(axis=1), times[np.argmax(bad, axis=1)], np.inf)


def _predict(
    pose: Pose2D,
    speed: np.ndarray,
    heading: np.ndarray,
    gain: float,
    max_turn: float,
    params: MoverParams,
) -> np.ndarray:
    """(candidates, steps, 2) positions over the horizon: turn towards the heading at
    clip(gain·error, ±max_turn) while driving speed·max(0, cos error); reverse straight back."""
    steps = max(1, int(round(params.horizon_s / params.step_s)))
    dt = params.horizon_s / steps
    yaw = np.full(len(speed), pose.yaw)
    xy = np.tile([pose.x, pose.y], (len(speed), 1)).astype(float)
    reversing = speed < 0.0
    out = np.empty((len(speed), steps, 2))
    for step in range(steps):
        error = np.where(reversing, 0.0, wrap_angles(heading - yaw))
        v = np.where(reversing, speed, speed * np.maximum(0.0, np.cos(error)))
        yaw = yaw + np.clip(gain * error, -max_turn, max_turn) * dt
        xy += (v * dt)[:, None] * np.column_stack([np.cos(yaw), np.sin(yaw)])
        out[:, step] = xy
    return out
