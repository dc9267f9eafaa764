"""``formation_follower``: hold a formation slot behind the leader, avoiding obstacles.

The leader's pose and twist arrive over the radio each tick (``{"pose", "twist"}``); the last
message is carried forward to now with the unicycle model (latency, dropped messages). The slot
is this robot's ``formation_offset`` in the leader's frame and the Cartesian leader–follower law
of docs/algorithms.md §5.2 (:class:`~lfbullet.control.formation.CartesianLaw`) gives the Twist from
a
proportional or fuzzy error controller (``controller``, ``tuned_file``). Obstacles on the ring —
team mates' broadcast positions excluded — add the potential-field repulsion as a turn away and
slow the robot when they are straight ahead. The follower broadcasts its own pose so team mates
can tell it from an obstacle.

Two guards keep it off obstacles and off the leader. A slot behind the leader (negative along-
track offset) is taken on the leader's *trail* (``trail: true``, as in the route worlds): the law
tracks the point of the leader's radioed path that lies the offset's distance behind it, so the
follower cuts no corner the leader went round and waits while the leader turns on the spot, falling
behind its rigid slot when the way bends; it does so while obstacles are within ``trail_m`` on the
ring and for ``trail_hold_s`` after (in the open the rigid slot is kept). With the leader closer
than ``leader_gap_m`` (surface to surface) in front, the follower does not move towards it; closer
than half that, it backs away.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from lfbullet.agents.base import Agent, AgentContext
from lfbullet.agents.messages import RadioWarnings, RankMessage, pose_of, twist_of
from lfbullet.agents.route_planner import front_range
from lfbullet.control.formation import CartesianLaw, ProportionalController, slot_reference
from lfbullet.control.fuzzy import FuzzyConfig
from lfbullet.control.wheels import twist_to_wheels
from lfbullet.core.registry import register_stack
from lfbullet.core.robot_model import EPUCK
from lfbullet.core.schema import spec_field
from lfbullet.core.types import (
    AgentOutput,
    Observation,
    Pose2D,
    RangeScan,
    Twist,
    WheelCommand,
    wrap_angle,
    wrap_angles,
)
from lfbullet.perception.mates import without_mates
from lfbullet.perception.movers import MoverParams, MoverTracker, ring_points
from lfbullet.planning.potential import PotentialParams, repulsion
from lfbullet.planning.velocity_obstacle import Motion, Surroundings, choose_motion
from lfbullet.world.tuned_files import (
    TUNED_FILE_DOC,
    TunedFile,
    check_choice,
    make_error_controller,
)

MATE_RADIUS_M = EPUCK.body_radius_m + 0.04  # ring hits this close to a radioed mate are the mate
_AHEAD_COS = 0.5  # a team mate within ±60° of the heading is in front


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
    tuned_file: str | None = spec_field(
        None, doc=TUNED_FILE_DOC + " gains or fuzzy", file=TunedFile
    )
    avoid_gain: float = spec_field(
        60.0, doc="turn rate per unit of sensed repulsion (lateral part)", unit="rad/s", ge=0.0
    )
    potential: PotentialParams = spec_field(
        factory=lambda: PotentialParams(influence_m=0.12),
        doc="repulsion of obstacles sensed on the ring",
    )
    stop_m: float = spec_field(0.02, doc="ring range ahead at which forward motion stops", unit="m")
    slow_m: float = spec_field(0.08, doc="ring range ahead where slowing starts", unit="m")
    max_turn_rate: float = spec_field(3.0, doc="turn-rate limit", unit="rad/s")
    trail: bool = spec_field(
        False, doc="take a slot behind the leader on the leader's path near obstacles"
    )
    trail_m: float = spec_field(
        0.2, doc="ring range within which obstacles switch to the trail", unit="m", ge=0.0
    )
    trail_hold_s: float = spec_field(3.0, doc="the trail is kept this long after", unit="s", ge=0.0)
    trail_spacing_m: float = spec_field(
        0.01, doc="spacing of the remembered leader positions", unit="m", ge=1e-4
    )
    queue_spacing_m: float = spec_field(
        0.15,
        doc="on the trail, follower k of the formation queues k times this far behind the leader",
        unit="m",
        gt=0.0,
    )
    leader_gap_m: float = spec_field(
        0.05,
        doc="surface gap to the leader within which the follower does not close in",
        unit="m",
        ge=0.0,
    )
    back_off_mps: float = spec_field(
        0.03,
        doc="reverse speed when the leader is closer than half leader_gap_m",
        unit="m/s",
        ge=0.0,
    )

    avoid_movers: bool = spec_field(
        True, doc="give way to moving obstacles tracked on the ring (velocity obstacle)"
    )
    movers: MoverParams = spec_field(factory=MoverParams, doc="moving-obstacle tracking")
    dodge_mps: float = spec_field(
        0.1, doc="fastest forward speed the velocity-obstacle rule may pick", unit="m/s", ge=0.0
    )

    def __post_init__(self) -> None:
        check_choice(self.controller, self.tuned_file)


class Trail:
    """The leader's recent positions, one per ``spacing`` metres, in a fixed buffer."""

    def __init__(self, length: int, spacing: float) -> None:
        self.xy = np.zeros((length, 2))
        self.count = 0
        self.spacing = spacing

    def add(self, x: float, y: float) -> None:
        n = self.count
        if n and math.hypot(x - self.xy[n - 1, 0], y - self.xy[n - 1, 1]) < self.spacing:
            return
        if n == len(self.xy):
            self.xy[:-1] = self.xy[1:]
            n -= 1
        self.xy[n] = x, y
        self.count = n + 1

    def behind(self, head: Pose2D, back: float) -> Pose2D | None:
        """The point ``back`` m behind ``head`` along the trail, heading down it; None if short."""
        pts = np.vstack([[head.x, head.y], self.xy[: self.count][::-1]])
        seg = np.hypot(*np.diff(pts, axis=0).T)
        run = np.cumsum(seg)
        k = int(np.searchsorted(run, back))
        if k >= len(seg) or seg[k] <= 0.0:
            return None
        a = (run[k] - back) / seg[k]  # fraction of segment k from its far end
        near, far = pts[k], pts[k + 1]
        x, y = far + a * (near - far)
        return Pose2D(float(x), float(y), math.atan2(near[1] - far[1], near[0] - far[0]))


@register_stack(
    "formation_follower",
    FormationFollowerParams,
    doc="follower: §5.2 leader–follower law on the radioed leader state, ring avoidance",
    needs=("leader",),
    broadcasts=True,
)  # needs: keeps its slot relative to the one leader
class FormationFollower(Agent):
    def __init__(self, context: AgentContext, params: FormationFollowerParams) -> None:
        super().__init__(context, params)
        self.estimator = context.new_estimator()
        self.controller = make_error_controller(
            params.controller, params.gains, params.fuzzy, params.tuned_file
        )
        self.offset = context.formation_offset or (-0.15, 0.0)
        self.rank = context.formation_rank or 1
        self._ranks: dict[str, int] = {}
        self._leader: tuple[Pose2D, Twist, float] | None = None
        self._mates: dict[str, tuple[float, float, float]] = {}
        self._avoid = np.zeros(2)
        self._front = self._rear = math.inf
        self._near_until = -math.inf
        self._t = 0.0
        self._scan: RangeScan | None = None
        self._tracker = MoverTracker(params.movers)
        self._radio = RadioWarnings("formation_follower")
        self._trail = Trail(int(math.ceil(1.0 / params.trail_spacing_m)), params.trail_spacing_m)

    def _read_inbox(self, obs: Observation) -> None:
        for message in obs.inbox:
            pose = pose_of(message)
            if pose is None:
                self._radio.note(message, "a pose")
                continue
            self._mates[message.sender] = (pose.x, pose.y, pose.yaw)
            leader = message.sender == self.context.leader_name
            rank = message.payload.rank if isinstance(message.payload, RankMessage) else 1
            self._ranks[message.sender] = 0 if leader else rank
            if leader:
                twist = twist_of(message)
                if twist is None:
                    self._radio.note(message, "its leader's twist")
                    continue
                self._leader = (pose, twist, message.sent_t)
                self._trail.add(pose.x, pose.y)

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
        broadcast = RankMessage(pose, self.rank)
        if obs.ring is not None:
            mates = [m[:2] for m in self._mates.values()]
            scan = without_mates(obs.ring, pose, mates, MATE_RADIUS_M)
            # Only what lies ahead turns the robot: a turn away from an obstacle behind it
            # would fight the law's turn towards the slot and can pin the robot in place.
            ahead = replace(scan, hits=scan.hits & (np.abs(scan.angles) < 0.5 * math.pi))
            self._avoid = repulsion(ahead, p.potential)
            self._front = front_range(scan)
            behind = replace(scan, angles=wrap_angles(scan.angles + math.pi))
            self._rear = front_range(behind)
            self._scan = scan
            if p.avoid_movers:
                hidden = np.asarray(mates, dtype=float).reshape(-1, 2)
                self._tracker.update(pose, scan, obs.t, hidden, MATE_RADIUS_M)
            if np.any(scan.hits & (scan.ranges < p.trail_m)):
                self._near_until = obs.t + p.trail_hold_s
        self._t = obs.t
        if self._leader is None:
            return AgentOutput(
                WheelCommand(0.0, 0.0), broadcast, "wait", pose, warnings=self._radio.take()
            )
        leader, leader_twist = self._leader_now(obs.t)
        reference = self._reference(leader, leader_twist)
        twist = p.law.command(pose, *reference, self.controller)
        omega = twist.omega + p.avoid_gain * float(self._avoid[1])
        omega = max(-p.max_turn_rate, min(p.max_turn_rate, omega))
        v = self._give_way(pose, twist.v)
        mode = "avoid" if float(np.hypot(*self._avoid)) > 0.0 else "formation"
        if p.avoid_movers:
            choice = self._dodge(pose, Motion(v, omega), reference, obs.t)
            if choice is not None:  # the team-mate rules still bind the dodge
                v, omega = self._give_way(pose, choice.v, make_room=False), choice.omega
                mode = "give_way"
        room = self._front if v > 0.0 else self._rear
        v *= max(0.0, min(1.0, (room - p.stop_m) / (p.slow_m - p.stop_m)))
        command = twist_to_wheels(Twist(v, omega), self.context.geometry)
        return AgentOutput(command, broadcast, mode, pose, warnings=self._radio.take())

    def _dodge(
        self,
        pose: Pose2D,
        wanted: Motion,
        reference: tuple[Pose2D, Twist, tuple[float, float]],
        t: float,
    ) -> Motion | None:
        """The velocity-obstacle motion around the tracked movers (None: ``wanted`` is safe).

        The preferred velocity is the slot's velocity plus the gap to the slot over the
        look-ahead, u* = v_slot + (slot − p)/horizon_s, at most ``dodge_mps``; static obstacles
        are the latest scan's hits that are not on a mover."""
        p = self.params
        positions, velocities = self._tracker.movers(t)
        if len(positions) == 0 or self._scan is None:
            return None
        points = ring_points(pose, self._scan)[self._scan.hits]
        if len(points):
            to_mover = np.hypot(*(points[:, None] - positions[None]).transpose(2, 0, 1))
            points = points[np.all(to_mover > 2.0 * p.movers.radius_m, axis=1)]
        leader, twist, offset = reference
        slot = slot_reference(
            np.array([leader.x, leader.y, leader.yaw]), twist.v, twist.omega, np.asarray(offset)
        )
        preferred = float(slot.speed) * np.array([math.cos(slot.heading), math.sin(slot.heading)])
        preferred += (
            np.array([slot.x, slot.y], dtype=float) - (pose.x, pose.y)
        ) / p.movers.horizon_s
        norm = float(np.hypot(*preferred))
        if norm > p.dodge_mps:
            preferred *= p.dodge_mps / norm
        names = list(self._mates)
        mates = np.array([self._mates[n][:2] for n in names]).reshape(-1, 2)
        mate_velocities = np.zeros_like(mates)
        if self.context.leader_name in names:  # the leader's radioed state, carried to now
            i = names.index(self.context.leader_name)
            moved, lead = self._leader_now(t)
            mates[i] = moved.x, moved.y
            mate_velocities[i] = lead.v * math.cos(moved.yaw), lead.v * math.sin(moved.yaw)
        around = Surroundings(positions, velocities, mates, mate_velocities, points)
        limits = (p.dodge_mps, p.back_off_mps, p.max_turn_rate)
        return choose_motion(pose, wanted, preferred, limits, around, p.movers)

    def _reference(self, leader: Pose2D, twist: Twist) -> tuple[Pose2D, Twist, tuple[float, float]]:
        """(pose, twist, offset) the law tracks: the leader's, or this robot's queue place on
        the leader's trail (rank × queue_spacing_m behind it, at least the slot's own distance,
        on the track itself: slots beside the track may not fit between obstacles)."""
        back = -self.offset[0]
        if self.params.trail and back > 0.0 and self._near_until > self._t:
            place = max(back, self.rank * self.params.queue_spacing_m)
            point = self._trail.behind(leader, place)
            if point is not None:
                return point, Twist(twist.v, 0.0), (0.0, 0.0)
        return leader, twist, self.offset

    def _give_way(self, pose: Pose2D, v: float, make_room: bool = True) -> float:
        """Forward speed adjusted for team mates (radioed poses), two rules:

        - a mate in front (within ±60° of the heading) closer than ``leader_gap_m`` (surface to
          surface) stops forward motion, one behind stops reversing; a mate beside the robot
          does not, so two followers never wait for each other — unless it is closer than half
          the gap: then no motion towards it at all (two followers side by side, one turning
          into the other, touched: dense_clutter seed 3);
        - the robot makes room for a mate that has priority (the leader, then the followers in
          formation order) when it stands in that mate's way — within ±60° of the mate's
          heading and closer than ``leader_gap_m`` — or closer than half the gap in front:
          it drives away along its own axis at ``back_off_mps`` (not while dodging a mover:
          the velocity obstacle keeps clear of the mates then, and backing off along the axis
          can lead into the mover's way).
        """
        p = self.params
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        for name, (x, y, yaw) in self._mates.items():
            dx, dy = x - pose.x, y - pose.y
            distance = math.hypot(dx, dy)
            gap = distance - 2.0 * EPUCK.body_radius_m
            if gap >= p.leader_gap_m:
                continue
            along = c * dx + s * dy  # > 0: the mate is in front of this robot
            in_front = along > _AHEAD_COS * distance
            close = gap < 0.5 * p.leader_gap_m  # this near, beside is no exception either
            if in_front or (close and along > 0.0):
                v = min(v, 0.0)
            elif along < -_AHEAD_COS * distance or (close and along < 0.0):
                v = max(v, 0.0)  # behind: do not reverse into it either
            if not make_room or self._ranks.get(name, 0) >= self.rank:
                continue
            in_its_way = -(math.cos(yaw) * dx + math.sin(yaw) * dy) > _AHEAD_COS * distance
            if in_its_way or (in_front and gap < 0.5 * p.leader_gap_m):
                v = -p.back_off_mps if along > 0.0 else p.back_off_mps
        return v
