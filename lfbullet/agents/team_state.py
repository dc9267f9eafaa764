"""What a robot's radio keeps about its team: the team parameters (world-file keys), each
mate's last radioed state and the reference the formation keeps to (docs/hybrid.md). The
decisions made from them (election, failure detection, the virtual leader) are
:mod:`lfbullet.agents.team_radio`'s."""

from __future__ import annotations

import math
from dataclasses import dataclass

from lfbullet.core.schema import spec_field
from lfbullet.core.types import Pose2D, Twist, wrap_angle


@dataclass(frozen=True)
class TeamParams:
    detect_failures: bool = spec_field(
        True, doc="watch the leader and replace it by a virtual leader when it fails"
    )
    timeout_s: float = spec_field(
        0.5, doc="a mate silent this long on the radio has failed", unit="s", gt=0.0
    )
    stall_s: float = spec_field(
        0.75, doc="a mate commanding motion without moving this long has failed", unit="s", gt=0.0
    )
    stall_m: float = spec_field(
        0.004, doc="moving less than this counts as not moving", unit="m", gt=0.0
    )
    stall_speed_mps: float = spec_field(
        0.02, doc="commanded speed above which a mate should be moving", unit="m/s", gt=0.0
    )
    virtual_s: float = spec_field(
        3.0,
        doc="how long the virtual leader leads before a new leader is elected",
        unit="s",
        ge=0.0,
    )
    recover_m: float = spec_field(
        0.03, doc="a stalled mate counts again once it moved this far", unit="m", gt=0.0
    )
    election_s: float = spec_field(
        0.1,
        doc="the first election, and any after an outage, once mates were heard this long",
        unit="s",
        gt=0.0,
    )
    hold_s: float = spec_field(
        8.0,
        doc="a mate gone silent (not stalled) holds the formation's reference still this long: "
        "the virtual leader of a silent leader, or of a robot hearing nobody, stands; a leader "
        "missing a follower stands (0: the paper's virtual leader carries on at once)",
        unit="s",
        ge=0.0,
    )


@dataclass
class Mate:
    """The last radioed state of one team mate, and the evidence on whether it still works."""

    pose: Pose2D
    twist: Twist
    slot: tuple[float, float]
    cruise: float
    heard_t: float
    anchor: tuple[float, float]
    anchor_t: float
    failed: bool = False
    silent: bool = False
    stalled: bool = False
    stall_xy: tuple[float, float] = (0.0, 0.0)
    claim: str | None = None  # whom its last heartbeat named leader
    slots: tuple[tuple[str, tuple[float, float]], ...] = ()  # its assignment, if it re-formed


@dataclass(frozen=True)
class Reference:
    """What the formation keeps to now: the leader's (or virtual leader's) pose, twist, slot."""

    kind: str  # "leader" | "virtual"
    pose: Pose2D
    twist: Twist
    slot: tuple[float, float]


def carried(pose: Pose2D, twist: Twist, dt: float) -> Pose2D:
    """``pose`` carried ``dt`` seconds along the arc of ``twist`` (radio latency)."""
    mid = pose.yaw + 0.5 * twist.omega * dt
    return Pose2D(
        pose.x + twist.v * dt * math.cos(mid),
        pose.y + twist.v * dt * math.sin(mid),
        wrap_angle(pose.yaw + twist.omega * dt),
    )
