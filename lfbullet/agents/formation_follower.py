"""``formation_follower``: hold a formation slot behind the leader, avoiding obstacles.

The leader's pose and twist arrive over the radio each tick (``{"pose", "twist"}``); the last
message is carried forward to now with the unicycle model (latency, dropped messages). The slot
is this robot's ``formation_offset`` in the leader's frame and the Cartesian leader–follower law
of ALGORITHMS §5.2 (:class:`~lfbullet.control.formation.CartesianLaw`) gives the Twist from a
proportional or fuzzy error controller (``controller``, ``tuned_file``). Obstacles on the ring —
team mates' broadcast positions excluded — add the potential-field repulsion as a turn away and
slow the robot when they are straight ahead. The follower broadcasts its own pose so team mates
can tell it from an obstacle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from lfbullet.agents.base import Agent, AgentContext
from lfbullet.agents.registry import register_stack
from lfbullet.agents.route_planner import front_range
from lfbullet.control.drive import TUNED_FILE_DOC, check_choice, make_error_controller
from lfbullet.control.formation import CartesianLaw, ProportionalController
from lfbullet.control.fuzzy import FuzzyConfig
from lfbullet.control.wheels import twist_to_wheels
from lfbullet.planning.potential import PotentialParams, repulsion
from lfbullet.sim.robot import BODY_RADIUS_M
from lfbullet.types import (
    AgentOutput,
    Observation,
    Pose2D,
    RangeScan,
    Twist,
    WheelCommand,
    wrap_angle,
)
from lfbullet.world.spec import spec_field

_MATE_RADIUS_M = BODY_RADIUS_M + 0.025


@dataclass(frozen=True)
class FormationFollowerParams:
    law: CartesianLaw = spec_field(factory=CartesianLaw, doc="§5.2 Cartesian leader–follower law")
    gains: ProportionalController = spec_field(
        factory=ProportionalController, doc="gains on the along-track and heading errors"
    )
    controller: Literal["proportional", "fuzzy"] = spec_field(
        "proportional", doc="error controller of the law: proportional (gains) or fuzzy"
    )
    fuzzy: FuzzyConfig = spec_field(factory=FuzzyConfig, doc="fuzzy controller parameters")
    tuned_file: str | None = spec_field(None, doc=TUNED_FILE_DOC + " gains or fuzzy")
    avoid_gain: float = spec_field(
        60.0, doc="turn rate per unit of sensed repulsion (lateral part)", unit="rad/s"
    )
    potential: PotentialParams = spec_field(
        factory=lambda: PotentialParams(influence_m=0.12),
        doc="repulsion of obstacles sensed on the ring",
    )
    stop_m: float = spec_field(0.02, doc="ring range ahead at which forward motion stops", unit="m")
    slow_m: float = spec_field(0.08, doc="ring range ahead where slowing starts", unit="m")
    max_turn_rate: float = spec_field(3.0, doc="turn-rate limit", unit="rad/s")

    def __post_init__(self) -> None:
        check_choice(self.controller, self.tuned_file)


def _without_mates(scan: RangeScan, pose: Pose2D, mates: list[tuple[float, float]]) -> RangeScan:
    """The scan with hits on team mates (within _MATE_RADIUS_M of their position) removed."""
    if not mates:
        return scan
    heading = scan.angles + pose.yaw
    reach = scan.origin_radius_m + scan.ranges
    hx, hy = pose.x + reach * np.cos(heading), pose.y + reach * np.sin(heading)
    m = np.asarray(mates)
    near = np.hypot(hx[:, None] - m[None, :, 0], hy[:, None] - m[None, :, 1]) < _MATE_RADIUS_M
    hits = scan.hits & ~np.any(near, axis=1)
    return replace(scan, hits=hits, ranges=np.where(hits, scan.ranges, scan.max_range_m))


@register_stack(
    "formation_follower",
    FormationFollowerParams,
    doc="follower: §5.2 leader–follower law on the radioed leader state, ring avoidance",
)
class FormationFollower(Agent):
    def __init__(self, context: AgentContext, params: FormationFollowerParams) -> None:
        super().__init__(context, params)
        self.estimator = context.new_estimator()
        self.controller = make_error_controller(
            params.controller, params.gains, params.fuzzy, params.tuned_file
        )
        self.offset = context.formation_offset or (-0.15, 0.0)
        self._leader: tuple[Pose2D, Twist, float] | None = None
        self._mates: dict[str, tuple[float, float]] = {}
        self._avoid = np.zeros(2)
        self._front = math.inf

    def _read_inbox(self, obs: Observation) -> None:
        for message in obs.inbox:
            payload = message.payload
            if "pose" in payload:
                self._mates[message.sender] = tuple(payload["pose"][:2])
            if message.sender == self.context.leader_name and "twist" in payload:
                x, y, yaw = payload["pose"]
                v, omega = payload["twist"]
                self._leader = (Pose2D(x, y, yaw), Twist(v, omega), message.sent_t)

    def _leader_now(self, t: float) -> tuple[Pose2D, Twist]:
        """The last leader state carried forward to time t along its arc."""
        assert self._leader is not None
        pose, twist, sent = self._leader
        dt = max(0.0, t - sent)
        mid = pose.yaw + 0.5 * twist.omega * dt
        moved = Pose2D(
            pose.x + twist.v * dt * math.cos(mid),
            pose.y + twist.v * dt * math.sin(mid),
            wrap_angle(pose.yaw + twist.omega * dt),
        )
        return moved, twist

    def tick(self, obs: Observation) -> AgentOutput:
        p = self.params
        pose = self.estimator.update(obs)
        self._read_inbox(obs)
        broadcast = {"pose": [pose.x, pose.y, pose.yaw]}
        if obs.ring is not None:
            scan = _without_mates(obs.ring, pose, list(self._mates.values()))
            self._avoid = repulsion(scan, p.potential)
            self._front = front_range(scan)
        if self._leader is None:
            return AgentOutput(WheelCommand(0.0, 0.0), broadcast, "wait", pose)
        leader, leader_twist = self._leader_now(obs.t)
        twist = p.law.command(pose, leader, leader_twist, self.offset, self.controller)
        omega = twist.omega + p.avoid_gain * float(self._avoid[1])
        omega = max(-p.max_turn_rate, min(p.max_turn_rate, omega))
        clear = (self._front - p.stop_m) / (p.slow_m - p.stop_m)
        v = twist.v * max(0.0, min(1.0, clear)) if twist.v > 0.0 else twist.v
        mode = "avoid" if float(np.hypot(*self._avoid)) > 0.0 else "formation"
        command = twist_to_wheels(Twist(v, omega), self.context.geometry)
        return AgentOutput(command, broadcast, mode, pose)
