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
from lfbullet.world.teams import team_goal, team_of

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
        if "range_bearing" in wanted and suite.range_bearing is None:
            raise WorldError(
                f"sensors.{role}.range_bearing",
                f"'{agent.stack}' ({where}) steers by its mates' range-and-bearing pings, but "
                f"role '{role}' has no range_bearing sensor (add range_bearing: {{}})",
            )
        _check_team_needs(world, role, agent.stack, wanted)
    check_default_slots(world)


def _check_team_needs(world: WorldSpec, role: str, stack: str, wanted: tuple[str, ...]) -> None:
    """The team needs of ``stack``, robot by robot of ``role`` (issue 25: set-ups that ran with
    exit 0 and did nothing sensible: a follower with no team leader to follow, two leaders in
    one team, a leader with no goal anywhere)."""
    if not {"team", "team_leader", "team_goal", "leads"} & set(wanted):
        return
    teams = world.formation.teams if world.formation else ()
    for i, robot in enumerate(world.robots):
        if robot.role != role:
            continue
        team = team_of(world, robot.name)
        k = teams.index(team) if team is not None else -1
        where = f"formation.teams[{k}]" if team is not None else f"robots[{i}]"
        if team is None and ("team" in wanted or "team_leader" in wanted):
            raise WorldError(
                where,
                f"'{robot.name}' runs '{stack}' (agents.{role}.stack), which needs a team, but it "
                "is in none of formation.teams",
            )
        if team is not None and "team_leader" in wanted and team.leader in (None, robot.name):
            why = "has no leader" if team.leader is None else "is led by this robot itself"
            raise WorldError(
                f"{where}.leader",
                f"'{robot.name}' runs the follower '{stack}' (agents.{role}.stack), but team "
                f"'{team.name}' {why}: name its leader, a robot running a leader stack",
            )
        if team is not None and "leads" in wanted and team.leader != robot.name:
            led = f"is led by '{team.leader}'" if team.leader else "is a leaderless flock"
            raise WorldError(
                f"{where}.leader",
                f"'{robot.name}' runs the leader '{stack}' (agents.{role}.stack), but its team "
                f"'{team.name}' {led}: one leader per team",
            )
        if "team_goal" in wanted:
            goal = team_goal(world, team)[0] if team is not None else None
            if goal is None and world.goal is None:
                raise WorldError(
                    f"{where}.goal" if team is not None else "goal",
                    f"'{robot.name}' runs '{stack}' (agents.{role}.stack), which migrates to a "
                    "goal, but neither its team nor the world has one (add goal: [x, y] to the "
                    "team, or goal: {position: [x, y]})",
                )


def _on_the_default_slot(world: WorldSpec) -> list[tuple[int, str]]:
    """(index, name) of the leader's followers that formation.offsets gives no slot."""
    offsets = world.formation.offsets if world.formation else {}
    return [
        (i, r.name)
        for i, r in enumerate(world.robots)
        if r.role in world.agents
        and "leader" in needs(world.agents[r.role].stack)
        and r.name not in offsets
    ]


def check_default_slots(world: WorldSpec) -> None:
    """Two or more followers left on the default slot would drive to the same place and push
    each other: refused (issue 25: two followers given the same slot), naming the first."""
    shared = _on_the_default_slot(world)
    if len(shared) > 1:
        names = ", ".join(f"'{name}'" for _, name in shared)
        raise WorldError(
            "formation.offsets",
            f"followers {names} have no slot, so they would share the default slot "
            f"{DEFAULT_SLOT_M} m in the leader's frame and crowd each other: give each its own "
            "(formation: {offsets: {NAME: [x, y]}})",
        )


def world_warnings(world: WorldSpec) -> tuple[str, ...]:
    """One-line warnings for what loads and runs but is likely a slip (kept in results.json)."""
    return tuple(
        f"robots[{i}] ('{name}') follows the leader but formation.offsets has no entry for it: "
        f"it takes the default slot {DEFAULT_SLOT_M} m in the leader's frame"
        for i, name in _on_the_default_slot(world)
    )
