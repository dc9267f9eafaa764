"""``laplacian_follower`` and ``mataric_follower``: formation followers on range and bearing.

Both are two-level subsumption stacks (:mod:`lfbullet.agents.swarm_base`) whose formation layer
reads only the range-and-bearing pings of its team mates (the leader only pings; it never takes
part). The Laplacian follower uses every graph neighbour the world's ``edges`` give it, with the
desired ranges between slots (:mod:`lfbullet.control.consensus`); the Mataric follower keeps its
friend at the world's target range and bearing with a P, PI or NPI forward command
(:mod:`lfbullet.control.mataric`). A follower that hears none of its references stands still.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfbullet.agents.base import AgentContext
from lfbullet.agents.swarm_base import SubsumedAgent, SubsumedParams, heard
from lfbullet.control.consensus import DisplacementLaw, LaplacianGains, laplacian_command
from lfbullet.control.mataric import FriendLaw, MataricGains
from lfbullet.core.registry import register_stack
from lfbullet.core.schema import spec_field
from lfbullet.core.types import AgentOutput, Observation, Twist, WheelCommand


@dataclass(frozen=True)
class LaplacianFollowerParams(SubsumedParams):
    gains: LaplacianGains = spec_field(factory=LaplacianGains, doc="Laplacian law gains")


@dataclass(frozen=True)
class MataricFollowerParams(SubsumedParams):
    gains: MataricGains = spec_field(factory=MataricGains, doc="friend law and its controller")


def _lost() -> AgentOutput:
    return AgentOutput(WheelCommand(0.0, 0.0), mode="lost")


@register_stack(
    "laplacian_follower",
    LaplacianFollowerParams,
    doc="formation follower: Laplacian consensus on range and bearing; Braitenberg subsumption",
    needs=("range_bearing", "team_leader"),
)  # needs: hears its graph neighbours' pings, its team's leader among them
class LaplacianFollower(SubsumedAgent):
    def __init__(self, context: AgentContext, params: LaplacianFollowerParams) -> None:
        super().__init__(context, params)
        team = context.team
        self.neighbours = team.neighbours if team is not None else ()
        self.offsets = {n: (dx, dy) for n, dx, dy in team.neighbour_offsets} if team else {}
        # the displacement form needs the own heading: the role's estimator (encoders + GPS EKF)
        self.displacement = params.gains.form == "displacement"
        self.estimator = context.new_estimator() if self.displacement else None
        self.law = DisplacementLaw(params.gains)

    def tick(self, obs: Observation) -> AgentOutput:
        gains = self.params.gains
        pose = self.estimator.update(obs) if self.estimator is not None else None
        pings = heard(obs)
        known = [(pings[name], name, desired) for name, desired in self.neighbours if name in pings]
        if not known:
            return _lost()
        ranges = np.array([ping.range_m for ping, _, _ in known])
        bearings = np.array([ping.bearing for ping, _, _ in known])
        if pose is not None:
            offsets = np.array([self.offsets[name] for _, name, _ in known])
            u, omega = self.law.step(ranges, bearings, offsets, pose.yaw, obs.dt)
        else:
            desired = np.array([d for _, _, d in known])
            u, omega = laplacian_command(ranges, bearings, desired, gains)
        return self.arbitrate(obs, Twist(float(u), float(omega)), "formation", pose)


@register_stack(
    "mataric_follower",
    MataricFollowerParams,
    doc="formation follower: Mataric friend law (P, PI, NPI); Braitenberg subsumption",
    needs=("range_bearing", "team_leader"),
)  # needs: hears its friend's pings; its friend chain ends at its team's leader
class MataricFollower(SubsumedAgent):
    def __init__(self, context: AgentContext, params: MataricFollowerParams) -> None:
        super().__init__(context, params)
        team = context.team
        self.friend = team.friend if team is not None else None
        self.law = FriendLaw(params.gains)

    def tick(self, obs: Observation) -> AgentOutput:
        if self.friend is None:
            return _lost()
        name, target_range, target_bearing = self.friend
        ping = heard(obs).get(name)
        if ping is None:
            return _lost()
        u, omega = self.law.step(ping.range_m, ping.bearing, target_range, target_bearing, obs.dt)
        return self.arbitrate(obs, Twist(float(u), float(omega)), "formation")
