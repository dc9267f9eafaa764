"""What one robot knows about its team from the radio: leader election, failure detection and
the virtual leader of the hybrid formation (docs/hybrid.md).

Every robot broadcasts a :class:`~lfbullet.agents.messages.TeamMessage` each tick. From its own
inbox alone a robot keeps each team mate's last state and decides:

- **election**: the robot with the shortest horizontal (plan-view) distance to the goal leads,
  computed by everyone from the same broadcasts (a robot uses its own *broadcast* pose too, so
  all agree); ties go to the smaller name;
- **failure** of a mate: silent on the radio for ``timeout_s``, or commanding at least
  ``stall_speed_mps`` while its broadcast pose has moved less than ``stall_m`` for
  ``stall_s`` (its motors stopped). Nothing here reads ground truth or the world's faults;
- **virtual leader**: when the leader fails, a point takes its place — from where the leader was
  last seen, at its cruise speed, heading for the goal with the leader's turn-rate limit — and
  the formation is kept on it for ``virtual_s``; then the nearest live robot is elected.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from lfbullet.agents.messages import RadioWarnings, TeamMessage
from lfbullet.core.schema import spec_field
from lfbullet.core.types import Message, Pose2D, Twist, wrap_angle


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
    election_s: float = spec_field(
        0.1, doc="the first election, once every mate has been heard", unit="s", gt=0.0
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


class TeamRadio:
    """One robot's view of its team; call :meth:`hear` then :meth:`update` once per tick."""

    def __init__(
        self,
        name: str,
        goal: tuple[float, float],
        params: TeamParams,
        dt: float,
        turn_rate: float,
        heading_gain: float,
        goal_tolerance: float,
    ) -> None:
        self.name, self.goal, self.params, self.dt = name, goal, params, dt
        self.turn_rate, self.heading_gain, self.goal_tolerance = (
            turn_rate,
            heading_gain,
            goal_tolerance,
        )
        self.mates: dict[str, Mate] = {}
        self.leader: str | None = None
        self.failed_leader: str | None = None
        self.virtual: Pose2D | None = None
        self.virtual_cruise = 0.0
        self.virtual_since = -math.inf
        self.virtual_slot = (0.0, 0.0)
        self._virtual_twist = Twist(0.0, 0.0)
        self._own: TeamMessage | None = None
        self.radio = RadioWarnings("hybrid_formation")
        self._told: str | None = None  # a leader mates name while they count this robot failed
        self.events: list[tuple[float, str]] = []

    # -- radio ---------------------------------------------------------------------------
    def broadcast(
        self, pose: Pose2D, twist: Twist, slot: tuple[float, float], cruise: float
    ) -> TeamMessage:
        """The message this robot sends (remembered: the election uses it for this robot)."""
        failed = tuple(sorted(n for n, m in self.mates.items() if m.failed))
        self._own = TeamMessage(pose, twist, (slot[0], slot[1]), cruise, self.leader, failed)
        return self._own

    def hear(self, inbox: tuple[Message, ...], t: float) -> None:
        p = self.params
        for message in inbox:
            payload = message.payload
            if not isinstance(payload, TeamMessage):
                self.radio.note(message, "a TeamMessage")
                continue
            pose, twist = payload.pose, payload.twist
            mate = self.mates.get(message.sender)
            if mate is None:
                mate = Mate(
                    pose,
                    twist,
                    payload.slot,
                    payload.cruise,
                    message.sent_t,
                    (pose.x, pose.y),
                    message.sent_t,
                )
                self.mates[message.sender] = mate
            mate.pose, mate.twist, mate.heard_t = pose, twist, message.sent_t
            mate.slot, mate.cruise = payload.slot, payload.cruise
            if math.hypot(pose.x - mate.anchor[0], pose.y - mate.anchor[1]) > p.stall_m:
                mate.anchor, mate.anchor_t = (pose.x, pose.y), message.sent_t
            if abs(twist.v) < p.stall_speed_mps:
                mate.anchor_t = message.sent_t  # not commanded to move: no evidence of a stall
            if self.name in payload.failed and payload.leader:
                self._told = payload.leader

    def _has_failed(self, mate: Mate, t: float) -> bool:
        p = self.params
        return mate.failed or t - mate.heard_t > p.timeout_s or mate.anchor_t < t - p.stall_s

    # -- decisions -----------------------------------------------------------------------
    def update(self, t: float) -> None:
        """Mark failed mates; elect, or replace a failed leader by the virtual leader."""
        if self.params.detect_failures:
            for mate in self.mates.values():
                mate.failed = self._has_failed(mate, t)
        if self._told is not None and self.leader == self.name:
            # The team counts this robot failed (it stalled while leading) and follows another.
            self.events.append((t, f"stood down for {self._told}"))
            self.leader = self._told
        self._told = None
        if self.leader is None and self.virtual is None:
            if t + 1e-9 >= self.params.election_s:
                self._elect(t)
            return
        if self.virtual is not None:
            self._advance_virtual()
            if t + 1e-9 >= self.virtual_since + self.params.virtual_s:
                self._elect(t)
            return
        leader = self.mates.get(self.leader) if self.leader != self.name else None
        if leader is not None and leader.failed:
            self._start_virtual(leader, t)

    def alive(self) -> dict[str, Mate]:
        return {n: m for n, m in self.mates.items() if not m.failed}

    def _elect(self, t: float) -> None:
        candidates = {n: m.pose for n, m in self.alive().items()}
        if self._own is not None:
            candidates[self.name] = self._own.pose
        gx, gy = self.goal
        self.leader = min(
            candidates, key=lambda n: (math.hypot(gx - candidates[n].x, gy - candidates[n].y), n)
        )
        if self.virtual is not None:
            self.events.append((t, f"elected {self.leader}"))
        self.virtual = None

    def _start_virtual(self, leader: Mate, t: float) -> None:
        """The virtual leader starts where the leader was last seen (carried on if it went
        silent while moving, where it stopped if it stalled)."""
        silent = t - leader.heard_t > self.params.timeout_s
        start = carried(leader.pose, leader.twist, t - leader.heard_t) if silent else leader.pose
        self.failed_leader, self.leader = self.leader, None
        self.virtual, self.virtual_since = start, t
        self.virtual_cruise, self.virtual_slot = leader.cruise, leader.slot
        self.events.append((t, f"virtual leader for {self.failed_leader}"))

    def _advance_virtual(self) -> None:
        """One tick of the virtual leader: the leader's plan (to the goal) without its eyes."""
        v = self.virtual
        assert v is not None
        dx, dy = self.goal[0] - v.x, self.goal[1] - v.y
        if math.hypot(dx, dy) <= 0.5 * self.goal_tolerance:
            self._virtual_twist = Twist(0.0, 0.0)
            return
        error = wrap_angle(math.atan2(dy, dx) - v.yaw)
        omega = max(-self.turn_rate, min(self.turn_rate, self.heading_gain * error))
        twist = Twist(self.virtual_cruise * max(0.0, math.cos(error)), omega)
        self.virtual = carried(v, twist, self.dt)
        self._virtual_twist = twist

    def reference(self, t: float) -> Reference | None:
        """The formation's reference now (None while electing or for the leader itself)."""
        if self.virtual is not None:
            return Reference("virtual", self.virtual, self._virtual_twist, self.virtual_slot)
        if self.leader is None or self.leader == self.name:
            return None
        mate = self.mates.get(self.leader)
        if mate is None:
            return None
        if mate.failed:  # not watching (detect_failures off) would not set it; hold still
            return Reference("leader", mate.pose, Twist(0.0, 0.0), mate.slot)
        dt = max(0.0, min(t - mate.heard_t, self.params.timeout_s))
        return Reference("leader", carried(mate.pose, mate.twist, dt), mate.twist, mate.slot)
