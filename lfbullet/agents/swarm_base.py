"""Shared parts of the swarm stacks: subsumption over Braitenberg avoidance, and the pings.

The seed group's leader and follower controllers are two-level subsumption architectures
(:class:`~lfbullet.control.arbitration.Subsumption`): Braitenberg IR avoidance (Braitenberg,
"Vehicles: experiments in synthetic psychology", 1984; the e-puck course weights) suppresses the
task (migration or formation) when one of the ``avoid_sensors`` IR readings exceeds
``avoid_enter`` and hands back once every reading is below ``avoid_leave``.
"""

from __future__ import annotations

from dataclasses import dataclass

from lfbullet.agents.base import Agent, AgentContext
from lfbullet.control.arbitration import FRONT_IR, Subsumption
from lfbullet.control.braitenberg import BraitenbergParams, braitenberg_wheels, ir_intensity
from lfbullet.control.wheels import twist_to_wheels
from lfbullet.core.schema import spec_field
from lfbullet.core.types import AgentOutput, Observation, Pose2D, RangeBearing, Twist


@dataclass(frozen=True)
class SubsumedParams:
    avoid_enter: float = spec_field(
        1800.0, doc="avoidance takes over above this front IR reading (e-puck units)", ge=0.0
    )
    avoid_leave: float = spec_field(
        70.0, doc="the task resumes once every IR reading is below this", ge=0.0
    )
    avoid_sensors: tuple[int, ...] = spec_field(
        FRONT_IR,
        doc="IR sensors (0..7 = ps0..ps7) whose reading can start avoidance (course: the front)",
    )
    avoidance: BraitenbergParams = spec_field(
        factory=BraitenbergParams, doc="Braitenberg obstacle avoidance (the course weights)"
    )

    def __post_init__(self) -> None:
        if not self.avoid_sensors or not all(0 <= k < 8 for k in self.avoid_sensors):
            raise ValueError(f"avoid_sensors must name IR sensors 0..7, got {self.avoid_sensors}")
        if self.avoid_leave > self.avoid_enter:
            raise ValueError(
                f"avoid_leave ({self.avoid_leave:g}) must not exceed avoid_enter "
                f"({self.avoid_enter:g}), or avoidance would never end"
            )


def heard(obs: Observation) -> dict[str, RangeBearing]:
    """This tick's pings by sender id."""
    return {ping.id: ping for ping in obs.range_bearing}


class SubsumedAgent(Agent):
    """A stack whose task twist is suppressed by Braitenberg avoidance near obstacles."""

    def __init__(self, context: AgentContext, params: SubsumedParams) -> None:
        super().__init__(context, params)
        self.arbiter = Subsumption(params.avoid_enter, params.avoid_leave, params.avoid_sensors)

    def arbitrate(
        self, obs: Observation, task: Twist, mode: str, pose: Pose2D | None = None
    ) -> AgentOutput:
        """Braitenberg wheels while avoiding, else the task twist (saturated at the motors)."""
        p = self.params
        geometry = self.context.geometry
        if obs.ir is not None and self.arbiter.update(ir_intensity(obs.ir, p.avoidance)):
            command = braitenberg_wheels(obs.ir, p.avoidance, geometry.max_wheel_speed)
            return AgentOutput(command, mode="avoid", estimate=pose)
        return AgentOutput(twist_to_wheels(task, geometry), mode=mode, estimate=pose)
