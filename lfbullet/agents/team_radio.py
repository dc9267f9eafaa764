"""What one robot knows about its team from the radio: leader election, failure detection and
the virtual leader of the hybrid formation (docs/hybrid.md).

Every robot broadcasts a :class:`~lfbullet.agents.messages.TeamMessage` each tick (its heartbeat,
naming whom it takes for the leader). From its own inbox alone a robot keeps each team mate's
last state and decides:

- **failure** of a mate: *silent* on the radio for ``timeout_s`` (it counts again as soon as it
  is heard), or *stalled*: commanding at least ``stall_speed_mps`` while its broadcast pose has
  moved less than ``stall_m`` for ``stall_s`` (its motors stopped; kept until it has moved
  ``recover_m`` from where it stalled). Nothing here reads ground truth or the world's faults;
- **first election**: the robot with the shortest horizontal (plan-view) distance to the goal
  leads (the paper's rule), computed by everyone from the same broadcasts (a robot uses its own
  *broadcast* pose too, so all agree); ties go to the smaller name;
- **lease**: a leader keeps the lead while it is heard and not stalled (no re-election because
  another robot came nearer the goal: hysteresis), and every robot claiming the lead names
  itself in its heartbeat;
- **bully rule** (Garcia-Molina 1982, "Elections in a distributed computing system", IEEE Trans.
  Computers C-31(1)): when two live robots claim the lead (after a partition or blackout
  heals), the smaller name wins, the other stands down; every robot follows the smallest-named
  live claimant it hears. Names are static, so every robot that hears the same claimants picks
  the same leader on the same tick;
- **virtual leader**: when the leader fails, a point takes its place — from where the leader was
  last seen, at its cruise speed, heading for the goal with the leader's turn-rate limit — for
  ``virtual_s``; then the live robot nearest the goal is elected (paper's rule, ties by name; if
  the elected robot does not claim within ``timeout_s`` the smallest live name claims);
- **hearing nobody**: a follower that hears no mate at all keeps the virtual leader (it cannot
  tell a radio outage from the loss of its team; the virtual leader continues the leader's
  plan) until the virtual leader reaches the goal, and only then leads alone; a leader that
  hears nobody keeps leading. So an outage costs a follower two mode changes (follow →
  virtual → follow) and no leader is elected during it.
"""

from __future__ import annotations

import math

from lfbullet.agents.messages import RadioWarnings, TeamMessage
from lfbullet.agents.team_state import Mate, Reference, TeamParams, carried
from lfbullet.core.types import Message, Pose2D, Twist, wrap_angle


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
        self.told_failed = False  # a heard mate counts this robot stalled (never claims then)
        self.own_stalled = False  # its own pose has not followed its commands (motors gone)
        self._own_anchor: tuple[float, float, float] | None = None  # (x, y, since t)
        self._own_stall_xy = (0.0, 0.0)
        self._deaf = False  # heard nobody while on the virtual leader (an outage)
        self._rejoined_t = -math.inf  # when it last followed a claimant heard after an outage
        self.took_over_t = -math.inf  # when it last claimed the lead after a failure or outage
        self._elected: str | None = None  # whom this robot's election chose, until it claims
        self._elected_t = -math.inf
        self._heard_since = -math.inf  # since when it hears at least one mate (after silence)
        self._started = False  # the first election is done
        self._quiet_t: float | None = None  # since when it hears no mate at all
        self._silent_t: float | None = None  # since when its virtual leader's leader is silent
        self.events: list[tuple[float, str]] = []

    # -- radio ---------------------------------------------------------------------------
    def broadcast(
        self,
        pose: Pose2D,
        twist: Twist,
        slot: tuple[float, float],
        cruise: float,
        t: float | None = None,
        slots: tuple[tuple[str, tuple[float, float]], ...] = (),
    ) -> TeamMessage:
        """The message this robot sends (remembered: the election uses it for this robot).
        ``failed`` lists the mates it counts stalled (a silent one cannot hear it anyway), and
        itself once its own pose has not followed its commands (:meth:`_watch_self`, when
        ``t`` is given)."""
        if t is not None and self.params.detect_failures:
            self._watch_self(pose, twist, t)
        stalled = [n for n, m in self.mates.items() if m.stalled]
        failed = tuple(sorted([*stalled, self.name] if self.own_stalled else stalled))
        own = (slot[0], slot[1])
        self._own = TeamMessage(pose, twist, own, cruise, self.leader, failed, slots)
        return self._own

    def _watch_self(self, pose: Pose2D, twist: Twist, t: float) -> None:
        """The stall test a mate applies to this robot (:meth:`_watch`), on its own pose: a
        robot commanding at least ``stall_speed_mps`` whose pose moved less than ``stall_m``
        over ``stall_s`` knows its motors are gone — it does not wait for the radio to tell
        it, which it cannot while the radio is out. Kept until it moved ``recover_m``."""
        p = self.params
        if self.own_stalled:
            moved = math.hypot(pose.x - self._own_stall_xy[0], pose.y - self._own_stall_xy[1])
            if moved > p.recover_m:
                self.own_stalled, self._own_anchor = False, None
            return
        anchor = self._own_anchor
        if anchor is None or math.hypot(pose.x - anchor[0], pose.y - anchor[1]) > p.stall_m:
            anchor = (pose.x, pose.y, t)
        if abs(twist.v) < p.stall_speed_mps:
            anchor = (anchor[0], anchor[1], t)  # not commanded to move: no evidence
        self._own_anchor = anchor
        if t - anchor[2] > p.stall_s + 1e-9:
            self.own_stalled, self._own_stall_xy = True, (pose.x, pose.y)
            self.events.append((t, "own motors stalled"))

    def hear(self, inbox: tuple[Message, ...], t: float) -> None:
        p = self.params
        told = False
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
            mate.slot, mate.cruise, mate.claim = payload.slot, payload.cruise, payload.leader
            mate.slots = payload.slots
            if math.hypot(pose.x - mate.anchor[0], pose.y - mate.anchor[1]) > p.stall_m:
                mate.anchor, mate.anchor_t = (pose.x, pose.y), message.sent_t
            if abs(twist.v) < p.stall_speed_mps:
                mate.anchor_t = message.sent_t  # not commanded to move: no evidence of a stall
            told = told or self.name in payload.failed
            if message.sender in payload.failed and not mate.stalled:  # it knows it stalled
                mate.stalled, mate.stall_xy = True, (pose.x, pose.y)
        if inbox:
            self.told_failed = told

    def _silent(self, mate: Mate, t: float) -> bool:
        return t - mate.heard_t > self.params.timeout_s + 1e-9

    def _watch(self, mate: Mate, t: float) -> None:
        """Update a mate's stall (kept until it moved ``recover_m``) and its failed flag."""
        p = self.params
        if mate.stalled:
            if math.hypot(mate.pose.x - mate.stall_xy[0], mate.pose.y - mate.stall_xy[1]) > (
                p.recover_m
            ):
                mate.stalled = False
        elif mate.anchor_t < mate.heard_t - p.stall_s:  # judged on what was heard
            mate.stalled, mate.stall_xy = True, (mate.pose.x, mate.pose.y)
        mate.silent = self._silent(mate, t)
        mate.failed = mate.stalled or mate.silent

    # -- decisions -----------------------------------------------------------------------
    def update(self, t: float) -> None:
        """Mark failed mates; elect, keep the lease, settle rival claims (bully), or replace a
        failed leader by the virtual leader."""
        if self.params.detect_failures:
            for mate in self.mates.values():
                self._watch(mate, t)
        heard = [n for n, m in self.mates.items() if not self._silent(m, t)]
        if not heard:
            self._quiet_t = t if self._quiet_t is None else self._quiet_t
            self._heard_since = math.inf
            self._deaf = self._deaf or self.virtual is not None
        elif self._heard_since == math.inf or self._heard_since == -math.inf:
            self._heard_since = t
        if heard:
            self._quiet_t = None
        if not self._started:
            if t + 1e-9 >= self.params.election_s and self._own is not None:
                self._elect(t, first=True)
                self._started = self.leader is not None
            return
        claimants = sorted(
            n for n in heard if self.mates[n].claim == n and not self.mates[n].failed
        )
        if self.leader == self.name:
            if self.own_stalled:
                self._stand_down(t, claimants, "own motors stalled")
            elif self.told_failed and self.params.detect_failures:
                self._stand_down(t, claimants, "counted failed")
            elif claimants and claimants[0] < self.name:
                self._stand_down(t, claimants, f"bully: {claimants[0]} outranks")
            return
        if claimants:  # follow the smallest-named live claimant (joins, or settles rivals)
            if self.leader != claimants[0]:
                self._follow(t, claimants[0])
            return
        if self.virtual is not None:
            self._advance_virtual(t)
            self._virtual_decision(t, heard)
            return
        leader = self.mates.get(self.leader) if self.leader is not None else None
        if leader is None or (leader.failed and self.params.detect_failures):
            self._start_virtual(leader, t)
            if self._deaf:  # found failed just after an outage: the election starts now
                self._virtual_decision(t, heard)

    def _follow(self, t: float, leader: str) -> None:
        if self.virtual is not None:
            self.events.append((t, f"follows {leader}"))
        elif self.leader is not None and self.leader != leader:
            self.events.append((t, f"follows {leader} (was {self.leader})"))
        if self._deaf:
            self._rejoined_t = t
        self.leader, self.virtual, self._elected, self._deaf = leader, None, None, False

    def _stand_down(self, t: float, claimants: list[str], why: str) -> None:
        self.events.append((t, f"stood down ({why})"))
        if claimants:
            self.leader = claimants[0]
        else:
            self.leader = None
            self._start_virtual(None, t)

    def _virtual_decision(self, t: float, heard: list[str]) -> None:
        """While the virtual leader leads: elect once ``virtual_s`` is over (among the mates
        heard for ``election_s``) — or, after an outage (it heard nobody while on the virtual
        leader, which has led through the outage already) and nobody claims, as soon as it has
        heard mates for ``election_s``, so that the team has one leader within a second of the
        radio returning; hearing nobody, lead alone once the virtual leader is at the goal."""
        p = self.params
        if t + 1e-9 < self.virtual_since + p.virtual_s and not (heard and self._deaf):
            return
        if not heard:
            v = self.virtual
            assert v is not None
            at_goal = math.hypot(self.goal[0] - v.x, self.goal[1] - v.y)
            if at_goal <= 0.5 * self.goal_tolerance and not self.counted_failed():
                self._claim(t, "alone, the virtual leader is at the goal")
            return
        if t + 1e-9 < self._heard_since + p.election_s:
            return
        if self._elected is None:
            self._elect(t)
        elif t - self._elected_t > p.timeout_s:
            # The elected robot did not claim (the mates' views differed): the smallest live
            # name claims (bully), the same on every robot.
            candidates = [n for n in heard if not self.mates[n].failed]
            if not self.counted_failed():
                candidates.append(self.name)
            if candidates and min(candidates) == self.name:
                self._claim(t, "bully: no claimant")

    def _claim(self, t: float, why: str) -> None:
        self.events.append((t, f"leads ({why})"))
        self.leader, self.virtual, self._elected, self._deaf = self.name, None, None, False
        self.took_over_t = t

    def counted_failed(self) -> bool:
        """This robot knows, or a heard mate says, that its motors are gone: it never claims."""
        return self.own_stalled or (self.told_failed and self.params.detect_failures)

    def alive(self) -> dict[str, Mate]:
        return {n: m for n, m in self.mates.items() if not m.failed}

    def stalled(self) -> dict[str, Mate]:
        """Mates counted stalled that are still heard: bodies standing where they radio."""
        return {n: m for n, m in self.mates.items() if m.stalled and not m.silent}

    def _elect(self, t: float, first: bool = False) -> None:
        """The live robot nearest the goal (broadcast poses, ties by name)."""
        candidates = {n: m.pose for n, m in self.alive().items()}
        if self._own is not None and not self.counted_failed():
            candidates[self.name] = self._own.pose
        if not candidates:
            return
        gx, gy = self.goal
        chosen = min(
            candidates, key=lambda n: (math.hypot(gx - candidates[n].x, gy - candidates[n].y), n)
        )
        if first:
            self.leader = chosen
        elif chosen == self.name:
            self._claim(t, "elected")
        else:
            self._elected, self._elected_t = chosen, t
            self.events.append((t, f"elected {chosen}"))

    def _start_virtual(self, leader: Mate | None, t: float) -> None:
        """The virtual leader starts where the leader was last seen (carried on if it went
        silent while moving, where it stopped if it stalled); with no leader known (a robot
        standing down), where this robot stands, at its own cruise speed."""
        if leader is None:
            own = self._own
            assert own is not None
            start, cruise, slot = own.pose, own.cruise, own.slot
        else:
            silent = t - leader.heard_t > self.params.timeout_s
            start = (
                carried(leader.pose, leader.twist, t - leader.heard_t) if silent else leader.pose
            )
            cruise, slot = leader.cruise, leader.slot
        self._silent_t = t if leader is not None and silent and not leader.stalled else None
        if self.leader is not None and self.leader != self.name:
            self.failed_leader = self.leader
        self.leader, self._elected = None, None
        self.virtual, self.virtual_since = start, t
        # A leader found stalled just after an outage (its motors stopped while it stood for
        # the outage, which it finds only when it drives again): the virtual leader has stood
        # through the outage already, so elect as after one (no virtual_s over again).
        p = self.params
        self._deaf = t - self._rejoined_t <= p.stall_s + 2.0 * p.timeout_s + 1e-9
        self.virtual_cruise, self.virtual_slot = cruise, slot
        self.events.append((t, f"virtual leader for {self.failed_leader}"))

    def holding(self, t: float) -> bool:
        """A mate heard before has gone silent (not stalled) less than ``hold_s`` ago: the
        formation cannot be checked, so its reference stands (Egerstedt & Hu 2001, "Formation
        constrained multi-agent control": the virtual leader moves on only while the
        formation error is small; silence is taken for an unknown, large error). A leader
        stands for a silent follower (not for a silent rival claimant: a new leader does not
        wait for the old one); a virtual leader stands while it stands for a silent leader or
        while this robot hears nobody (an outage of everyone: the leader and the followers
        stop on the same tick and take up the plan where they left it)."""
        p = self.params
        if self.virtual is not None:
            since = [x for x in (self._silent_t, self._quiet_t) if x is not None]
            return bool(since) and t + 1e-9 < min(since) + p.hold_s
        return any(
            m.silent and not m.stalled and m.claim != n and t - m.heard_t < p.timeout_s + p.hold_s
            for n, m in self.mates.items()
        )

    def _advance_virtual(self, t: float) -> None:
        """One tick of the virtual leader: the leader's plan (to the goal) without its eyes;
        it stands while :meth:`holding`."""
        v = self.virtual
        assert v is not None
        dx, dy = self.goal[0] - v.x, self.goal[1] - v.y
        if math.hypot(dx, dy) <= 0.5 * self.goal_tolerance or self.holding(t):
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
