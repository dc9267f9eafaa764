"""``go_to_goal``: steer to the goal along the potential field of the ranging ring.

Pose comes from the on-board estimator the world names for the role (via the context); the
heading follows the sum of the goal's attraction and the sensed obstacles' repulsion
(docs/algorithms.md §8.1), forward speed drops with the heading error, and the robot stops inside
the
goal tolerance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lfbullet.agents.base import Agent, AgentContext
from lfbullet.control.wheels import twist_to_wheels
from lfbullet.planning.potential import PotentialParams, attraction, repulsion, with_vortex
from lfbullet.registry import register_stack
from lfbullet.schema import spec_field
from lfbullet.types import AgentOutput, Observation, Twist, WheelCommand, wrap_angle


@dataclass(frozen=True)
class GoToGoalParams:
    speed_mps: float = spec_field(0.1, doc="cruise speed", unit="m/s", gt=0.0)
    heading_gain: float = spec_field(2.0, doc="turn rate per radian of heading error", unit="1/s")
    smoothing: float = spec_field(
        0.3,
        doc="share of a new scan's repulsion taken each tick (1 = no filtering)",
        gt=0.0,
        le=1.0,
    )
    vortex_share: float = spec_field(
        0.7,
        doc="share of the repulsion turned sideways so the robot slides along obstacles",
        ge=0.0,
        le=1.0,
    )
    potential: PotentialParams = spec_field(
        factory=PotentialParams, doc="potential field used to avoid sensed obstacles"
    )


@register_stack("go_to_goal", GoToGoalParams, doc="drive to the goal, avoiding by potential field")
class GoToGoal(Agent):
    def __init__(self, context: AgentContext, params: GoToGoalParams) -> None:
        super().__init__(context, params)
        self.estimator = context.new_estimator()
        self._avoid = np.zeros(2)

    def tick(self, obs: Observation) -> AgentOutput:
        pose = self.estimator.update(obs)
        if obs.goal is None:
            return AgentOutput(WheelCommand(0.0, 0.0), mode="idle", estimate=pose)
        dx, dy = obs.goal[0] - pose.x, obs.goal[1] - pose.y
        if math.hypot(dx, dy) <= 0.5 * self.context.goal_tolerance:
            return AgentOutput(WheelCommand(0.0, 0.0), mode="at_goal", estimate=pose)
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        force = attraction(np.array([c * dx + s * dy, -s * dx + c * dy]), self.params.potential)
        if obs.ring is not None:  # a ring scan arrives at the ring's rate; hold it in between
            # Low-pass the repulsion: ray-by-ray changes would otherwise make the heading chatter.
            fresh = repulsion(obs.ring, self.params.potential)
            self._avoid += self.params.smoothing * (fresh - self._avoid)
        force = force + with_vortex(self._avoid, force, self.params.vortex_share)
        heading_error = wrap_angle(math.atan2(force[1], force[0]))
        speed = self.params.speed_mps * max(0.0, math.cos(heading_error))
        twist = Twist(v=speed, omega=self.params.heading_gain * heading_error)
        mode = "avoid" if float(np.hypot(*self._avoid)) > 0.05 else "goal"
        return AgentOutput(twist_to_wheels(twist, self.context.geometry), mode=mode, estimate=pose)
