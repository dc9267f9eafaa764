"""``flocking``: Reynolds flocking with a migration urge, plus Braitenberg avoidance (motor schema).

Each robot hears its flock mates' pings (range and bearing; team members only), forms the
cohesion + separation (+ optional alignment) velocity of :mod:`lfbullet.control.flocking` and
adds the migration urge towards the team's goal from its own pose estimate. As in the seed
group's controller the behaviours are combined by Arkin's motor schema
(:func:`~lfbullet.control.arbitration.motor_schema`): the wheel command is
``flock_weight`` × (flocking wheels) + ``avoid_weight`` × (the sensed Braitenberg response),
saturated at the motors with the turn kept. Alignment needs the mates' relative velocities; they
are differenced from successive pings in the world frame of the robot's own heading estimate.
By default a desired velocity that would push into a sensed obstacle slides along it (tangent
escape, :mod:`lfbullet.control.tangent_escape`), so a flocker does not pin itself on a post on
its line to the goal; ``escape_intensity: 0`` is the course's plain flocking.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfbullet.agents.base import Agent, AgentContext
from lfbullet.control.arbitration import motor_schema
from lfbullet.control.braitenberg import BraitenbergParams, braitenberg_response, ir_intensity
from lfbullet.control.flocking import (
    FlockingParams,
    boosted_weight,
    migration_velocity,
    relative_positions,
    reynolds_velocity,
    to_robot_frame,
    velocity_to_twist,
)
from lfbullet.control.tangent_escape import obstacle_direction, slide, tangent_side
from lfbullet.control.wheels import twist_to_wheels, wheels_to_twist
from lfbullet.core.registry import register_stack
from lfbullet.core.schema import spec_field
from lfbullet.core.types import AgentOutput, Observation, Twist, WheelCommand


@dataclass(frozen=True)
class FlockerParams(FlockingParams):
    heading_gain: float = spec_field(
        3.14, doc="turn rate per radian of bearing", unit="1/s", gt=0.0
    )
    max_speed_mps: float = spec_field(0.08, doc="forward speed limit", unit="m/s", gt=0.0)
    boost_radius_m: float = spec_field(
        0.0,
        doc="migration weight doubles within this distance of the goal, again within half "
        "(0: constant, as in the course)",
        unit="m",
        ge=0.0,
    )
    flock_weight: float = spec_field(1.0, doc="motor-schema gain of flocking", ge=0.0)
    avoid_weight: float = spec_field(1.0, doc="motor-schema gain of IR avoidance", ge=0.0)
    avoidance: BraitenbergParams = spec_field(
        factory=BraitenbergParams, doc="Braitenberg obstacle avoidance (the course weights)"
    )
    escape_intensity: float = spec_field(
        200.0,
        doc="tangent escape: above this total IR reading a desired velocity into the obstacle "
        "is turned along it (about 3.5 cm; 0: off, the course's plain flocking)",
        ge=0.0,
    )


@register_stack(
    "flocking",
    FlockerParams,
    doc="Reynolds flocking + migration, Braitenberg avoidance by motor schema",
    needs=("range_bearing", "team"),
)  # needs: hears its flock mates' pings, and has mates
class Flocker(Agent):
    def __init__(self, context: AgentContext, params: FlockerParams) -> None:
        super().__init__(context, params)
        self.estimator = context.new_estimator()
        team = context.team
        self.mates = set(team.members) - {context.name} if team is not None else set()
        self.goal = team.goal if team is not None and team.goal else context.goal
        self._last_world: dict[str, np.ndarray] = {}
        self.escape_side: float | None = None  # the tangent escape's side, kept while sensed

    def tick(self, obs: Observation) -> AgentOutput:
        p = self.params
        pose = self.estimator.update(obs)
        pings = [ping for ping in obs.range_bearing if ping.id in self.mates]
        range_bearing = np.array([(ping.range_m, ping.bearing) for ping in pings]).reshape(-1, 2)
        rel = relative_positions(range_bearing[:, 0], range_bearing[:, 1])
        velocity = reynolds_velocity(rel, p, self._relative_velocity(pings, rel, pose.yaw, obs.dt))
        if self.goal is not None:
            distance = float(np.hypot(self.goal[0] - pose.x, self.goal[1] - pose.y))
            weight = boosted_weight(p.migration_weight, distance, p.boost_radius_m)
            velocity = velocity + migration_velocity(pose, self.goal, weight)
        if obs.ir is not None and p.escape_intensity > 0.0:
            velocity = self._escape(velocity, obs, rel)
        twist = velocity_to_twist(velocity, p.heading_gain)
        flock = twist_to_wheels(Twist(min(twist.v, p.max_speed_mps), twist.omega))
        schemas = [[flock.left, flock.right]]
        gains = [p.flock_weight]
        if obs.ir is not None:
            schemas.append(list(braitenberg_response(obs.ir, p.avoidance)))
            gains.append(p.avoid_weight)
        left, right = motor_schema(np.array(schemas), np.array(gains))
        command = twist_to_wheels(wheels_to_twist(WheelCommand(float(left), float(right))))
        return AgentOutput(command, mode="flock", estimate=pose)

    def _escape(self, velocity: np.ndarray, obs: Observation, rel: np.ndarray) -> np.ndarray:
        """The desired velocity turned along an obstacle it would push into (tangent escape),
        on the side of its tangential part, else towards the mates' centroid, else left."""
        assert obs.ir is not None
        intensity = ir_intensity(obs.ir, self.params.avoidance)
        normal, total = obstacle_direction(intensity, obs.ir.angles)
        if total <= self.params.escape_intensity:
            if total <= 0.5 * self.params.escape_intensity:
                self.escape_side = None
            return velocity
        if self.escape_side is None:
            centroid = rel.mean(axis=0) if len(rel) else np.zeros(2)
            towards = float(normal[0] * centroid[1] - normal[1] * centroid[0])
            self.escape_side = tangent_side(velocity, normal, -1.0 if towards < 0.0 else 1.0)
        return slide(velocity, normal, self.escape_side)

    def _relative_velocity(
        self, pings: list, rel: np.ndarray, yaw: float, dt: float
    ) -> np.ndarray | None:
        """Mates' velocities relative to this robot (robot frame), from successive pings."""
        if self.params.alignment_weight <= 0.0:
            return None
        c, s = np.cos(yaw), np.sin(yaw)
        world = rel @ np.array([[c, s], [-s, c]])  # robot frame -> world-aligned offsets
        out = []
        for ping, offset in zip(pings, world, strict=True):
            last = self._last_world.get(ping.id)
            if last is not None:
                out.append(to_robot_frame((offset - last) / dt, yaw))
            self._last_world[ping.id] = offset
        return np.array(out) if out else None
