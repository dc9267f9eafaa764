"""Closed loop: a wedge of followers queues through a gate two robot widths wide, in order."""

from __future__ import annotations

import numpy as np
import pytest

from lfbullet.world import parse_world
from tests.helpers import run_world

# Two columns of posts 0.15 m apart (surface to surface, two e-puck widths): the wedge's slots
# (0.12 m either side of the leader's track) do not fit through.
POSTS = "\n".join(
    f"  - {{shape: cylinder, center: [{x}, {y}], radius: 0.04}}"
    for x in (-0.1, 0.1)
    for y in (-0.575, -0.345, -0.115, 0.115, 0.345, 0.575)
)
WORLD = f"""
name: gate
sim: {{duration_s: 60, stop: duration}}
arena: {{size: [1.8, 1.4], walls: true}}
goal: {{position: [0.6, 0.0], tolerance: 0.06}}
obstacles:
{POSTS}
robots:
  - {{name: leader, role: leader, pose: [-0.55, 0.0, 0.0]}}
  - {{name: f1, role: follower, pose: [-0.7, 0.12, 0.0]}}
  - {{name: f2, role: follower, pose: [-0.7, -0.12, 0.0]}}
formation: {{offsets: {{f1: [-0.15, 0.12], f2: [-0.15, -0.12]}}}}
agents:
  leader: {{stack: route_planner}}
  follower: {{stack: formation_follower, trail: true}}
sensors:
  leader: {{ring: {{rays: 24, range_m: 0.6}}}}
  follower: {{ring: {{rays: 16, range_m: 0.3}}}}
"""


@pytest.mark.parametrize("seed", [0])
def test_followers_queue_in_order_through_a_narrow_gate_without_contacts(seed):
    world = parse_world(WORLD, "<gate>", seed_override=seed)
    result = run_world(world)
    traj = result.trajectory
    touching = [(c.robot, c.kind, c.other) for c in traj.contacts]
    assert touching == []  # no robot touches a post, a wall or a team mate
    x = traj.pose[:, :, 0]
    through = [int(np.argmax(x[:, i] > 0.1)) for i in (1, 2)]
    assert all(k > 0 for k in through)  # both followers are past the posts
    assert through[0] < through[1]  # in the formation's order: f1 first
