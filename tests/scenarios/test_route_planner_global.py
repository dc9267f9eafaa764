"""Closed loop, cost: global — whole-route DPSO on a known map: at the goal in every seed, no
contact, the leader's path near A*'s shortest (the independent yardstick)."""

from __future__ import annotations

import pytest

from lfbullet.results.document import build_results
from lfbullet.studies.planners import leader_shortest_path
from lfbullet.world import parse_world
from tests.helpers import run_world

LEADER = (
    "  leader: {stack: route_planner, planner: dpso, cost: global, map_known: true,"
    " particles: 50, iterations_per_tick: 50}\n"
)
TEAM = """
robots:
  - {name: leader, role: leader, pose: [START, 0.0, 0.0]}
  - {name: f1, role: follower, pose: [BEHIND, 0.0, 0.0]}
formation: {offsets: {f1: [-0.15, 0.0]}}
sensors:
  leader: {ring: {rays: 24, range_m: 0.4}}
  follower: {ring: {rays: 16, range_m: 0.3}}
agents:
"""
U_TRAP = """
name: small_u
sim: {duration_s: 60, stop: leader_at_goal}
arena: {size: [1.8, 1.2], walls: true}
goal: {position: [0.6, 0.0], tolerance: 0.06}
obstacles:
  - {shape: box, center: [0.15, 0.0], size: [0.04, 0.5], yaw: 0.0}
  - {shape: box, center: [-0.05, 0.23], size: [0.4, 0.04], yaw: 0.0}
  - {shape: box, center: [-0.05, -0.23], size: [0.4, 0.04], yaw: 0.0}
"""
# A pocket 0.8 m deep (twice the ring's 0.4 m reach) and wider than the U above.
DEEP_U = """
name: small_deep_u
sim: {duration_s: 80, stop: leader_at_goal}
arena: {size: [2.4, 1.6], walls: true}
goal: {position: [0.95, 0.0], tolerance: 0.06}
obstacles:
  - {shape: box, center: [0.5, 0.0], size: [0.04, 0.74], yaw: 0.0}
  - {shape: box, center: [0.1, 0.35], size: [0.8, 0.04], yaw: 0.0}
  - {shape: box, center: [0.1, -0.35], size: [0.8, 0.04], yaw: 0.0}
"""
# Not in the bundled worlds: a zigzag — two staggered walls from opposite arena walls, so the
# way goes up round the first and down round the second (the straight line meets both).
ZIGZAG = """
name: zigzag
sim: {duration_s: 80, stop: leader_at_goal}
arena: {size: [2.2, 1.4], walls: true}
goal: {position: [0.9, -0.45], tolerance: 0.06}
obstacles:
  - {shape: box, center: [-0.3, -0.2], size: [0.04, 1.0], yaw: 0.0}
  - {shape: box, center: [0.35, 0.2], size: [0.04, 1.0], yaw: 0.0}
"""


def scene(text: str, start: float, seed: int):  # noqa: ANN201
    team = TEAM.replace("START", str(start)).replace("BEHIND", str(start - 0.15))
    return parse_world(text + team + LEADER, "<scene>", seed_override=seed)


@pytest.mark.parametrize(
    ("text", "start"),
    [(U_TRAP, -0.6), (DEEP_U, -0.9), (ZIGZAG, -0.9)],
    ids=["u", "deep_u", "zigzag"],
)
@pytest.mark.parametrize("seed", [0, 1])
def test_global_dpso_reaches_the_goal_without_contact_near_the_shortest_path(text, start, seed):
    world = scene(text, start, seed)
    result = run_world(world)
    assert result.stop_reason == "leader_at_goal"
    assert list(result.trajectory.contacts) == []
    shortest = leader_shortest_path(world)
    assert shortest is not None
    doc = build_results(result, {})
    assert doc["robots"]["leader"]["path_length_m"] <= 1.25 * shortest
