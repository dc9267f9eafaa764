"""Closed loop: the DPSO leader leaves a U-trap and reaches the goal with its follower behind."""

from __future__ import annotations

import pytest

from lfbullet.world import parse_world
from tests.helpers import run_world

U_TRAP = """
name: small_u
sim: {duration_s: 60, stop: leader_at_goal}
arena: {size: [1.8, 1.2], walls: true}
goal: {position: [0.6, 0.0], tolerance: 0.06}
obstacles:
  - {shape: box, center: [0.15, 0.0], size: [0.04, 0.5], yaw: 0.0}
  - {shape: box, center: [-0.05, 0.23], size: [0.4, 0.04], yaw: 0.0}
  - {shape: box, center: [-0.05, -0.23], size: [0.4, 0.04], yaw: 0.0}
robots:
  - {name: leader, role: leader, pose: [-0.6, 0.0, 0.0]}
  - {name: f1, role: follower, pose: [-0.75, 0.0, 0.0]}
formation: {offsets: {f1: [-0.15, 0.0]}}
sensors:
  leader: {ring: {rays: 24, range_m: 0.4}}
  follower: {ring: {rays: 16, range_m: 0.3}}
"""


@pytest.mark.parametrize("seed", [0, 1])
def test_default_leader_escapes_a_u_trap_without_static_collisions(seed):
    world = parse_world(U_TRAP, "<u>", seed_override=seed)
    assert world.agents["leader"].stack == "route_planner"
    assert world.agents["leader"].params.planner == "dpso"
    result = run_world(world)
    assert result.stop_reason == "leader_at_goal"
    static = [c for c in result.trajectory.contacts if c.kind in ("obstacle", "wall")]
    assert static == []
    assert result.budgets["leader"]["iterations"] == 5 * (len(result.trajectory.t) - 1)


def test_a_collapsed_gpso_swarm_holds_the_leader_still_and_reports_failure():
    """Krohling's GPSO has no velocity memory: its swarm collapses onto the robot. The leader
    must hold still (not spin on a waypoint it is standing on) and say it failed."""
    text = U_TRAP.replace(
        "stop: leader_at_goal}",
        "stop: leader_at_goal}\nagents:\n"
        "  leader: {stack: route_planner, planner: gpso, stall_s: 4.0}",
    )
    result = run_world(parse_world(text, "<u>"))
    assert result.stop_reason == "agent_failed"
    assert result.trajectory.t[-1] < 60.0 - 1.0
    leader_modes = [modes[0] for modes in result.trajectory.modes]
    assert "hold" in leader_modes


@pytest.mark.parametrize("seed", [0, 1])
def test_leader_finishes_on_a_goal_off_its_obstacle_memory_cell_centre(seed):
    """The cost-to-goal is lowest at the goal cell's centre (2.2 cm from this goal): with a tight
    tolerance the leader must still drive onto the goal itself, not stop at the centre."""
    text = (
        "name: tight_goal\nsim: {duration_s: 30, stop: leader_at_goal}\narena: {size: [2.0, 2.0]}\n"
        "goal: {position: [0.4, 0.0], tolerance: 0.02}\n"
        "robots: [{name: leader, role: leader, pose: [-0.4, 0.0, 0.0]}]\n"
        f"seed: {seed}\n"
    )
    result = run_world(parse_world(text, "<tight>"))
    assert result.stop_reason == "leader_at_goal"
