"""Re-forming about a new leader (agents/reform.py), the leader's way out of the pocket between a
stalled body and an obstacle face (agents/body_detour.py) and the formation error of a team that
re-forms (studies/hybrid_metrics.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lfbullet.agents.messages import TeamMessage
from lfbullet.agents.reform import Reform, assign, nearest_slots, reformed_pattern
from lfbullet.agents.team_radio import TeamRadio
from lfbullet.agents.team_state import TeamParams
from lfbullet.core.types import Message, Pose2D, Twist
from tests.hybrid_agent import hybrid_agent

WEDGE = {"r1": (0.0, 0.0), "r2": (-0.2, 0.15), "r3": (-0.2, -0.15), "r4": (-0.4, 0.0)}


def test_the_slots_nearest_the_tip_are_kept_and_ties_are_all_offered():
    slots = list(WEDGE.values())
    assert set(nearest_slots(slots, (0.0, 0.0), 3)) == {(0.0, 0.0), (-0.2, 0.15), (-0.2, -0.15)}
    # Two robots: both wings are as near, so the assignment chooses between them.
    assert len(nearest_slots(slots, (0.0, 0.0), 2)) == 3
    assert reformed_pattern(slots, (0.0, 0.0), 2) == [(0.0, 0.0), (-0.2, -0.15)]
    # About a wing (a leader that led from a wing and lost a follower): its nearest neighbours.
    assert set(reformed_pattern(slots, (-0.2, 0.15), 3)) == {(-0.2, 0.15), (0.0, 0.0), (-0.4, 0.0)}


def test_the_new_leader_takes_the_tip_and_the_followers_the_wings_by_least_distance():
    """r1 (tip) stopped; r2 (left wing) leads. Before, r3 kept its slot 0.3 m to r2's right and
    r4 its slot behind: a one-sided formation. Re-formed: r3 (right, ahead of r4) on the right
    wing, r4 (behind) on the left one — whichever way the leader faces."""
    for yaw in (0.0, 1.0, -2.5):
        c, s = math.cos(yaw), math.sin(yaw)
        leader = Pose2D(1.0, 2.0, yaw)

        def world(x: float, y: float, c: float = c, s: float = s) -> tuple[float, float]:
            return (1.0 + c * x - s * y, 2.0 + s * x + c * y)

        # where r3 and r4 stand, in r2's frame: r3 0.3 m right, r4 0.2 m behind and 0.15 right
        got = assign(
            list(WEDGE.values()),
            (0.0, 0.0),
            leader,
            {"r3": world(0.0, -0.3), "r4": world(-0.2, -0.15)},
        )
        assert got == {"r3": (-0.2, -0.15), "r4": (-0.2, 0.15)}


def _message(sender, xy, slot, leader=None, failed=(), slots=(), v=0.07, t=10.0) -> Message:
    pose = Pose2D(xy[0], xy[1], 0.0)
    return Message(
        sender, t, TeamMessage(pose, Twist(v, 0.0), slot, 0.07, leader, tuple(failed), slots)
    )


def _view(name: str) -> TeamRadio:
    return TeamRadio(name, (2.0, 0.0), TeamParams(), 0.05, 2.0, 2.5, 0.1)


def test_a_leader_that_takes_over_radios_the_assignment_and_the_followers_take_it():
    """The leader r2 took over from r1 (stalled): it holds r1's slot and radios slots for r3
    and r4; r3, hearing it, takes its new slot. The first leader hands out nothing."""
    team = _view("r2")
    team.hear(
        (
            _message("r1", (0.2, -0.15), WEDGE["r1"], leader="r1", failed=("r1",)),
            _message("r3", (0.0, -0.3), WEDGE["r3"], leader="r2"),
            _message("r4", (-0.2, -0.15), WEDGE["r4"], leader="r2"),
        ),
        10.0,
    )
    team.update(10.0)
    reform = Reform("r2", WEDGE["r2"], enabled=True)
    team.leader, team.failed_leader, team.took_over_t = "r2", "r1", 9.0
    reform.update(team, Pose2D(0.0, 0.0, 0.0))
    assert reform.slot == WEDGE["r1"]
    assert dict(reform.assigned) == {"r3": (-0.2, -0.15), "r4": (-0.2, 0.15)}
    again = reform.assigned
    reform.update(team, Pose2D(0.05, 0.0, 0.0))  # no new take-over, nobody new stalled
    assert reform.assigned == again

    follower = _view("r4")
    follower.hear((_message("r2", (0.0, 0.0), WEDGE["r1"], leader="r2", slots=again),), 10.0)
    follower.leader = "r2"
    mine = Reform("r4", WEDGE["r4"], enabled=True)
    mine.update(follower, Pose2D(-0.2, -0.15, 0.0))
    assert mine.slot == (-0.2, 0.15)
    off = Reform("r4", WEDGE["r4"], enabled=False)  # paper_only: keeps its slot
    off.update(follower, Pose2D(-0.2, -0.15, 0.0))
    assert off.slot == WEDGE["r4"]

    first = Reform("r1", WEDGE["r1"], enabled=True)
    lead = _view("r1")
    lead.hear((_message("r2", (-0.2, 0.15), WEDGE["r2"], leader="r1", t=1.0),), 1.0)
    lead.leader = "r1"
    first.update(lead, Pose2D(0.0, 0.0, 0.0))
    assert first.assigned == () and first.slot == WEDGE["r1"]


def test_a_leader_in_the_pocket_of_a_stalled_body_and_a_face_leaves_away_from_the_body():
    """The new leader stands 0.11 m west of a box face (x = -0.5, from y = -0.2 up), the
    stalled old leader's body just north-west of it, the goal east: held, it heads for a point
    past the box's south corner (before: it orbited the body, towards the north-west, and in
    the sweep stayed in the pocket for 30 s or to the end of the run)."""
    agent = hybrid_agent()
    body = np.array([-0.68, 0.0])
    face = np.column_stack([np.full(7, -0.5), np.linspace(-0.2, 0.0, 7)])
    agent.detour.see(body[None], face)
    pose = Pose2D(-0.61, -0.12, 0.0)
    t, target = 0.0, (2.0, 0.0)
    while t < agent.params.stuck_s + 0.1:
        t = round(t + 0.05, 10)
        target = agent.detour.leader_target(pose, t, (1.15, 0.0), 0.1)
    assert target[1] < -0.2 and target[0] > -0.6


def test_the_error_of_a_re_formed_team_is_against_the_re_formed_pattern():
    """Three robots standing as a wedge's tip and wings, r2 at the tip: on the re-formed pattern
    (any robot on any slot) the error is nil; against their own old slots (r2 left wing, r3
    right wing, r4 behind: the measure before) it was not."""
    from lfbullet.studies.hybrid_metrics import pattern_error, shape_error, team_error

    slots = np.array(list(WEDGE.values()))
    c, s = math.cos(0.7), math.sin(0.7)
    stand = np.array([[5.0, 5.0], [0.0, 0.0], [-0.2, -0.15], [-0.2, 0.15]]) @ np.array(
        [[c, s], [-s, c]]
    )
    xy = stand[None].repeat(2, axis=0)
    working = np.array([[True, True, True, True], [False, True, True, True]])
    assert team_error(xy, slots, working, tip=0)[1] == pytest.approx(0.0, abs=1e-9)
    assert shape_error(xy, slots, working)[1] > 0.03
    # A robot off its slot still counts, whoever stands where.
    off = xy[1:, 1:].copy()
    off[0, 2] += [0.0, 0.1]
    assert (
        pattern_error(off, np.array(reformed_pattern(list(WEDGE.values()), (0.0, 0.0), 3)))[0]
        > 0.02
    )
