"""Every numeric stack parameter set to 0 or -1 is refused on loading or runs: never a crash."""

from __future__ import annotations

import typing

import pytest
import yaml

from lfbullet.agents.registry import stacks
from lfbullet.simulation import Simulation
from lfbullet.world import WorldError, parse_world
from lfbullet.world.convert import input_fields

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


def _numeric_fields(cls: type) -> list[str]:
    hints = typing.get_type_hints(cls)
    return [name for name in input_fields(cls) if hints[name] in (int, float)]


@pytest.mark.parametrize("stack", sorted(stacks()))
def test_zero_or_negative_parameters_never_crash_a_run(stack: str) -> None:
    role = "follower" if "follower" in stack else "leader"
    crashes = []
    for name in _numeric_fields(stacks()[stack].params):
        for value in (-1, 0):
            world_data = {**BASE, "agents": {role: {"stack": stack, name: value}}}
            try:
                world = parse_world(yaml.safe_dump(world_data), "<probe>")
            except WorldError:
                continue
            sim = Simulation(world)
            try:
                sim.run()
            except Exception as exc:  # noqa: BLE001 - the test reports every kind of crash
                crashes.append(f"{name}={value}: {type(exc).__name__}: {exc}")
            finally:
                sim.close()
    assert crashes == []
