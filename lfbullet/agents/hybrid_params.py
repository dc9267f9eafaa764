"""The hybrid formation stack's world-file parameters (``agents.ROLE`` of a role running
``hybrid_formation``; docs/hybrid.md, docs/world_format.md)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from lfbullet.agents.online_pso import OnlinePsoParams
from lfbullet.agents.team_state import TeamParams
from lfbullet.control.barrier import BarrierParams
from lfbullet.control.offset_point import (
    OffsetPointLaw,
)
from lfbullet.core.schema import spec_field
from lfbullet.planning.potential import (
    PotentialParams,
)

Strategy = Literal["hybrid", "leader_following", "potential_field"]


@dataclass(frozen=True)
class HybridParams:
    strategy: Strategy = spec_field(
        "hybrid", doc="hybrid, leader_following (law only) or potential_field (field only)"
    )
    speed_mps: float = spec_field(0.08, doc="the leader's cruise speed", unit="m/s", gt=0.0)
    follower_speed_mps: float = spec_field(
        0.11, doc="followers' speed limit in the open", unit="m/s", gt=0.0
    )
    speedup: float = spec_field(
        0.25,
        doc="followers' speed limit rises by this share near obstacles and at corners",
        ge=0.0,
    )
    corner_rate: float = spec_field(
        0.6, doc="leader turn rate at which followers are at a corner", unit="rad/s", gt=0.0
    )
    heading_gain: float = spec_field(
        2.5, doc="turn rate per radian of heading error (field driving)", unit="1/s", gt=0.0
    )
    max_turn_rate: float = spec_field(3.0, doc="turn-rate limit", unit="rad/s", gt=0.0)
    law: OffsetPointLaw = spec_field(factory=OffsetPointLaw, doc="the offset-point law (a1, a2)")
    potential: PotentialParams = spec_field(
        factory=lambda: PotentialParams(repulsion_gain=0.015, influence_m=0.2, min_distance_m=0.02),
        doc="attraction (ξ, d*) and saturated repulsion (D, l_t, l_x) of the field",
    )
    vortex_share: float = spec_field(
        0.6, doc="share of the repulsion turned sideways (field driving)", ge=0.0, le=1.0
    )
    avoid_gain: float = spec_field(
        0.6, doc="followers: steered-point velocity per unit of repulsion", unit="m/s", ge=0.0
    )
    max_correction_mps: float = spec_field(
        0.08, doc="followers: limit of the law's pull towards the slot", unit="m/s", gt=0.0
    )
    wait_gain: float = spec_field(
        4.0,
        doc="the leader's speed is divided by 1 + wait_gain × mean follower lag",
        unit="1/m",
        ge=0.0,
    )
    reform_s: float = spec_field(
        8.0,
        doc="after taking over the lead, how long the new leader waits for its followers",
        unit="s",
        ge=0.0,
    )
    reform_m: float = spec_field(
        0.15,
        doc="while reforming, the new leader stops when a follower is this far off its slot "
        "(full speed at 0)",
        unit="m",
        gt=0.0,
    )
    reassign: bool = spec_field(
        True,
        doc="hybrid: a new leader re-forms the team about itself (takes the failed leader's "
        "slot; the followers get the slots nearest it, by least squared distance)",
    )
    stop_m: float = spec_field(
        0.02, doc="ring range ahead where the leader stops", unit="m", ge=0.0
    )
    slow_m: float = spec_field(0.1, doc="ring range ahead where the leader slows", unit="m", gt=0.0)
    detour: bool = spec_field(
        True,
        doc="hybrid followers: shift slots off a stalled mate's body, and go round whatever "
        "holds them still for stuck_s (half a turn round a stalled body, the side with room)",
    )
    stuck_s: float = spec_field(
        2.0, doc="a follower held this long short of its slot takes the way round", unit="s", gt=0.0
    )
    stuck_m: float = spec_field(
        0.03, doc="moving less than this over stuck_s counts as held", unit="m", gt=0.0
    )
    detour_s: float = spec_field(
        6.0,
        doc="longest a follower drives to one detour waypoint before it heads for its slot again",
        unit="s",
        gt=0.0,
    )
    barrier: BarrierParams = spec_field(
        factory=BarrierParams, doc="hybrid: safety barrier certificates on every command"
    )
    team: TeamParams = spec_field(factory=TeamParams, doc="election and failure detection")
    pso: OnlinePsoParams = spec_field(factory=OnlinePsoParams, doc="online PSO of own parameters")

    def __post_init__(self) -> None:
        if not self.stop_m < self.slow_m:
            raise ValueError(f"stop_m ({self.stop_m:g}) must be below slow_m ({self.slow_m:g})")
