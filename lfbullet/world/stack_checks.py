"""What a world's stacks need from the world, checked at load time (after default stacks are
filled in), and warnings for set-ups a user could mean but probably does not.

A stack says what it cannot run without in ``register_stack(..., needs=...)`` (keys of
:data:`lfbullet.core.registry.NEEDS`): a route planner with no goal or no ring, Braitenberg
avoidance with no IR ring, a follower with no leader (or with several, none of them singled out by
a formation) are load-time errors, not runs that drive nowhere.
"""

from __future__ import annotations

from lfbullet.core.registry import stacks
from lfbullet.world.errors import WorldError
from lfbullet.world.spec import WorldSpec

DEFAULT_SLOT_M = (-0.15, 0.0)  # formation_follower's slot when the formation gives it none


def needs(stack: str) -> tuple[str, ...]:
    """What ``stack`` cannot run without (its registration's ``needs``)."""
    return stacks()[stack].needs


def check_stacks(world: WorldSpec) -> None:
    """Raise :class:`WorldError` for the first role whose stack lacks something it needs."""
    leaders = [r.name for r in world.robots if r.role == "leader"]
    roles = {r.role for r in world.robots}
    for role, agent in world.agents.items():
        if role not in roles:
            continue
        wanted, where = needs(agent.stack), f"agents.{role}.stack"
        if "goal" in wanted and world.goal is None:
            raise WorldError(
                where,
                f"'{agent.stack}' drives to the goal, but the world has none "
                "(add goal: {position: [x, y]})",
            )
        suite = world.sensors_for(role)
        for sensor in ("ring", "ir"):
            if sensor in wanted and getattr(suite, sensor) is None:
                raise WorldError(
                    f"sensors.{role}.{sensor}",
                    f"'{agent.stack}' ({where}) reads the {sensor}, but role '{role}' has none "
                    "fitted",
                )
        if "leader" in wanted and len(leaders) != 1:
            found = f"{len(leaders)} ({', '.join(leaders)})" if leaders else "none"
            raise WorldError(
                where,
                f"'{agent.stack}' follows the one robot with role leader, found {found}",
            )


def world_warnings(world: WorldSpec) -> tuple[str, ...]:
    """One-line warnings for what loads and runs but is likely a slip (kept in results.json)."""
    offsets = world.formation.offsets if world.formation else {}
    default_slot = [
        (i, r.name)
        for i, r in enumerate(world.robots)
        if r.role in world.agents
        and "leader" in needs(world.agents[r.role].stack)
        and r.name not in offsets
    ]
    warnings = [
        f"robots[{i}] ('{name}') follows the leader but formation.offsets has no entry for it: "
        f"it takes the default slot {DEFAULT_SLOT_M} m in the leader's frame"
        for i, name in default_slot
    ]
    if len(default_slot) > 1:
        names = ", ".join(name for _, name in default_slot)
        warnings.append(f"followers {names} share the default slot: they will crowd each other")
    return tuple(warnings)
