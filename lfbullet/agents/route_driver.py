"""``route_driver`` and ``localization_probe``: drive a fixed route open loop (Cosson et al. 2021
§II).

The route is a list of timed legs, each a constant (v, ω) held for its duration, as in the DIS
localization world's scripted trajectory: the motion does not depend on any estimate, so every
estimator meets the same run. The pose estimate (the world's estimator for the role) is only
reported. ``localization_probe`` also keeps every observation it was given, so a study can
replay the very same readings through any estimator and parameter set offline.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfbullet.agents.base import Agent, AgentContext
from lfbullet.control.wheels import twist_to_wheels
from lfbullet.core.registry import register_stack
from lfbullet.core.schema import spec_field
from lfbullet.core.types import AgentOutput, Observation, Twist, WheelCommand


@dataclass(frozen=True)
class RouteLeg:
    duration_s: float = spec_field(doc="how long the leg lasts", unit="s")
    v_mps: float = spec_field(0.0, doc="forward speed held over the leg", unit="m/s")
    omega_radps: float = spec_field(0.0, doc="turn rate held over the leg (+ = left)", unit="rad/s")

    def __post_init__(self) -> None:
        if not self.duration_s > 0.0:
            raise ValueError(f"a route leg needs a positive duration_s, got {self.duration_s}")


@dataclass(frozen=True)
class RouteDriverParams:
    legs: tuple[RouteLeg, ...] = spec_field(
        (), doc="the route: legs driven one after the other from t = 0; the robot stops after"
    )


class RouteDriver(Agent):
    """Plays the route's legs by sim time; reports the role's pose estimate alongside."""

    def __init__(self, context: AgentContext, params: RouteDriverParams) -> None:
        super().__init__(context, params)
        self.estimator = context.new_estimator()
        self._ends = np.cumsum([leg.duration_s for leg in params.legs])

    def tick(self, obs: Observation) -> AgentOutput:
        pose = self.estimator.update(obs)
        leg = int(np.searchsorted(self._ends, obs.t + 1e-9, side="right"))
        if leg >= len(self.params.legs):
            return AgentOutput(WheelCommand(0.0, 0.0), mode="done", estimate=pose)
        spec = self.params.legs[leg]
        command = twist_to_wheels(Twist(spec.v_mps, spec.omega_radps), self.context.geometry)
        mode = "turn" if spec.omega_radps else ("straight" if spec.v_mps else "rest")
        return AgentOutput(command, mode=mode, estimate=pose)


register_stack("route_driver", RouteDriverParams, doc="drive a fixed timed route, open loop")(
    RouteDriver
)


@register_stack(
    "localization_probe",
    RouteDriverParams,
    doc="route_driver that keeps its observations for offline estimator studies",
)
class LocalizationProbe(RouteDriver):
    """A route driver whose observation log (one per tick, in order) a study may replay."""

    def __init__(self, context: AgentContext, params: RouteDriverParams) -> None:
        super().__init__(context, params)
        self.observations: list[Observation] = []

    def tick(self, obs: Observation) -> AgentOutput:
        self.observations.append(obs)
        return super().tick(obs)
