"""``step_probe``: the leader of the step-response worlds (Tutuko et al. 2019 Table III, Fig. 9).

Two uses, one stack:
- ``waypoint`` set: drive to that fixed waypoint with the role's error controller
  (proportional or fuzzy, :mod:`lfbullet.world.tuned_files`) on the waypoint errors — the leader's
  step response; inside ``arrive_m`` it stops (the bearing to a point under the robot is noise);
- no waypoint: play ``legs`` open loop (as ``route_driver``) — a leader for a follower's step.
Either way it broadcasts a ``StateMessage`` every tick, as the route_planner leader does, so a
formation_follower can hold its slot behind it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from lfbullet.agents.base import Agent, AgentContext
from lfbullet.agents.messages import StateMessage
from lfbullet.agents.route_driver import RouteLeg
from lfbullet.control.error_controllers import rates
from lfbullet.control.formation import ProportionalController
from lfbullet.control.fuzzy import FuzzyConfig
from lfbullet.control.waypoint import waypoint_errors
from lfbullet.control.wheels import twist_to_wheels, wheels_to_twist
from lfbullet.core.registry import register_stack
from lfbullet.core.schema import spec_field
from lfbullet.core.types import AgentOutput, Observation, Twist
from lfbullet.world.tuned_files import (
    TUNED_FILE_DOC,
    TunedFile,
    check_choice,
    make_error_controller,
)


@dataclass(frozen=True)
class StepProbeParams:
    waypoint: tuple[float, float] | None = spec_field(
        None, doc="drive to this point with the controller (null: play legs open loop)", unit="m"
    )
    legs: tuple[RouteLeg, ...] = spec_field((), doc="open-loop route when there is no waypoint")
    controller: Literal["proportional", "fuzzy"] = spec_field(
        "proportional", doc="error controller to the waypoint: proportional or fuzzy"
    )
    gains: ProportionalController = spec_field(
        factory=ProportionalController, doc="proportional gains on distance and heading errors"
    )
    fuzzy: FuzzyConfig = spec_field(factory=FuzzyConfig, doc="fuzzy controller parameters")
    tuned_file: str | None = spec_field(
        None, doc=TUNED_FILE_DOC + " gains or fuzzy", file=TunedFile
    )
    reverse: bool = spec_field(True, doc="back up to a waypoint behind rather than turn round")
    arrive_m: float = spec_field(
        0.003, doc="stop within this distance of the waypoint", unit="m", gt=0.0
    )

    def __post_init__(self) -> None:
        check_choice(self.controller, self.tuned_file)


@register_stack(
    "step_probe",
    StepProbeParams,
    doc="step-response leader: to a fixed waypoint, or open loop",
    broadcasts=True,
)
class StepProbe(Agent):
    def __init__(self, context: AgentContext, params: StepProbeParams) -> None:
        super().__init__(context, params)
        self.estimator = context.new_estimator()
        p = params
        self.controller = make_error_controller(p.controller, p.gains, p.fuzzy, p.tuned_file)
        self._ends = np.cumsum([leg.duration_s for leg in p.legs])

    def _twist(self, obs: Observation, pose) -> tuple[Twist, str]:  # noqa: ANN001
        p = self.params
        if p.waypoint is None:
            leg = int(np.searchsorted(self._ends, obs.t + 1e-9, side="right"))
            if leg >= len(p.legs):
                return Twist(0.0, 0.0), "done"
            return Twist(p.legs[leg].v_mps, p.legs[leg].omega_radps), "route"
        e_d, e_theta = waypoint_errors(pose, p.waypoint, p.reverse)
        if abs(e_d) <= p.arrive_m:
            return Twist(0.0, 0.0), "at_waypoint"
        return Twist(*rates(self.controller, e_d, e_theta)), "step"

    def tick(self, obs: Observation) -> AgentOutput:
        pose = self.estimator.update(obs)
        twist, mode = self._twist(obs, pose)
        command = twist_to_wheels(twist, self.context.geometry)
        sent = wheels_to_twist(command, self.context.geometry)  # what the wheels will do
        broadcast = StateMessage(pose, sent)
        return AgentOutput(command, broadcast=broadcast, mode=mode, estimate=pose)
