"""Closed loop: a follower keeps clear of a robot crossing its way behind the leader."""

from __future__ import annotations

import numpy as np

from lfbullet.world import parse_world
from tests.helpers import run_world

WORLD = """
name: crossing_mover
sim: {{duration_s: 22, stop: duration}}
arena: {{size: [1.8, 1.0], walls: true}}
goal: {{position: [0.7, 0.0], tolerance: 0.06}}
obstacles:
  - shape: cylinder
    radius: 0.037
    height: 0.05
    motion: {{waypoints: [[0.0, -0.45], [0.0, 0.45]], speed_mps: 0.05, mode: pingpong}}
robots:
  - {{name: leader, role: leader, pose: [-0.6, 0.0, 0.0]}}
  - {{name: f1, role: follower, pose: [-0.75, 0.0, 0.0]}}
formation: {{offsets: {{f1: [-0.15, 0.0]}}}}
agents:
  leader: {{stack: route_planner}}
  follower: {{stack: formation_follower, trail: true, avoid_movers: {avoid}}}
sensors:
  leader: {{ring: {{rays: 24, range_m: 0.6}}}}
  follower: {{ring: {{rays: 16, range_m: 0.3}}}}
"""


def crossing(avoid: bool):
    text = WORLD.format(avoid=str(avoid).lower())
    return run_world(parse_world(text, "<crossing>", seed_override=0)).trajectory


def test_follower_gives_way_to_a_crossing_robot_and_catches_up():
    # The robot crossing at x = 0 runs into the follower that ignores it...
    assert (1, "moving_obstacle") in [(c.robot, c.kind) for c in crossing(False).contacts]
    # ...and with the velocity obstacle nothing touches anything.
    traj = crossing(True)
    assert [(c.robot, c.kind) for c in traj.contacts] == []
    assert np.hypot(*(traj.pose[-1, 0, :2] - (0.7, 0.0))) < 0.06  # the leader is there
    assert float(np.hypot(*(traj.pose[-1, 1, :2] - traj.pose[-1, 0, :2]))) < 0.25  # caught up
