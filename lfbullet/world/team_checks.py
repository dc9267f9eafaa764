"""Load-time checks of ``formation.teams``: names, graphs, friend chains and targets.

Each problem is a :class:`WorldError` at the offending field, e.g.
``formation.teams[0].edges[2]: no robot is named 'f9'`` or
``formation.teams[0].friends.f3: friend cycle f3 -> f4 -> f3 never reaches the leader 'L'``.
"""

from __future__ import annotations

import math

from lfbullet.core.registry import DEFAULT_STACK_FOR_ROLE
from lfbullet.core.robot_model import EPUCK
from lfbullet.world.convert import did_you_mean
from lfbullet.world.errors import WorldError
from lfbullet.world.spec import WorldSpec
from lfbullet.world.team_spec import TeamSpec
from lfbullet.world.teams import listened_neighbours, team_members

LAPLACIAN_STACK = "laplacian_follower"
MATARIC_STACK = "mataric_follower"


def check_teams(world: WorldSpec) -> None:
    """Raise :class:`WorldError` for the first problem in the world's swarm teams."""
    assert world.formation is not None
    names = {r.name for r in world.robots}
    owner: dict[str, str] = {}
    seen_teams: set[str] = set()
    for k, team in enumerate(world.formation.teams):
        path = f"formation.teams[{k}]"
        if team.name in seen_teams:
            raise WorldError(f"{path}.name", f"team '{team.name}' is already defined")
        seen_teams.add(team.name)
        _known_names(team, names, path)
        for member in team_members(team):
            if member in owner:
                raise WorldError(
                    path, f"'{member}' is already in team '{owner[member]}' (one team per robot)"
                )
            owner[member] = team.name
        if len(team_members(team)) < 2:
            raise WorldError(path, "a team needs at least two robots")
        if team.leader is not None:
            _check_formation_team(world, team, path)


def _known(name: str, names: set[str], path: str) -> None:
    if name not in names:
        raise WorldError(path, f"no robot is named '{name}'{did_you_mean(name, names)}")


def _known_names(team: TeamSpec, names: set[str], path: str) -> None:
    """Every name the team block uses is a robot of the world, and of this team."""
    if team.leader is not None:
        _known(team.leader, names, f"{path}.leader")
    for i, member in enumerate(team.members):
        _known(member, names, f"{path}.members[{i}]")
    for name in team.slots:
        _known(name, names, f"{path}.slots.{name}")
        if name == team.leader:
            raise WorldError(f"{path}.slots.{name}", "the leader's slot is the origin; omit it")
    members = set(team_members(team))
    for i, edge in enumerate(team.edges):
        for end in edge:
            _known(end, names, f"{path}.edges[{i}]")
            if end not in members:
                raise WorldError(f"{path}.edges[{i}]", f"'{end}' is not in team '{team.name}'")
        if edge[0] == edge[1]:
            raise WorldError(
                f"{path}.edges[{i}]", f"an edge joins two robots, not '{edge[0]}' to itself"
            )
    for name, friend in team.friends.items():
        where = f"{path}.friends.{name}"
        _known(name, names, where)
        _known(friend.friend, names, f"{where}.friend")
        for who in (name, friend.friend):
            if who not in members:
                raise WorldError(where, f"'{who}' is not in team '{team.name}'")
        if not -math.pi < friend.bearing <= math.pi:
            raise WorldError(
                f"{where}.bearing", f"{friend.bearing:g} rad is outside (-pi, pi] (wrap it)"
            )


def _stack_of(world: WorldSpec, name: str) -> str | None:
    role = world.robot(name).role
    agent = world.agents.get(role)
    return agent.stack if agent is not None else DEFAULT_STACK_FOR_ROLE.get(role)


def _check_formation_team(world: WorldSpec, team: TeamSpec, path: str) -> None:
    """Slots for every follower; a connected graph; friend chains that end at the leader."""
    followers = [m for m in team_members(team) if m != team.leader]
    for name in followers:
        if name not in team.slots:
            raise WorldError(
                f"{path}.slots", f"follower '{name}' has no slot (its place relative to the leader)"
            )
    _distinct_slots(team, path)
    if team.edges:
        _connected(team, path)
    for name in followers:
        stack = _stack_of(world, name)
        if stack == LAPLACIAN_STACK and not listened_neighbours(team, name):
            raise WorldError(
                f"{path}.edges",
                f"Laplacian follower '{name}' has no neighbour: add an edge that joins it",
            )
        if stack == MATARIC_STACK and name not in team.friends:
            raise WorldError(f"{path}.friends", f"Mataric follower '{name}' has no friend")
    for name in team.friends:
        if name == team.leader:
            raise WorldError(f"{path}.friends.{name}", "the leader follows no friend")
        _friend_chain(team, name, f"{path}.friends.{name}")
    _targets_within_hearing(world, team, path)


def _targets_within_hearing(world: WorldSpec, team: TeamSpec, path: str) -> None:
    """A follower whose target keeps a mate farther away than its range-and-bearing sensor
    hears could never hold its place: a Mataric friend's target range, a Laplacian neighbour's
    distance between slots."""
    slots = {team.leader: (0.0, 0.0), **team.slots} if team.leader else dict(team.slots)
    for name in team_members(team):
        sensor = world.sensors_for(world.robot(name).role).range_bearing
        if sensor is None:
            continue  # refused where the stack's needs are checked
        stack, entry = _stack_of(world, name), team.friends.get(name)
        if stack == MATARIC_STACK and entry is not None and entry.range_m > sensor.range_m:
            raise WorldError(
                f"{path}.friends.{name}.range_m",
                f"target {entry.range_m:g} m is beyond what '{name}' hears "
                f"(sensors.{world.robot(name).role}.range_bearing.range_m = {sensor.range_m:g})",
            )
        if stack != LAPLACIAN_STACK or name not in slots:
            continue
        for mate in listened_neighbours(team, name):
            if mate in slots and math.dist(slots[name], slots[mate]) > sensor.range_m:
                raise WorldError(
                    f"{path}.edges",
                    f"'{name}' and '{mate}' keep {math.dist(slots[name], slots[mate]):.3g} m "
                    f"apart in the formation, beyond what '{name}' hears "
                    f"(sensors.{world.robot(name).role}.range_bearing.range_m = "
                    f"{sensor.range_m:g})",
                )


def _distinct_slots(team: TeamSpec, path: str) -> None:
    """Slots (the leader's at the origin) a robot diameter apart: two followers given one slot
    would push each other for the whole run."""
    diameter = 2 * EPUCK.body_radius_m
    taken: list[tuple[str, tuple[float, float]]] = [(f"the leader '{team.leader}'", (0.0, 0.0))]
    for name, slot in team.slots.items():
        for other, theirs in taken:
            gap = math.dist(slot, theirs)
            if gap < diameter:
                raise WorldError(
                    f"{path}.slots.{name}",
                    f"({slot[0]:g}, {slot[1]:g}) is {gap:.3g} m from the slot of {other}, less "
                    f"than one robot diameter ({diameter:g} m): give each follower its own place",
                )
        taken.append((f"'{name}'", slot))


def _connected(team: TeamSpec, path: str) -> None:
    """The team's graph, edges taken both ways, joins every member."""
    members = team_members(team)
    adjacent: dict[str, set[str]] = {m: set() for m in members}
    for a, b in team.edges:
        adjacent[a].add(b)
        adjacent[b].add(a)
    reached, frontier = {members[0]}, [members[0]]
    while frontier:
        for other in adjacent[frontier.pop()] - reached:
            reached.add(other)
            frontier.append(other)
    cut = [m for m in members if m not in reached]
    if cut:
        raise WorldError(
            f"{path}.edges",
            f"the formation graph is disconnected: {', '.join(cut)} cannot be reached from "
            f"'{members[0]}'",
        )


def _friend_chain(team: TeamSpec, start: str, path: str) -> None:
    """Following friends from ``start`` reaches the leader without repeating a robot."""
    chain = [start]
    while chain[-1] != team.leader:
        entry = team.friends.get(chain[-1])
        if entry is None:
            raise WorldError(
                path,
                f"friend chain {' -> '.join(chain)} ends at '{chain[-1]}', which has no friend "
                f"and is not the leader '{team.leader}'",
            )
        if entry.friend in chain:
            loop = " -> ".join([*chain, entry.friend])
            raise WorldError(path, f"friend cycle {loop} never reaches the leader '{team.leader}'")
        chain.append(entry.friend)
