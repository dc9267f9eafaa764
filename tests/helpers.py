"""Test-only helpers: a scripted agent stack and a world builder for closed-loop tests."""

from __future__ import annotations

import runpy
import signal
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from lfbullet.agents.base import Agent
from lfbullet.core.registry import register_stack
from lfbullet.core.schema import spec_field
from lfbullet.core.types import AgentOutput, Observation, WheelCommand
from lfbullet.simulation.loop import Simulation
from lfbullet.simulation.outcome import RunResult
from lfbullet.world import WorldSpec, parse_world

SCRIPTS = Path(__file__).resolve().parents[1] / "scripts"


@dataclass(frozen=True)
class ConstantWheelsParams:
    left: float = spec_field(0.0, doc="left wheel speed", unit="rad/s")
    right: float = spec_field(0.0, doc="right wheel speed", unit="rad/s")


@register_stack("test_constant_wheels", ConstantWheelsParams, doc="test only: fixed wheel speeds")
class ConstantWheels(Agent):
    """Drives its wheels at fixed speeds and keeps every observation it was given."""

    def __init__(self, context, params) -> None:
        super().__init__(context, params)
        self.seen: list[Observation] = []

    def tick(self, obs: Observation) -> AgentOutput:
        self.seen.append(obs)
        return AgentOutput(WheelCommand(self.params.left, self.params.right), mode="scripted")


@dataclass(frozen=True)
class FragileParams:
    speed: float = spec_field(1.0, doc="both wheels' speed", unit="rad/s")
    breaks_above: float = spec_field(
        4.0, doc="tick raises when speed exceeds this", unit="rad/s", gt=0.0
    )


@register_stack("test_fragile", FragileParams, doc="test only: fixed speed, raises when too fast")
class Fragile(Agent):
    """Drives straight at ``speed``; a firmware bug (ValueError) for speeds above the limit."""

    def tick(self, obs: Observation) -> AgentOutput:
        if self.params.speed > self.params.breaks_above:
            raise ValueError(f"speed {self.params.speed} is too fast")
        return AgentOutput(WheelCommand(self.params.speed, self.params.speed), mode="straight")


def world(text: str) -> WorldSpec:
    return parse_world(text, "<test>")


def run_ticks(sim: Simulation, ticks: int) -> None:
    for _ in range(ticks):
        sim.step()


def run_world(spec: WorldSpec) -> RunResult:
    """Run ``spec`` to its stop condition and release the physics client."""
    with Simulation(spec) as sim:
        return sim.run()


def default_sigint() -> None:
    """``preexec_fn`` for a child the test will Ctrl-C: a shell's background jobs start with
    SIGINT ignored, and Python then installs no KeyboardInterrupt handler."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def script_main(name: str) -> Callable[[list[str]], int]:
    """``main`` of ``scripts/<name>.py``, to call in-process (the scripts are no package)."""
    return runpy.run_path(str(SCRIPTS / f"{name}.py"), run_name=f"script_{name}")["main"]
