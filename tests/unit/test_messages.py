"""Typed radio messages: what each kind carries, and a message a stack cannot read becomes a
warning in results.json instead of a follower waiting silently."""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from lfbullet.agents.base import Agent
from lfbullet.agents.messages import (
    RadioWarnings,
    RankMessage,
    StateMessage,
    TeamMessage,
    pose_of,
    twist_of,
)
from lfbullet.core import registry
from lfbullet.core.types import AgentOutput, Message, Pose2D, Twist, WheelCommand
from lfbullet.results.runner import run
from lfbullet.world import parse_world

POSE, TWIST = Pose2D(0.1, 0.2, 0.3), Twist(0.05, 0.1)


def test_every_kind_carries_a_pose_and_only_some_a_twist():
    kinds = [
        StateMessage(POSE, TWIST),
        RankMessage(POSE, 2),
        TeamMessage(POSE, TWIST, (0.0, 0.0), 0.07, None, ()),
    ]
    assert [pose_of(Message("a", 0.0, k)) for k in kinds] == [POSE] * 3
    assert [twist_of(Message("a", 0.0, k)) for k in kinds] == [TWIST, None, TWIST]
    assert pose_of(Message("a", 0.0, {"pose": [0, 0, 0]})) is None
    with pytest.raises(AttributeError):
        kinds[0].pose = POSE  # frozen: a message cannot be changed on its way


def test_a_note_is_made_once_per_sender_and_kind():
    notes = RadioWarnings("formation_follower")
    for sender in ("a", "a", "b"):
        notes.note(Message(sender, 0.0, RankMessage(POSE, 1)), "its leader's twist")
    taken = notes.take()
    assert len(taken) == 2 and "RankMessage from a" in taken[0]
    assert notes.take() == ()


@dataclass(frozen=True)
class _NoParams:
    pass


@pytest.fixture
def dict_leader():
    """A user's leader stack that broadcasts a plain dict (as stacks did before typed messages)."""
    saved = dict(registry.stacks())

    @registry.register_stack("dict_leader", _NoParams, doc="broadcasts a dict")
    class DictLeader(Agent):
        def tick(self, obs):  # noqa: ANN001, ANN202
            return AgentOutput(WheelCommand(1.0, 1.0), broadcast={"pose": [0.0, 0.0, 0.0]})

    yield
    registry.stacks().clear()
    registry.stacks().update(saved)


def test_a_follower_that_cannot_read_its_leader_says_so_in_the_results(dict_leader):
    world = parse_world(
        """
name: unreadable_leader
sim: {duration_s: 1.0, stop: duration, engine: kinematic}
arena: {size: [2.0, 2.0]}
robots:
  - {name: lead, role: leader, pose: [0.0, 0.0, 0.0]}
  - {name: f1, role: follower, pose: [-0.2, 0.0, 0.0]}
formation: {type: leader_follower, offsets: {f1: [-0.2, 0.0]}}
agents: {leader: {stack: dict_leader}, follower: {stack: formation_follower}}
""",
        "unreadable.yaml",
    )
    warnings = run(world)["warnings"]
    assert [w for w in warnings if "radio" in w] == [
        "f1: radio: formation_follower cannot read a dict from lead (needs a pose)"
    ]


def test_a_hybrid_robot_notes_a_leader_that_speaks_another_kind():
    """Another reader, another kind: the hybrid election hears a route-planner-style leader."""
    from lfbullet.agents.team_radio import TeamRadio
    from lfbullet.agents.team_state import TeamParams

    team = TeamRadio("b", (2.0, 0.0), TeamParams(), 0.05, 2.0, 2.5, 0.1)
    team.hear((Message("a", 0.1, StateMessage(POSE, TWIST)),), 0.15)
    notes = team.radio.take()
    assert notes == (
        "radio: hybrid_formation cannot read a StateMessage from a (needs a TeamMessage)",
    )
    assert "a" not in team.mates  # not taken for a team mate it cannot follow
