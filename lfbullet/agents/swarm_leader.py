"""``swarm_leader``: a formation leader that migrates to its team's goal on its own estimate.

Seed-group leader (subsumption, :mod:`lfbullet.agents.swarm_base`): the migration layer steers
along the urge v* = w(d) (g − p̂) with p̂ from the role's estimator (the encoder + 1 Hz GPS EKF by
default) and the unicycle mapping of :func:`~lfbullet.control.flocking.velocity_to_twist`; the
weight grows near the goal so the leader does not crawl in (course: w doubles within 2 m and
again within 1 m), capped at ``max_speed_mps`` so the followers can keep up. It stops within
half the goal tolerance of the goal on its estimate (a margin for the estimate's error).

Crossing rule (teams meeting head-on, offset or at an angle; on by default, ``detour_m: 0``
turns it off): by default the rule of the road (``detour_to: give_way``,
:mod:`lfbullet.control.give_way`): head-on, the sideways detour below; crossing, the leader with
the other on its right waits for it. The sideways detour (``detour_to: away``, the old rule):
while another team's leader is heard ahead (|bearing| < π/2) closer than ``detour_range_m``, the
goal is moved ``detour_m`` sideways of the line to it, away from that leader (right when it is
dead ahead: :func:`~lfbullet.control.flocking.detour_side`); the side is chosen when the leader
is first heard close ahead (the temporary goal is fixed then) and kept until it is behind or
far, then the goal is restored. ``detour_to: left`` always detours to the left of the line (+y
for a leader heading east).
Formation feedback (``feedback``, :mod:`lfbullet.control.formation_feedback`; Ögren, Egerstedt
& Hu 2002): the speed limit is scaled down while a team mate is heard far from its slot, so the
leader waits for a mate held up by a rock or a crossing instead of leaving it behind (on by
default; ``feedback: {slack_m: 0}`` is the paper's plain leader).
The paper's MW = 0.03 through the course's leader mapping (u = 0.2 · 6.28 · ||v*||) is
w = 0.0377 1/s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from lfbullet.agents.base import AgentContext
from lfbullet.agents.swarm_base import SubsumedAgent, SubsumedParams, heard
from lfbullet.control.flocking import (
    boosted_weight,
    detour_goal,
    detour_side,
    migration_velocity,
    velocity_to_twist,
)
from lfbullet.control.formation_feedback import FeedbackParams, MateLag
from lfbullet.control.give_way import Encounter, RivalTrack, encounter, has_crossed
from lfbullet.core.registry import register_stack
from lfbullet.core.schema import spec_field
from lfbullet.core.types import (
    AgentOutput,
    Observation,
    Pose2D,
    RangeBearing,
    Twist,
    WheelCommand,
)


@dataclass(frozen=True)
class SwarmLeaderParams(SubsumedParams):
    migration_weight: float = spec_field(
        0.0377, doc="migration urge per metre to the goal", unit="1/s", gt=0.0
    )
    boost_radius_m: float = spec_field(
        2.0,
        doc="the weight doubles within this distance of the goal and doubles again within half",
        unit="m",
        ge=0.0,
    )
    heading_gain: float = spec_field(
        3.14, doc="turn rate per radian of bearing", unit="1/s", gt=0.0
    )
    max_speed_mps: float = spec_field(0.06, doc="forward speed limit", unit="m/s", gt=0.0)
    detour_m: float = spec_field(
        0.8,
        doc="crossing rule: the goal moves this far sideways while another leader is close "
        "ahead (0: off)",
        unit="m",
        ge=0.0,
    )
    detour_to: Literal["away", "left", "give_way"] = spec_field(
        "give_way",
        doc="crossing rule side: away from the other leader (right when it is dead ahead), "
        "always left of the line to the goal, or give_way: the rule of the road (head-on: "
        "away; crossing: the leader with the other on its right waits, the other keeps on)",
    )
    give_way_window_s: float = spec_field(
        3.0,
        doc="give_way: the other leader's course is estimated over this long",
        unit="s",
        gt=0.0,
    )
    give_way_clear_m: float = spec_field(
        0.6,
        doc="give_way: wait until the other leader is this far left of the line of travel",
        unit="m",
        ge=0.0,
    )
    detour_range_m: float = spec_field(
        2.0, doc="crossing rule: another leader closer than this is close", unit="m", ge=0.0
    )
    feedback: FeedbackParams = spec_field(
        factory=FeedbackParams, doc="formation feedback: slow down while a mate is off its slot"
    )


def _oncoming(ping: RangeBearing | None, within: float) -> bool:
    """Another leader heard ahead of this one (|bearing| < π/2) and closer than ``within``."""
    return ping is not None and ping.range_m < within and abs(ping.bearing) < 0.5 * math.pi


@register_stack(
    "swarm_leader",
    SwarmLeaderParams,
    doc="formation leader: migrates to the team goal on its estimate; Braitenberg subsumption",
    needs=("team_goal", "leads"),
)  # needs: a goal to migrate to (it idles without); one leader per team
class SwarmLeader(SubsumedAgent):
    def __init__(self, context: AgentContext, params: SwarmLeaderParams) -> None:
        super().__init__(context, params)
        self.estimator = context.new_estimator()
        team = context.team
        self.goal = team.goal if team is not None and team.goal else context.goal
        self.tolerance = team.goal_tolerance if team is not None else context.goal_tolerance
        self.rivals = team.other_leaders if team is not None else ()
        self.detour: tuple[float, float] | None = None  # the crossing rule's temporary goal
        slots = {m: (dx, dy) for m, dx, dy in team.mate_slots} if team is not None else {}
        self.lag = MateLag(params.feedback, slots)
        self.track = RivalTrack(params.give_way_window_s)
        self.meeting: tuple[Encounter, str] | None = None  # the encounter and the other leader

    def tick(self, obs: Observation) -> AgentOutput:
        p = self.params
        pose = self.estimator.update(obs)
        if self.goal is None:
            return AgentOutput(WheelCommand(0.0, 0.0), mode="idle", estimate=pose)
        goal = self.goal
        pings = heard(obs)
        share = self._wait_share(pings, pose.yaw, obs.dt)
        goal, give_way = self._crossing_rule(pose, goal, pings, obs.dt)
        if give_way:
            share = 0.0
        distance = math.hypot(goal[0] - pose.x, goal[1] - pose.y)
        if distance <= 0.5 * self.tolerance:  # on its estimate: keep a margin
            return self.arbitrate(obs, Twist(0.0, 0.0), "at_goal", pose)
        weight = boosted_weight(p.migration_weight, distance, p.boost_radius_m)
        twist = velocity_to_twist(migration_velocity(pose, goal, weight), p.heading_gain)
        limit = share * p.max_speed_mps
        mode = "migrate" if share >= 1.0 else "wait"
        return self.arbitrate(obs, Twist(min(twist.v, limit), twist.omega), mode, pose)

    def _crossing_rule(
        self, pose: Pose2D, goal: tuple[float, float], pings: dict[str, RangeBearing], dt: float
    ) -> tuple[tuple[float, float], bool]:
        """The goal to steer for (the detour's while one is on) and whether to wait, giving way
        to another team's leader crossing from the right (``detour_to: give_way``)."""
        p = self.params
        heard_rivals = {r: pings[r] for r in self.rivals if r in pings}
        if p.detour_to == "give_way":
            self.track.update(
                pose, {r: (q.range_m, q.bearing) for r, q in heard_rivals.items()}, dt
            )
        close = [q for q in heard_rivals.values() if _oncoming(q, p.detour_range_m)]
        if not (p.detour_m and close):
            self.detour, self.meeting = None, None
            return goal, False
        nearest = min(close, key=lambda ping: ping.range_m)
        if self.meeting is None:
            self.meeting = self._encounter(pose, nearest)
            if self.meeting is None:  # the other leader's course is not known yet
                return goal, False
        kind, rival = self.meeting
        if kind == "give_way":
            ping = pings.get(rival, nearest)
            if has_crossed(ping.range_m, ping.bearing, p.give_way_clear_m):
                return goal, False
            if self.track.course(rival) is not None:
                return goal, True
            self.meeting = ("head_on", rival)  # it stopped: pass it as an obstacle
        if self.meeting[0] == "head_on":
            if self.detour is None:
                side = 1.0 if p.detour_to == "left" else detour_side(nearest.bearing)
                self.detour = detour_goal(pose, goal, p.detour_m, side)
            return self.detour, False
        return goal, False  # stand on

    def _encounter(self, pose: Pose2D, ping: RangeBearing) -> tuple[Encounter, str] | None:
        """Head-on, give way or stand on (``detour_to: away | left``: always head-on)."""
        if self.params.detour_to != "give_way":
            return ("head_on", ping.id)
        course = self.track.course(ping.id)
        if course is None and ping.range_m > 0.5 * self.params.detour_range_m:
            return None
        relative = None if course is None else course - pose.yaw
        return (encounter(ping.bearing, relative), ping.id)

    def _wait_share(self, pings: dict[str, RangeBearing], yaw: float, dt: float) -> float:
        """The share of its speed limit formation feedback leaves the leader this tick."""
        mates = [name for name in self.lag.slots if name in pings]
        ranges = np.array([pings[name].range_m for name in mates])
        bearings = np.array([pings[name].bearing for name in mates])
        return self.lag.update(mates, ranges, bearings, yaw, dt)
