"""Metrics on synthetic trajectories with closed-form answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lfbullet.metrics import mission as metrics
from lfbullet.simulation.recorder import Contact, Trajectory
from lfbullet.world import parse_world


def _trajectory(poses: np.ndarray, contacts=()) -> Trajectory:
    ticks, n = poses.shape[:2]
    return Trajectory(
        t=np.arange(ticks) * 0.05,
        pose=poses,
        estimate=np.full_like(poses, np.nan),
        wheels=np.zeros((ticks, n, 2)),
        modes=[[""] * n for _ in range(ticks)],
        moving=np.zeros((ticks, 0, 2)),
        contacts=tuple(contacts),
    )


WORLD = parse_world(
    """
name: m
arena: {size: [2.0, 2.0]}
goal: {position: [0.5, 0.0], tolerance: 0.05}
obstacles:
  - {shape: box, center: [0.0, 0.6], size: [0.2, 0.1], yaw: 0.0}
  - {shape: cylinder, center: [-0.6, -0.6], radius: 0.1}
robots:
  - {name: a, role: leader, pose: [0.0, 0.0, 0.0]}
  - {name: b, role: wanderer, pose: [-0.3, 0.0, 0.0]}
formation: {offsets: {b: [-0.3, 0.0]}}
agents: {leader: {stack: go_to_goal}}
""",
    "<metrics>",
)


def test_circle_smoothness_is_one_over_radius():
    radius, k = 0.2, np.linspace(0.0, 2.0 * math.pi, 400)
    xy = radius * np.column_stack([np.cos(k), np.sin(k)])
    yaw = k + math.pi / 2
    per_metre, curvature_sq = metrics.smoothness(xy, yaw)
    length = metrics.path_length(xy)
    assert length == pytest.approx(2 * math.pi * radius, rel=1e-4)
    assert per_metre == pytest.approx(1.0 / radius, rel=1e-3)
    assert curvature_sq == pytest.approx(length / radius**2, rel=1e-3)


def test_straight_line_is_perfectly_smooth():
    xy = np.column_stack([np.linspace(0, 1, 50), np.zeros(50)])
    assert metrics.smoothness(xy, np.zeros(50)) == (0.0, 0.0)


def test_clearance_to_box_cylinder_wall_and_robot():
    # Robot a at (0, 0.4): box bottom face at y = 0.55 -> gap 0.15 - 0.037.
    poses = np.zeros((1, 2, 3))
    poses[0, 0] = 0.0, 0.4, 0.0
    poses[0, 1] = -0.9, 0.0, 0.0  # b: 0.1 from the west wall
    traj = _trajectory(poses)
    assert metrics.clearance(WORLD, traj, 0)[0] == pytest.approx(0.15 - 0.037)
    assert metrics.clearance(WORLD, traj, 1)[0] == pytest.approx(0.1 - 0.037)
    poses[0, 0] = -0.6, -0.35, 0.0  # 0.25 from the cylinder centre
    assert metrics.clearance(WORLD, _trajectory(poses), 0)[0] == pytest.approx(0.15 - 0.037)


def test_formation_error_in_the_leader_frame():
    poses = np.zeros((2, 2, 3))
    poses[:, 0] = [0.0, 0.0, math.pi / 2]  # leader faces north: slot (-0.3, 0) is south of it
    poses[0, 1] = [0.0, -0.3, 0.0]
    poses[1, 1] = [0.1, -0.3, 0.0]
    error = metrics.formation_error(_trajectory(poses), 0, 1, (-0.3, 0.0))
    assert error == pytest.approx([0.0, 0.1])


def test_goal_time_and_team_collisions():
    poses = np.zeros((30, 2, 3))
    poses[:, 0, 0] = np.linspace(0.0, 0.6, 30)
    poses[:, 1, 0] = -0.3
    contact = Contact(t=0.3, robot=1, kind="robot", other=0, xy=(0.0, 0.0))
    traj = _trajectory(poses, [contact])
    robots = {r.name: metrics.robot_metrics(WORLD, traj, i) for i, r in enumerate(WORLD.robots)}
    first = int(np.argmax(np.abs(poses[:, 0, 0] - 0.5) <= 0.05))
    assert robots["a"]["time_to_goal_s"] == pytest.approx(first * 0.05)
    assert robots["a"]["collisions"]["robot"] == 1 and robots["b"]["collisions"]["robot"] == 1
    team = metrics.team_metrics(WORLD, traj, robots)
    assert team["collisions"]["robot"] == 1  # one episode, though both robots list it
    assert team["success"] is True
