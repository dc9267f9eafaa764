"""The hybrid formation closed loop: a failed leader is replaced from the followers' own radio
(virtual leader within 1 s, then a newly elected leader who reaches the goal); plain
leader-following does not get past a stopped leader; an obstacle in the way is passed cleanly."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from lfbullet.studies.hybrid import variant_world
from lfbullet.world import WorldSpec, load_world
from tests.helpers import run_world, world

FAULT_S = 2.0


def _team(
    fault: str,
    strategy: str = "hybrid",
    obstacle: str = "",
    pso: bool = False,
    engine: str = "dynamic",
) -> WorldSpec:
    return world(f"""
name: hybrid_test
sim: {{duration_s: 25, stop: any_at_goal, engine: {engine}}}
arena: {{size: [3.0, 1.6]}}
goal: {{position: [0.3, 0.0], tolerance: 0.1}}
obstacles: [{obstacle}]
robots:
  - {{name: r1, role: member, pose: [-0.6, 0.0, 0.0]}}
  - {{name: r2, role: member, pose: [-0.8, 0.15, 0.0]}}
  - {{name: r3, role: member, pose: [-0.8, -0.15, 0.0]}}
formation: {{offsets: {{r1: [0.0, 0.0], r2: [-0.2, 0.15], r3: [-0.2, -0.15]}}}}
agents:
  member: {{stack: hybrid_formation, strategy: {strategy}, speed_mps: 0.1,
            pso: {{enabled: {str(pso).lower()}}}}}
sensors: {{member: {{ring: {{rays: 16, range_m: 0.3}}}}}}
faults: [{fault}]
""")


@pytest.mark.parametrize(
    "fault",
    [
        "{kind: motor_failure, robot: r1, start_s: 2.0}",
        "{kind: robot_removed, robot: r1, start_s: 2.0}",
        "{kind: radio_blackout, robot: r1, start_s: 2.0}",
    ],
)
def test_a_failed_leader_gives_way_to_a_virtual_then_an_elected_leader(fault):
    result = run_world(_team(fault))
    traj = result.trajectory
    modes = np.array(traj.modes)
    assert set(modes[5]) == {"lead", "follow"} and modes[5][0] == "lead"  # r1 nearest the goal
    virtual = np.flatnonzero(np.any(modes == "virtual", axis=1))
    assert len(virtual) and traj.t[virtual[0]] - FAULT_S <= 1.0
    later = modes[virtual[-1] + 1 :]
    assert np.any(later[:, 1:] == "lead")  # r2 or r3 took over
    assert result.stop_reason == "any_at_goal"


def test_plain_leader_following_does_not_get_past_a_stopped_leader():
    spec = _team("{kind: motor_failure, robot: r1, start_s: 2.0}", "leader_following")
    result = run_world(dataclasses.replace(spec, sim=dataclasses.replace(spec.sim, duration_s=15)))
    assert result.stop_reason == "duration"  # nobody reached the goal
    assert not np.any(np.array(result.trajectory.modes) == "virtual")


@pytest.mark.parametrize("pso", [False, True])
def test_the_team_passes_an_obstacle_in_its_way_without_touching_it(pso):
    box = "{shape: box, center: [-0.15, 0.0], size: [0.1, 0.3]}"
    result = run_world(_team("", obstacle=box, pso=pso))
    assert result.stop_reason == "any_at_goal"
    kinds = [c.kind for c in result.trajectory.contacts]
    assert "obstacle" not in kinds and "wall" not in kinds


def test_members_keep_clear_of_each_other_through_the_leader_hand_over():
    """The bundled leader-failure scene over the hand-over (motors stop at 15 s, virtual leader,
    new leader): the robots' bodies touch nothing — not each other, not the stopped leader, not
    an obstacle (before the safety barrier, r3 ran into r4 at 17.4 s behind the virtual leader)."""
    spec = load_world(
        Path(__file__).resolve().parents[2] / "worlds/hybrid_formation_leader_failure.yaml"
    )
    spec = variant_world(spec, "hybrid", 0)
    result = run_world(dataclasses.replace(spec, sim=dataclasses.replace(spec.sim, duration_s=22)))
    modes = np.array(result.trajectory.modes)
    assert np.any(modes == "virtual")  # the hand-over happened in the window
    touched = [
        (c.t, c.robot, c.kind) for c in result.trajectory.contacts if c.kind != "moving_obstacle"
    ]
    assert touched == []


def _leaders(modes: np.ndarray, working: list[int]) -> np.ndarray:
    """(T,) how many working robots lead (or stand at the goal as leader) at each tick."""
    return np.isin(modes[:, working], ("lead", "at_goal")).sum(axis=1)


@pytest.mark.parametrize(
    "faults, working",
    [
        ("{kind: radio_blackout, start_s: 2.0, end_s: 6.5}", [0, 1, 2]),  # everyone, long
        ("{kind: radio_blackout, start_s: 2.0, end_s: 2.3}", [0, 1, 2]),  # everyone, short
        ("{kind: radio_blackout, robot: r1, start_s: 1.5, end_s: 6.0}", [0, 1, 2]),  # the leader
        (  # everyone deaf while a follower's motors stop
            "{kind: radio_blackout, start_s: 2.0, end_s: 5.0}, "
            "{kind: motor_failure, robot: r3, start_s: 3.0}",
            [0, 1],
        ),
    ],
)
def test_after_a_blackout_one_leader_within_a_second_and_few_mode_changes(faults, working):
    """Before the election settled (bully rule, lease, virtual leader while hearing nobody),
    a blackout of everyone longer than timeout_s made each robot count every mate failed for
    good: all led at once, then cycled virtual / lead every 3 s (19–58 mode changes)."""
    spec = _team(faults, engine="kinematic")
    result = run_world(spec)
    traj = result.trajectory
    modes = np.array(traj.modes)[:-1]  # the last row is the end marker
    t = traj.t[: len(modes)]
    back = max(f.end_s or 0.0 for f in spec.faults if f.kind == "radio_blackout")
    after = t >= back + 1.0
    assert np.all(_leaders(modes, working)[after] == 1)
    changes = (modes[1:] != modes[:-1]).sum(axis=0)
    assert changes.max() <= 12
    assert result.stop_reason == "any_at_goal"


def test_a_column_gets_past_its_stopped_leader_without_touching_it():
    """An unseen scene: a column of three, the front robot's motors stop at 3 s right in the
    way. r2 (now nearest the goal) leads round it; r3's slot behind r2 swings across the
    stopped body — it is shifted off the body and r3 goes round (the body stays in the ring's
    view once failed). Nobody touches anything; the team reaches the goal."""
    spec = world("""
name: hybrid_column
sim: {duration_s: 45, stop: any_at_goal, engine: kinematic}
arena: {size: [3.0, 1.6]}
goal: {position: [0.6, 0.0], tolerance: 0.1}
robots:
  - {name: r1, role: member, pose: [-0.6, 0.0, 0.0]}
  - {name: r2, role: member, pose: [-0.8, 0.0, 0.0]}
  - {name: r3, role: member, pose: [-1.0, 0.0, 0.0]}
formation: {offsets: {r1: [0.0, 0.0], r2: [-0.2, 0.0], r3: [-0.4, 0.0]}}
agents:
  member: {stack: hybrid_formation}
sensors: {member: {ring: {rays: 16, range_m: 0.3}}}
faults: [{kind: motor_failure, robot: r1, start_s: 3.0}]
""")
    result = run_world(spec)
    assert result.stop_reason == "any_at_goal"
    assert [(c.t, c.robot, c.kind) for c in result.trajectory.contacts] == []
    modes = np.array(result.trajectory.modes)[:-1]
    assert np.any(modes[:, 1] == "lead")
    changes = (modes[1:] != modes[:-1]).sum(axis=0)
    assert changes[1:].max() <= 12


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_a_follower_wedged_by_its_stopped_leader_against_a_box_gets_out(side):
    """An unseen scene (and its mirror): the leader's motors stop at 3.6 s, 0.18 m (centre to
    face) short of a box; a follower whose slot lies beside the box runs into the pocket
    between the stopped body and the box face. The gap between the bodies (0.11 m) fits the
    follower's body but not the safety barrier's clearances on both sides, so before the orbit
    the follower detoured into the gap again and again and stayed there to the end of the run.
    Now, held beside a stalled body, it goes round the body's far side and catches up."""
    y = 0.15 * side
    spec = world(f"""
name: hybrid_pocket
sim: {{duration_s: 45, stop: any_at_goal, engine: kinematic}}
arena: {{size: [2.6, 1.6]}}
goal: {{position: [0.7, 0.0], tolerance: 0.1}}
obstacles: [{{shape: box, center: [-0.05, {-0.1 * side}], size: [0.2, 0.6]}}]
robots:
  - {{name: r1, role: member, pose: [-0.6, 0.0, 0.0]}}
  - {{name: r2, role: member, pose: [-0.8, {-y}, 0.0]}}
  - {{name: r3, role: member, pose: [-0.8, {y}, 0.0]}}
formation: {{offsets: {{r1: [0.0, 0.0], r2: [-0.2, {-y}], r3: [-0.2, {y}]}}}}
agents:
  member: {{stack: hybrid_formation}}
sensors: {{member: {{ring: {{rays: 16, range_m: 0.3}}}}}}
faults: [{{kind: motor_failure, robot: r1, start_s: 3.6}}]
""")
    result = run_world(spec)
    assert result.stop_reason == "any_at_goal"
    assert [(c.t, c.robot, c.kind) for c in result.trajectory.contacts] == []
    end = result.trajectory.pose[-1, :, :2]
    assert end[0, 0] < -0.3  # the leader stopped before the box
    assert end[1, 0] > 0.1  # the wedged follower is past the box (it stayed at x = -0.25)
    assert np.hypot(*(end[1] - end[2])) < 0.4  # and with the new leader at the goal


@pytest.mark.parametrize(
    "faults, working",
    [
        ("{kind: motor_failure, robot: r3, start_s: 2.0}", [0, 1]),  # a follower's motors
        (  # the leader taken out while a follower's ring reads nothing
            "{kind: robot_removed, robot: r1, start_s: 3.0}, "
            "{kind: sensor_dropout, robot: r2, sensor: ring, start_s: 2.5, end_s: 5.0}",
            [1, 2],
        ),
        (  # the leader's motors stop while everyone is deaf
            "{kind: radio_blackout, start_s: 0.5, end_s: 3.0}, "
            "{kind: motor_failure, robot: r1, start_s: 1.0}",
            [1, 2],
        ),
    ],
)
def test_other_and_combined_faults_end_with_one_leader_at_the_goal_untouched(faults, working):
    result = run_world(_team(faults, engine="kinematic"))
    assert result.stop_reason == "any_at_goal"
    assert [(c.t, c.robot, c.kind) for c in result.trajectory.contacts] == []
    modes = np.array(result.trajectory.modes)[:-1]
    assert _leaders(modes, working)[-1] == 1
    assert (modes[1:] != modes[:-1]).sum(axis=0)[working].max() <= 12
