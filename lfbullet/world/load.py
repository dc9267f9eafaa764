"""Loading a world file: YAML -> plain data -> WorldSpec -> semantic checks (docs/architecture.md
§5).

Every problem raises :class:`~lfbullet.world.errors.WorldError` with a one-line message
``<file>: <field path>: <what is wrong>``; nothing downstream ever sees the YAML dicts.
"""

from __future__ import annotations

import dataclasses
import os
import re
import weakref
from typing import Any

from lfbullet.core.registry import DEFAULT_STACK_FOR_ROLE, stacks
from lfbullet.system.files import AmbiguousWorld, bundled_worlds, resolve_world_file
from lfbullet.world.checks import check_world
from lfbullet.world.convert import did_you_mean, from_mapping, kind
from lfbullet.world.errors import WorldError
from lfbullet.world.estimate import check_estimate
from lfbullet.world.groups import expand_groups, group_of
from lfbullet.world.safe_yaml import parse_yaml, read_yaml_text
from lfbullet.world.spec import AgentSpec, WorldSpec
from lfbullet.world.stack_checks import check_stacks

__all__ = ["WorldError", "checked_world", "load_world", "parse_world", "world_from_data"]


def load_world(path: str | os.PathLike[str], seed_override: int | None = None) -> WorldSpec:
    """Read, convert and check the world file at ``path`` — a file, or a bundled world by the
    name ``lfbullet --list-worlds`` prints (``u_trap``, ``swarm/mataric_n5``, ``mataric_n5``,
    ``worlds/u_trap.yaml`` from any directory); ``seed_override`` replaces its seed.

    Errors name the file as the caller gave it (``worlds/x.yaml``), so the user recognises it.
    """
    try:
        resolved = resolve_world_file(path)
    except AmbiguousWorld as exc:
        raise WorldError("", str(exc)) from None
    if not (resolved.exists() or os.path.islink(resolved)):
        raise WorldError("", no_such_world(os.fspath(path)))
    source = os.fspath(path) if os.fspath(resolved) == os.fspath(path) else os.fspath(resolved)
    return parse_world(read_yaml_text(source, source), source, seed_override)


def no_such_world(name: str) -> str:
    """What to say when ``name`` is neither a file nor a bundled world: the nearest bundled
    names and where to list them."""
    bundled = bundled_worlds()
    names = {*bundled, *(listed.rsplit("/", 1)[-1] for listed in bundled)}
    guess = did_you_mean(os.path.splitext(name)[0].replace(os.sep, "/"), names, False)
    listing = "(lfbullet --list-worlds lists them)"
    return f"{name}: no such world file, nor a bundled world{guess} {listing}"


def as_world(world: WorldSpec | str | os.PathLike[str], seed: int | None = None) -> WorldSpec:
    """``world`` itself (a WorldSpec, with its seed replaced by ``seed`` if given) or the world
    file (or bundled world name) loaded with :func:`load_world`."""
    if isinstance(world, WorldSpec):
        return world if seed is None else dataclasses.replace(world, seed=seed)
    return load_world(world, seed)


def parse_world(text: str, source: str = "<memory>", seed_override: int | None = None) -> WorldSpec:
    """Convert and check world-file text; ``source`` is the name used in error messages."""
    try:
        data = parse_yaml(text)
    except WorldError as exc:
        raise exc.in_source(source) from None
    return world_from_data(data, source, seed_override)


def world_from_data(
    data: Any, source: str = "<memory>", seed_override: int | None = None
) -> WorldSpec:
    """Convert and check already-parsed YAML data (what :func:`parse_world` does after parsing)."""
    try:
        return _build(data, source, seed_override)
    except WorldError as exc:
        raise exc.in_source(source) from None


def _build(data: Any, source: str, seed_override: int | None) -> WorldSpec:
    if data is None:
        raise WorldError("", "file is empty: a world needs at least name, arena and robots")
    if not isinstance(data, dict):
        raise WorldError(
            "",
            f"the top level must be a mapping (name:, arena:, robots:, ...), got {kind(data)}",
        )
    world = from_mapping(WorldSpec, data)
    if seed_override is not None:
        if (
            isinstance(seed_override, bool)
            or not isinstance(seed_override, int)
            or seed_override < 0
        ):
            raise WorldError(
                "seed", f"--seed must be a non-negative integer, got {seed_override!r}"
            )
        world = dataclasses.replace(world, seed=seed_override)
    written, world = world, expand_groups(world)
    try:
        check_world(world)
        world = dataclasses.replace(world, agents=_with_default_agents(world), source=source)
    except WorldError as exc:
        raise _in_group(exc, written) from None
    check_stacks(world)  # what each stack needs, once every role has its stack
    check_estimate(world)
    _CHECKED[id(world)] = world
    return world


# The WorldSpecs the loader or checked_world passed, so that a Simulation given one does not
# check it again (a check costs up to about a second at 10,000 robots); a spec changed with
# dataclasses.replace is a new object and is checked. Weak: a spec no one holds is forgotten.
_CHECKED: weakref.WeakValueDictionary[int, WorldSpec] = weakref.WeakValueDictionary()


def checked_world(world: WorldSpec) -> WorldSpec:
    """``world`` held to every check a world file is (declared bounds, cross-field checks, what
    the stacks need, the load-time estimate), with omitted roles given their default stack.

    For worlds built or changed in code (``dataclasses.replace``, a WorldSpec written by hand):
    :class:`lfbullet.simulation.loop.Simulation` calls it on what it is given, so
    ``control_hz: 0`` or a NaN pose is a :class:`WorldError` (a ValueError) naming the field,
    not a ZeroDivisionError or a NaN run.
    """
    if not isinstance(world, WorldSpec):
        raise TypeError(f"a Simulation needs a WorldSpec (see load_world), got {kind(world)}")
    if _CHECKED.get(id(world)) is world:
        return world
    source = world.source or "<world built in code>"
    world = expand_groups(world)  # a world built in code may still hold its groups
    try:
        check_world(world, in_code=True)
        if any(r.role not in world.agents for r in world.robots):
            world = dataclasses.replace(world, agents=_with_default_agents(world))
        check_stacks(world)
        check_estimate(world)
    except WorldError as exc:
        raise exc.in_source(source) from None
    except (TypeError, AttributeError) as exc:  # a field of the wrong kind (a str for a float)
        raise WorldError("", f"not a valid world: {exc}", source) from None
    _CHECKED[id(world)] = world
    return world


_ROBOT_PATH = re.compile(r"robots\[(\d+)\]")


def _in_group(exc: WorldError, written: WorldSpec) -> WorldError:
    """``exc`` with each robot a group generated named by its group (the file has no
    ``robots[k]`` for it): ``groups[0] (robot r17)``."""

    def name(match: re.Match[str]) -> str:
        found = group_of(written, int(match.group(1)))
        if found is None:
            return match.group(0)
        g, k = found
        return f"groups[{g}] (robot {written.groups[g].name}{k})"

    return WorldError(_ROBOT_PATH.sub(name, exc.where), _ROBOT_PATH.sub(name, exc.message))


def _with_default_agents(world: WorldSpec) -> dict[str, AgentSpec]:
    """The agents block with every role present, omitted roles given their default stack."""
    agents = dict(world.agents)
    for i, robot in enumerate(world.robots):
        if robot.role in agents:
            continue
        default = DEFAULT_STACK_FOR_ROLE.get(robot.role)
        if default is None:
            raise WorldError(
                f"robots[{i}].role",
                f"role '{robot.role}' has no default stack: add agents: {{{robot.role}: "
                f"{{stack: NAME}}}} (stacks: {', '.join(sorted(stacks()))})",
            )
        agents[robot.role] = AgentSpec(stack=default, params=stacks()[default].params())
    return agents
