"""``braitenberg``: wander, avoiding obstacles with the eight IR sensors.

The law and its weights: docs/algorithms.md §3.2.
"""

from __future__ import annotations

from lfbullet.agents.base import Agent
from lfbullet.control.braitenberg import BraitenbergParams, braitenberg_wheels
from lfbullet.core.registry import register_stack
from lfbullet.core.types import AgentOutput, Observation, WheelCommand


@register_stack(
    "braitenberg", BraitenbergParams, doc="wander with Braitenberg IR avoidance", needs=("ir",)
)  # needs: steers by its IR ring alone
class Braitenberg(Agent):
    NO_IR, WANDER = "no_ir", "wander"  # its modes (the batched form's too)

    def tick(self, obs: Observation) -> AgentOutput:
        if obs.ir is None:
            return AgentOutput(WheelCommand(0.0, 0.0), mode=self.NO_IR)
        command = braitenberg_wheels(obs.ir, self.params, self.context.geometry.max_wheel_speed)
        return AgentOutput(command, mode=self.WANDER)
