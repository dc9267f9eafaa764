"""Kanayama tracking of a reference point moving along a polyline (saturated e-puck, 20 Hz)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lfbullet.control.tracking import PathTracker, Polyline
from lfbullet.control.wheels import twist_to_wheels, wheels_to_twist
from lfbullet.core.types import Pose2D, Twist

DT, SPEED, RADIUS = 0.05, 0.06, 0.4


def drive(pose: np.ndarray, command: Twist) -> np.ndarray:
    """One saturated unicycle tick (midpoint heading)."""
    twist = wheels_to_twist(twist_to_wheels(command))
    heading = pose[2] + 0.5 * twist.omega * DT
    return np.array(
        [
            pose[0] + twist.v * math.cos(heading) * DT,
            pose[1] + twist.v * math.sin(heading) * DT,
            math.remainder(pose[2] + twist.omega * DT, 2 * math.pi),
        ]
    )


def distance_to(points: np.ndarray, xy: np.ndarray) -> float:
    """Distance from xy to a dense polyline (nearest vertex is enough at 1 mm spacing)."""
    return float(np.min(np.hypot(*(points - xy).T)))


def circle(n: int = 2500) -> np.ndarray:
    angle = np.linspace(-math.pi / 2, 1.5 * math.pi, n)
    return np.stack([RADIUS * np.cos(angle), RADIUS + RADIUS * np.sin(angle)], axis=-1)


def line() -> np.ndarray:
    return np.stack([np.linspace(0.0, 2.0, 2001), np.zeros(2001)], axis=-1)


@pytest.mark.parametrize("shape", ["line", "circle"])
def test_tracker_converges_onto_the_path(shape):
    points = line() if shape == "line" else circle()
    tracker = PathTracker(points, SPEED)
    pose = np.array([-0.05, 0.06, 0.5])  # off the path, turned away from it
    worst_late = 0.0
    for tick in range(int(30.0 / DT)):
        pose = drive(pose, tracker.command(Pose2D(*pose), DT))
        if tick * DT > 15.0:
            worst_late = max(worst_late, distance_to(points, pose[:2]))
    assert distance_to(points, np.array([-0.05, 0.06])) > 0.05
    assert worst_late < 0.003
    assert tracker.progress_m == pytest.approx(30.0 * SPEED, rel=0.05)  # the lag is made up


def test_tracker_stops_at_the_end_of_the_path():
    tracker = PathTracker(np.array([[0.0, 0.0], [0.3, 0.0]]), SPEED)
    pose = np.zeros(3)
    for _ in range(int(12.0 / DT)):
        pose = drive(pose, tracker.command(Pose2D(*pose), DT))
    assert tracker.finished
    assert np.hypot(pose[0] - 0.3, pose[1]) < 0.005


def test_reference_waits_for_a_robot_held_back():
    tracker = PathTracker(line(), SPEED, max_lead_m=0.1)
    for _ in range(200):
        tracker.command(Pose2D(0.0, 0.0, 0.0), DT)  # the robot never moves
    assert tracker.progress_m == pytest.approx(0.1, abs=SPEED * DT)


def test_polyline_heading_and_curvature_of_a_circle():
    path = Polyline(circle())
    s = np.linspace(0.1, path.length - 0.1, 50)
    poses, curvature = path.pose_at(s)
    np.testing.assert_allclose(curvature, 1.0 / RADIUS, rtol=1e-3)
    tangent = np.arctan2(poses[:, 0], RADIUS - poses[:, 1])  # counter-clockwise about (0, R)
    np.testing.assert_allclose(np.cos(poses[:, 2] - tangent), 1.0, atol=1e-6)
    _, ends = path.pose_at(np.array([-1.0, path.length + 1.0]))
    np.testing.assert_array_equal(ends, 0.0)
