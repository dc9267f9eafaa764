"""``route_planner``: the Tutuko et al. 2019 leader — on-board swarm route planning, heading
control.

Pose from the role's estimator; each tick the :class:`~lfbullet.planning.route.RoutePlanner`
runs its fixed swarm budget on the pose estimate, the goal and the ring hits it has remembered,
and a heading controller (or the fuzzy one, ``controller: fuzzy``) drives to the waypoint (slowing
for obstacles straight ahead, which the ring sees, and near the goal). The fuzzy controller's
heading error is bent away from ring hits closer than ``keep_m``
(:func:`~lfbullet.world.tuned_files.repelled_heading_error`), so its rules turn and slow the leader
beside an obstacle instead of grazing it; with ``cost: global`` the proportional controller's error
is bent the same way (the reactive rule for what the route's map lacks: a mover, a wall not yet
sensed). The leader broadcasts
a ``StateMessage`` (pose estimate, command) every tick for its followers; team mates' broadcast
poses are ignored in the obstacle memory.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from lfbullet.agents.base import Agent, AgentContext
from lfbullet.agents.messages import StateMessage, pose_of
from lfbullet.control.error_controllers import rates
from lfbullet.control.formation import ProportionalController
from lfbullet.control.fuzzy import FuzzyConfig
from lfbullet.control.waypoint import repelled_heading_error
from lfbullet.control.wheels import twist_to_wheels
from lfbullet.core.registry import register_stack
from lfbullet.core.robot_model import EPUCK
from lfbullet.core.schema import spec_field
from lfbullet.core.types import AgentOutput, Observation, RangeScan, Twist, WheelCommand, wrap_angle
from lfbullet.planning.route import RoutePlanner
from lfbullet.planning.route_params import RouteParams
from lfbullet.world.tuned_files import (
    TUNED_FILE_DOC,
    TunedFile,
    check_choice,
    make_error_controller,
)

_MATE_RADIUS_M = EPUCK.body_radius_m + 0.025  # ring hits this close to a team mate are the mate
_HOLD_M = 0.01  # a waypoint this close gives no heading (a collapsed swarm sits on the robot)


@dataclass(frozen=True)
class RoutePlannerParams(RouteParams):
    speed_mps: float = spec_field(0.08, doc="cruise speed", unit="m/s", gt=0.0)
    heading_gain: float = spec_field(
        3.0, doc="turn rate per radian of heading error", unit="1/s", ge=0.0
    )
    max_turn_rate: float = spec_field(2.5, doc="turn-rate limit", unit="rad/s", gt=0.0)
    stop_m: float = spec_field(
        0.02, doc="ring range straight ahead at which forward motion stops", unit="m", ge=0.0
    )
    slow_m: float = spec_field(
        0.1, doc="ring range straight ahead where slowing starts", unit="m", gt=0.0
    )
    controller: Literal["proportional", "fuzzy"] = spec_field(
        "proportional",
        doc="waypoint driving: proportional (heading_gain, cruise speed) or fuzzy (Fuzzy-DPSO)",
    )
    fuzzy: FuzzyConfig = spec_field(factory=FuzzyConfig, doc="fuzzy controller parameters")
    tuned_file: str | None = spec_field(
        None, doc=TUNED_FILE_DOC + " fuzzy (fuzzy files only)", file=TunedFile
    )
    keep_m: float = spec_field(
        0.09,
        doc="fuzzy driving and cost: global: ring hits closer than this bend the heading error"
        " away (0: off)",
        unit="m",
        ge=0.0,
    )

    def __post_init__(self) -> None:
        check_choice(self.controller, self.tuned_file)
        if not self.stop_m < self.slow_m:
            raise ValueError(f"stop_m ({self.stop_m:g}) must be below slow_m ({self.slow_m:g})")


def front_range(scan: RangeScan, half_width: float = 0.8) -> float:
    """Shortest ring range within ±half_width (rad) of straight ahead (max range if none)."""
    ahead = scan.hits & (np.abs(scan.angles) <= half_width)
    return float(np.min(scan.ranges[ahead])) if np.any(ahead) else scan.max_range_m


@register_stack(
    "route_planner",
    RoutePlannerParams,
    doc="leader: on-board OPSO/GPSO/DPSO route planning",
    needs=("goal", "ring"),
    broadcasts=True,
)  # needs: plans to the goal around what its ring has seen
class RoutePlannerAgent(Agent):
    def __init__(self, context: AgentContext, params: RoutePlannerParams) -> None:
        super().__init__(context, params)
        if context.goal is None:
            raise ValueError("route_planner needs a goal")
        self.estimator = context.new_estimator()
        known = context.known_map
        if params.map_known and known is None:
            raise ValueError("map_known is set but the agent was given no known_map")
        self.planner = RoutePlanner(
            params,
            context.start_pose,
            context.goal,
            context.control_dt,
            context.rng,
            (known.arena, known.obstacles) if params.map_known and known else None,
            context.ring,
        )
        self._mates: dict[str, tuple[float, float]] = {}
        self._front = math.inf
        self._failed = False
        self._fuzzy = None
        if params.controller == "fuzzy":
            self._fuzzy = make_error_controller(
                "fuzzy", ProportionalController(), params.fuzzy, params.tuned_file
            )

    def tick(self, obs: Observation) -> AgentOutput:
        p, ctx = self.params, self.context
        pose = self.estimator.update(obs)
        for message in obs.inbox:
            mate = pose_of(message)
            if mate is not None:
                self._mates[message.sender] = (mate.x, mate.y)
        if obs.ring is not None:
            self._front = front_range(obs.ring)
        goal = ctx.goal
        assert goal is not None
        to_goal = math.hypot(goal[0] - pose.x, goal[1] - pose.y)
        if self._failed or to_goal <= 0.5 * ctx.goal_tolerance:
            if not self._failed:
                self.planner.arrived()
            mode = "failed" if self._failed else "at_goal"
            return self._output(Twist(0.0, 0.0), pose, mode, 0)
        mates = np.array([(x, y, _MATE_RADIUS_M) for x, y in self._mates.values()])
        step = self.planner.step(pose, obs.ring, mates if len(mates) else None)
        if step.failed:
            self._failed = True
            return self._output(Twist(0.0, 0.0), pose, "failed", step.iterations)
        wx, wy = step.waypoint
        if math.hypot(wx - pose.x, wy - pose.y) < _HOLD_M:  # no heading to steer by
            if to_goal > p.step_radius_m:  # a collapsed swarm: hold still
                return self._output(Twist(0.0, 0.0), pose, "hold", step.iterations)
            wx, wy = goal  # the field is lowest at the goal's cell centre: finish on the goal

        error = wrap_angle(math.atan2(wy - pose.y, wx - pose.x) - pose.yaw)
        clear = max(0.0, min(1.0, (self._front - p.stop_m) / (p.slow_m - p.stop_m)))
        if self._fuzzy is None:
            if p.cost == "global":  # the reactive sensor rule for what the map lacks
                error = repelled_heading_error(error, obs.ring, p.keep_m)
            omega = p.heading_gain * error
            speed = p.speed_mps * max(0.0, math.cos(error)) ** 2 * clear
        else:  # the fuzzy rates on (distance, heading error), forward only, at most cruise speed
            error = repelled_heading_error(error, obs.ring, p.keep_m)
            v, omega = rates(self._fuzzy, math.hypot(wx - pose.x, wy - pose.y), error)
            speed = min(max(v, 0.0), p.speed_mps) * clear
        omega = max(-p.max_turn_rate, min(p.max_turn_rate, omega))
        speed = min(speed, to_goal)  # arrive, do not overshoot
        return self._output(Twist(speed, omega), pose, "plan", step.iterations)

    def _output(self, twist: Twist, pose, mode: str, iterations: int) -> AgentOutput:  # noqa: ANN001
        command = twist_to_wheels(twist, self.context.geometry)
        return AgentOutput(
            command if twist.v or twist.omega else WheelCommand(0.0, 0.0),
            broadcast=StateMessage(pose, twist),
            mode=mode,
            estimate=pose,
            status="failed" if self._failed else "ok",
            stats={"iterations": iterations},
        )
