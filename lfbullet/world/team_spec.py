"""Formations of a world file (formation): leader-follower offsets and swarm teams with their
slots, graph edges, Mataric friends and goals."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from lfbullet.core.layout import Vec2
from lfbullet.core.robot_model import EPUCK
from lfbullet.core.schema import spec_field


@dataclass(frozen=True)
class FriendSpec:
    """A Mataric follower's target: keep ``friend`` at this range and bearing (own frame)."""

    friend: str = spec_field(doc="the team mate this robot positions itself relative to")
    range_m: float = spec_field(doc="desired range to the friend", unit="m", gt=0.0)
    bearing: float = spec_field(
        doc="desired bearing of the friend in this robot's frame, in (-pi, pi] (left positive)",
        unit="rad",
    )


@dataclass(frozen=True)
class TeamSpec:
    """One team: a formation (a leader and followers) or, without a leader, a flock."""

    name: str = spec_field(doc="team name (results.json reports the team's metrics under it)")
    leader: str | None = spec_field(None, doc="the team's leader (null: a flock, no leader)")
    members: tuple[str, ...] = spec_field(
        (), doc="the team's other robots (default: the robots named in slots)"
    )
    goal: Vec2 | None = spec_field(
        None, doc="the team's migration goal (default: the world's goal)", unit="m"
    )
    tolerance: float | None = spec_field(
        None,
        doc="the leader is at the team goal this close (default: the world goal's, else 0.05)",
        unit="m",
        gt=0.0,
    )
    slots: dict[str, Vec2] = spec_field(
        factory=dict,
        doc="per follower: place relative to the leader in the world frame (formation metric "
        "target; the Laplacian ranges are the distances between slots)",
        unit="m",
    )
    edges: tuple[tuple[str, str], ...] = spec_field(
        (),
        doc="Laplacian neighbour graph: [a, b] pairs; an edge with the leader is heard by the "
        "follower only (the leader never takes part)",
    )
    friends: dict[str, FriendSpec] = spec_field(
        factory=dict, doc="Mataric friend graph: per follower, its friend and target"
    )
    flock_spacing_m: float = spec_field(
        0.2,
        doc="flocking metric: target distance between flock mates (below 1 m; the seed group's "
        "compute_metrics_flocking.m: 0.082)",
        unit="m",
        gt=0.0,
        le=0.99,
    )
    metric_v_max_mps: float = spec_field(
        EPUCK.max_speed_mps,
        doc="swarm metrics' top speed v_max in v = ||Δx̄|| / (v_max Δt) (e-puck: 6.28 rad/s × "
        "0.0205 m; the seed group's formation metric: 6.28 × 0.02 = 0.1256)",
        unit="m/s",
        gt=0.0,
    )


@dataclass(frozen=True)
class FormationSpec:
    type: Literal["leader_follower"] = spec_field("leader_follower", doc="formation law family")
    offsets: dict[str, Vec2] = spec_field(
        factory=dict,
        doc="per follower: desired position in the leader's frame; with no robot of role "
        "leader, per robot: its slot in the formation's frame (the team elects its leader)",
        unit="m",
    )
    teams: tuple[TeamSpec, ...] = spec_field(
        (), doc="swarm teams: formations with neighbour graphs and targets, or flocks"
    )
