"""The stack registry: the names a world's ``agents`` block may use, their params and builders.

It lives in the lowest layer and imports nothing of ours, so the world loader (which checks a
role's parameters against the stack's params dataclass) and the stacks themselves (which
register here when their module is imported) both depend on it and never on each other.
The bundled stacks register when :mod:`lfbullet.agents` is imported, which ``import lfbullet``
does; a user's own stack registers when the user imports its module (docs/extending.md).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, TypeVar

# The stack a role runs when the world's agents block does not name one.
DEFAULT_STACK_FOR_ROLE: dict[str, str] = {
    "leader": "route_planner",
    "follower": "formation_follower",
    "solo": "go_to_goal",
    "wanderer": "braitenberg",
}

AgentClass = TypeVar("AgentClass", bound=type)


@dataclass(frozen=True)
class StackInfo:
    """One stack: ``build(context, params)`` makes its Agent (an ``lfbullet.agents.Agent``)."""

    name: str
    params: type
    build: Callable[[Any, Any], Any]
    doc: str
    drive: str = "velocity"  # the robots[i].drive its commands are for: velocity or torque
    needs: tuple[str, ...] = ()  # what the world must give it (NEEDS); checked at load
    broadcasts: bool = False  # sends a radio message every tick (the load-time estimate counts it)


# What a stack may declare it cannot run without; the world loader refuses a world that lacks it.
NEEDS = {
    "goal": "the world's goal (or its team's)",
    "ring": "a ranging ring on the role's robots",
    "ir": "an IR ring on the role's robots",
    "leader": "exactly one robot with role leader",
    "range_bearing": "a range_bearing sensor on the role's robots (it hears its mates' pings)",
    "team": "each of the role's robots in a team (formation.teams)",
    "team_leader": "each of the role's robots in a formation team led by another robot",
    "team_goal": "a goal for each of the role's robots: its team's goal, or the world's",
    "leads": "each of the role's robots the leader of its team, if it is in one",
}

_STACKS: dict[str, StackInfo] = {}


def register_stack(
    name: str,
    params: type,
    doc: str,
    drive: str = "velocity",
    needs: tuple[str, ...] = (),
    broadcasts: bool = False,
) -> Callable[[AgentClass], AgentClass]:
    """Class decorator: make an Agent subclass available to world files as ``stack: name``.

    ``drive`` says which wheel commands the stack sends: ``velocity`` (WheelCommand) or
    ``torque`` (TorqueCommand); a world must give its robots the matching ``drive``. ``needs``
    names what the stack cannot run without (keys of :data:`NEEDS`): a world lacking one is
    refused at load. ``broadcasts`` says the stack's robots radio a message every tick (the
    load-time estimate counts the messages in flight). A name already taken by another class
    is refused (ValueError naming both).
    """
    unknown = [n for n in needs if n not in NEEDS]
    if unknown:
        raise ValueError(f"stack '{name}': unknown needs {unknown}; known: {sorted(NEEDS)}")

    def decorate(cls: AgentClass) -> AgentClass:
        where = f"{cls.__module__}.{cls.__qualname__}"
        old = _STACKS.get(name)
        if old is not None and f"{old.build.__module__}.{old.build.__qualname__}" != where:
            raise ValueError(
                f"stack '{name}' is registered twice: by {old.build.__module__}."
                f"{old.build.__qualname__} and by {where} (choose another name)"
            )
        _STACKS[name] = StackInfo(name, params, cls, doc, drive, tuple(needs), broadcasts)
        return cls

    return decorate


def stacks() -> dict[str, StackInfo]:
    """Every registered stack by name."""
    return _STACKS


def bundled_stacks() -> dict[str, StackInfo]:
    """The package's own stacks (not ones that tests or users register at run time)."""
    return {n: i for n, i in _STACKS.items() if i.build.__module__.startswith("lfbullet.")}
