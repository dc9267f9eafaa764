"""Closed loop: a cylinder crosses the follower's path just after the leader; it must not hit it.

The follower tells the mover from static things by its ring alone (space an older scan saw free
is now occupied) and yields; before that it held its slot and was clipped from the side.
"""

from __future__ import annotations

import pytest

from lfbullet.simulation import Simulation
from lfbullet.world import parse_world

CROSSING = """
name: crossing
sim: {duration_s: 20, stop: leader_at_goal}
arena: {size: [1.6, 1.0], walls: true}
goal: {position: [0.6, 0.0], tolerance: 0.06}
obstacles:
  - shape: cylinder
    radius: 0.037
    height: 0.05
    motion: {waypoints: [[-0.05, -0.42], [-0.05, 0.42]], speed_mps: 0.05, mode: pingpong}
robots:
  - {name: leader, role: leader, pose: [-0.6, 0.0, 0.0]}
  - {name: f1, role: follower, pose: [-0.75, 0.0, 0.0]}
formation: {offsets: {f1: [-0.15, 0.0]}}
agents:
  leader: {stack: route_planner, planner: dpso, particles: 30, iterations_per_tick: 5}
  follower: {stack: formation_follower, trail: true}
sensors:
  leader: {ring: {rays: 24, range_m: 0.6}}
  follower: {ring: {rays: 16, range_m: 0.3}}
"""


@pytest.mark.parametrize("seed", [0, 1])
def test_follower_yields_to_an_obstacle_crossing_behind_the_leader(seed):
    sim = Simulation(parse_world(CROSSING, "<crossing>", seed_override=seed))
    try:
        result = sim.run()
    finally:
        sim.close()
    assert result.stop_reason == "leader_at_goal"
    follower = [c for c in result.trajectory.contacts if c.robot == 1 or (c.kind == "robot" and c.other == 1)]
    assert follower == []
    assert "yield" in [modes[1] for modes in result.trajectory.modes]
