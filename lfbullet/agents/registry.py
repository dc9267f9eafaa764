"""Stack registry: the names a world's ``agents`` block may use, their params, their builders.

Each stack module registers itself with :func:`register_stack`; the world loader validates a
role's parameters against the stack's params dataclass, and the runner builds agents from it.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from lfbullet.agents.base import Agent, AgentContext

# Modules that define stacks; imported on first use so that registering is a side effect of
# the stack module alone and there is no import cycle with the world loader.
_STACK_MODULES = (
    "lfbullet.agents.go_to_goal",
    "lfbullet.agents.braitenberg",
    "lfbullet.agents.route_driver",
    "lfbullet.agents.path_follower",
    "lfbullet.agents.route_planner",
    "lfbullet.agents.formation_follower",
    "lfbullet.agents.step_probe",
    "lfbullet.agents.torque_tracker",
    "lfbullet.agents.hybrid",
    "lfbullet.agents.swarm_leader",
    "lfbullet.agents.swarm_followers",
    "lfbullet.agents.flocker",
)

# The stack a role runs when the world's agents block does not name one.
DEFAULT_STACK_FOR_ROLE: dict[str, str] = {
    "leader": "route_planner",
    "follower": "formation_follower",
    "solo": "go_to_goal",
    "wanderer": "braitenberg",
}


@dataclass(frozen=True)
class StackInfo:
    name: str
    params: type
    build: Callable[[AgentContext, Any], Agent]
    doc: str
    drive: str = "velocity"  # the robots[i].drive its commands are for: velocity or torque


_STACKS: dict[str, StackInfo] = {}


def register_stack(
    name: str, params: type, doc: str, drive: str = "velocity"
) -> Callable[[type[Agent]], type[Agent]]:
    """Class decorator: make an Agent subclass available to world files as ``stack: name``.

    ``drive`` says which wheel commands the stack sends: ``velocity`` (WheelCommand) or
    ``torque`` (TorqueCommand); a world must give its robots the matching ``drive``.
    """

    def decorate(cls: type[Agent]) -> type[Agent]:
        _STACKS[name] = StackInfo(name=name, params=params, build=cls, doc=doc, drive=drive)
        return cls

    return decorate


def stacks() -> dict[str, StackInfo]:
    """All registered stacks, importing the stack modules on first call."""
    for module in _STACK_MODULES:
        importlib.import_module(module)
    return _STACKS


def bundled_stacks() -> dict[str, StackInfo]:
    """The package's own stacks (not ones that tests or users register at run time)."""
    return {n: i for n, i in stacks().items() if i.build.__module__ in _STACK_MODULES}
