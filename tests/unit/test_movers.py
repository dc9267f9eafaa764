"""Moving-obstacle tracking on synthetic ring scans and the velocity-obstacle speed choice."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lfbullet.planning.movers import MoverParams, MoverTracker, safe_speed
from lfbullet.types import Pose2D, RangeScan

RAYS = np.linspace(-math.pi, math.pi, 16, endpoint=False)
ORIGIN, RANGE = 0.037, 0.3


def disc_scan(pose: Pose2D, centre: tuple[float, float], radius: float) -> RangeScan:
    """Exact ring ranges (from the shell) to one disc, from ``pose``."""
    heading = RAYS + pose.yaw
    d = np.column_stack([np.cos(heading), np.sin(heading)])
    o = np.array([pose.x, pose.y]) + ORIGIN * d
    rel = o - np.asarray(centre)
    b = (rel * d).sum(axis=1)
    c = (rel * rel).sum(axis=1) - radius * radius
    disc = b * b - c
    t = -b - np.sqrt(np.maximum(disc, 0.0))
    hits = (disc > 0) & (t > 0) & (t < RANGE)
    return RangeScan(RAYS, np.where(hits, t, RANGE), hits, RANGE, ORIGIN)


@pytest.mark.parametrize("velocity", [(0.0, 0.05), (-0.04, 0.02)])
def test_tracker_estimates_a_crossing_robots_velocity_while_driving(velocity):
    tracker = MoverTracker(MoverParams())
    start = np.array([0.15, -0.05])
    for k in range(40):  # 2 s at 20 Hz while the observer drives forward at 3 cm/s
        t = 0.05 * k
        pose = Pose2D(0.03 * t, 0.0, 0.0)
        tracker.update(pose, disc_scan(pose, tuple(start + np.multiply(velocity, t)), 0.037), t)
    positions, velocities = tracker.movers(t)
    assert len(velocities) == 1
    assert velocities[0] == pytest.approx(velocity, abs=0.012)
    assert positions[0] == pytest.approx(start + np.multiply(velocity, t), abs=0.03)


def test_a_static_disc_passed_by_is_not_a_mover():
    tracker = MoverTracker(MoverParams())
    for k in range(40):
        t = 0.05 * k
        pose = Pose2D(0.06 * t - 0.05, 0.0, 0.0)  # drives past a post 0.12 m to the side
        tracker.update(pose, disc_scan(pose, (0.0, 0.12), 0.04), t)
    positions, _ = tracker.movers(t)
    assert len(positions) == 0


def closest_approach(speed, pose, centre, velocity, horizon):
    """Closed form: the least distance of robot and mover over [0, horizon] (linear motions)."""
    r0 = np.asarray(centre) - (pose.x, pose.y)
    v = np.asarray(velocity) - speed * np.array([math.cos(pose.yaw), math.sin(pose.yaw)])
    t = 0.0 if not v.any() else float(np.clip(-(r0 @ v) / (v @ v), 0.0, horizon))
    return float(np.hypot(*(r0 + v * t)))


def test_safe_speed_slows_for_a_robot_crossing_ahead_and_keeps_speed_otherwise():
    params = MoverParams()
    pose = Pose2D(0.0, 0.0, 0.0)
    candidates = np.array([0.025, 0.0, -0.03, 0.08])
    # Coming across 0.1 m ahead: driving on at 5 cm/s meets it.
    centre, velocity = (0.1, -0.1), (0.0, 0.1)
    assert closest_approach(0.05, pose, centre, velocity, params.horizon_s) < params.clearance_m
    speed = safe_speed(pose, 0.05, candidates, np.array([centre]), np.array([velocity]), params)
    assert speed < 0.05
    assert closest_approach(speed, pose, centre, velocity, params.horizon_s) >= params.clearance_m
    # The same mover going away: no change.
    away = np.array([centre]), np.array([(0.0, -0.1)])
    assert safe_speed(pose, 0.05, candidates, *away, params) == 0.05
    # A mover coming straight at a stopped robot from behind: it drives off.
    behind = np.array([[-0.15, 0.0]]), np.array([[0.06, 0.0]])
    assert safe_speed(pose, 0.0, candidates, *behind, params) == 0.08
