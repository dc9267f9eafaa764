"""Swarm teams of a world: who belongs to which team and what each robot is told about it.

A team (``formation.teams[k]``) is a leader with followers or, without a leader, a flock. Each
robot's firmware gets a :class:`~lfbullet.core.types.TeamView` when it is built: its leader, the
graph neighbours whose pings the Laplacian law uses (with the desired ranges B_ij = ||g_i − g_j||
between their slots, the leader's slot being the origin, and the world-frame slot offsets
g_j − g_i for the displacement form), its Mataric friend target, its slot and
the team's migration goal. The leader never takes part in the Laplacian consensus: an edge that
touches it is heard by the follower only.
"""

from __future__ import annotations

import math

from lfbullet.core.types import TeamView
from lfbullet.world.spec import WorldSpec
from lfbullet.world.team_spec import TeamSpec

DEFAULT_TOLERANCE_M = 0.05


def team_members(team: TeamSpec) -> tuple[str, ...]:
    """Every robot of the team, leader first, then ``members``, then any other slot names."""
    names = ([team.leader] if team.leader else []) + list(team.members) + list(team.slots)
    return tuple(dict.fromkeys(names))


def team_slot(team: TeamSpec, name: str) -> tuple[float, float] | None:
    """Place of ``name`` relative to the leader (world frame); the leader's is the origin."""
    if name == team.leader:
        return (0.0, 0.0)
    return team.slots.get(name)


def listened_neighbours(team: TeamSpec, name: str) -> tuple[str, ...]:
    """The robots whose pings ``name`` uses in the Laplacian law (none for the leader)."""
    if name == team.leader:
        return ()
    out = [b if a == name else a for a, b in team.edges if name in (a, b)]
    return tuple(dict.fromkeys(out))


def team_goal(world: WorldSpec, team: TeamSpec) -> tuple[tuple[float, float] | None, float]:
    """The team's migration goal and tolerance (the world goal's where the team gives none)."""
    goal = team.goal or (world.goal.position if world.goal else None)
    tolerance = team.tolerance or (world.goal.tolerance if world.goal else DEFAULT_TOLERANCE_M)
    return goal, tolerance


def leader_goals(world: WorldSpec) -> list[tuple[str, tuple[float, float], float]]:
    """(leader, goal, tolerance) of every formation team that has a goal."""
    teams = world.formation.teams if world.formation else ()
    out = []
    for team in teams:
        goal, tolerance = team_goal(world, team)
        if team.leader is not None and goal is not None:
            out.append((team.leader, goal, tolerance))
    return out


def team_of(world: WorldSpec, name: str) -> TeamSpec | None:
    """The team ``name`` belongs to, or None."""
    teams = world.formation.teams if world.formation else ()
    return next((t for t in teams if name in team_members(t)), None)


def team_view(world: WorldSpec, name: str) -> TeamView | None:
    """What robot ``name``'s firmware is told about its team (None when it is in none)."""
    team = team_of(world, name)
    if team is None:
        return None
    assert world.formation is not None
    slot = team_slot(team, name)
    neighbours, offsets = [], []
    for other in listened_neighbours(team, name):
        a, b = team_slot(team, name), team_slot(team, other)
        desired = math.dist(a, b) if a is not None and b is not None else 0.0
        neighbours.append((other, desired))
        if a is not None and b is not None:
            offsets.append((other, b[0] - a[0], b[1] - a[1]))
    friend = team.friends.get(name)
    goal, tolerance = team_goal(world, team)
    rivals = tuple(t.leader for t in world.formation.teams if t.leader and t is not team)
    mates = [(m, team_slot(team, m)) for m in team_members(team) if m != name]
    mate_slots = (
        tuple((m, s[0], s[1]) for m, s in mates if s is not None) if name == team.leader else ()
    )
    return TeamView(
        name=team.name,
        leader=team.leader,
        members=team_members(team),
        goal=goal,
        goal_tolerance=tolerance,
        slot=None if name == team.leader else slot,
        neighbours=tuple(neighbours),
        neighbour_offsets=tuple(offsets),
        friend=(friend.friend, friend.range_m, friend.bearing) if friend else None,
        other_leaders=rivals,
        mate_slots=mate_slots,
    )
