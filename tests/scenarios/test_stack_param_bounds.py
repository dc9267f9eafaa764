"""Every numeric stack parameter set to 0 or -1 is refused on loading or runs: never a crash."""

from __future__ import annotations

import dataclasses
import itertools
import typing

import pytest
import yaml

from lfbullet.core.registry import stacks
from lfbullet.world import WorldError, parse_world
from lfbullet.world.convert import input_fields
from tests.helpers import run_world

BASE = {
    "name": "probe",
    "sim": {"duration_s": 0.3},
    "arena": {"size": [2.0, 2.0]},
    "goal": {"position": [0.5, 0.0]},
    "robots": [
        {"name": "leader", "role": "leader", "pose": [-0.5, 0.0, 0.0]},
        {"name": "f1", "role": "follower", "pose": [-0.7, 0.0, 0.0]},
    ],
    "formation": {"offsets": {"f1": [-0.15, 0.0]}},
}


def _numeric_paths(cls: type, prefix: tuple[str, ...] = ()) -> list[tuple[str, ...]]:
    """Key paths of every int or float parameter, nested parameter groups included."""
    hints, paths = typing.get_type_hints(cls), []
    for name in input_fields(cls):
        tp = hints[name]
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        if tp in (int, float) or (len(args) == 1 and args[0] in (int, float)):
            paths.append((*prefix, name))
        elif dataclasses.is_dataclass(tp):
            paths += _numeric_paths(tp, (*prefix, name))
    return paths


def _nested(path: tuple[str, ...], value: float) -> dict:
    return {path[0]: value if len(path) == 1 else _nested(path[1:], value)}


def _controllers(cls: type) -> list[dict]:
    """The stack's defaults, plus ``controller: fuzzy`` where it has that choice."""
    hint = typing.get_type_hints(cls).get("controller")
    return [{}, {"controller": "fuzzy"}] if "fuzzy" in typing.get_args(hint) else [{}]


@pytest.mark.parametrize("stack", sorted(stacks()))
def test_zero_or_negative_parameters_never_crash_a_run(stack: str) -> None:
    role = "follower" if "follower" in stack else "leader"
    params = stacks()[stack].params
    crashes = []
    for base, path, value in itertools.product(
        _controllers(params), _numeric_paths(params), (-1, 0)
    ):
        agent = {"stack": stack, **base, **_nested(path, value)}
        try:
            world = parse_world(yaml.safe_dump({**BASE, "agents": {role: agent}}), "<probe>")
        except WorldError:
            continue
        try:
            run_world(world)
        except Exception as exc:  # noqa: BLE001 - the test reports every kind of crash
            crashes.append(f"{base} {'.'.join(path)}={value}: {type(exc).__name__}: {exc}")
    assert crashes == []
