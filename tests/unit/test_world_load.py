"""Loading good world files: the YAML becomes exactly the expected frozen dataclasses."""

from __future__ import annotations

import dataclasses
import math
from typing import Literal

import pytest

from lfbullet.core.registry import stacks
from lfbullet.core.schema import spec_field
from lfbullet.core.types import Pose2D
from lfbullet.world import (
    AgentSpec,
    ArenaSpec,
    FormationSpec,
    GoalSpec,
    MotionSpec,
    ObstacleSpec,
    RadioSpec,
    RingSpec,
    RobotSpec,
    SensorSuiteSpec,
    SimSpec,
    WorldError,
    WorldSpec,
    load_world,
    parse_world,
)
from lfbullet.world.convert import from_mapping

# A complete, valid world; test_world_errors.py breaks it one field at a time.
GOOD = """\
# test world: the docs/architecture.md §5 example with stacks that exist
name: u_trap
description: one line
seed: 7
sim: {physics_hz: 240, control_hz: 20, duration_s: 90, stop: leader_at_goal}
arena: {size: [3.0, 3.0], walls: true}
goal: {position: [1.2, 1.2], tolerance: 0.08}
obstacles:
  - {shape: box, center: [0.3, 0.0], size: [0.05, 0.8], yaw: 0.0}
  - {shape: cylinder, center: [-0.4, 0.6], radius: 0.08}
  - shape: cylinder
    radius: 0.04
    motion: {waypoints: [[-1.0, 0.5], [1.0, 0.5]], speed_mps: 0.06, mode: pingpong}
robots:
  - {name: leader, role: leader, pose: [-1.2, -1.2, 0.0]}
  - {name: f1, role: follower, pose: [-1.4, -1.2, 0.0]}
  - {name: w1, role: wanderer, pose: [1.0, -1.0, 4.0]}
formation: {type: leader_follower, offsets: {f1: [-0.15, 0.0]}}
agents:
  leader: {stack: go_to_goal, speed_mps: 0.12}
  follower: {stack: braitenberg}
sensors:
  leader: {ring: {rays: 8, range_m: 1e0, rate_hz: 10}, gps: null}
radio: {drop_prob: 0.1}
"""


def test_good_world_round_trips_to_the_expected_dataclasses() -> None:
    registry = stacks()
    go, wander = registry["go_to_goal"].params, registry["braitenberg"].params
    expected = WorldSpec(
        name="u_trap",
        description="one line",
        seed=7,
        sim=SimSpec(physics_hz=240, control_hz=20, duration_s=90.0, stop="leader_at_goal"),
        arena=ArenaSpec(size=(3.0, 3.0), walls=True),
        goal=GoalSpec(position=(1.2, 1.2), tolerance=0.08),
        obstacles=(
            ObstacleSpec(shape="box", center=(0.3, 0.0), size=(0.05, 0.8), yaw=0.0),
            ObstacleSpec(shape="cylinder", center=(-0.4, 0.6), radius=0.08),
            ObstacleSpec(
                shape="cylinder",
                radius=0.04,
                motion=MotionSpec(
                    waypoints=((-1.0, 0.5), (1.0, 0.5)), speed_mps=0.06, mode="pingpong"
                ),
            ),
        ),
        robots=(
            RobotSpec("leader", "leader", Pose2D(-1.2, -1.2, 0.0)),
            RobotSpec("f1", "follower", Pose2D(-1.4, -1.2, 0.0)),
            RobotSpec("w1", "wanderer", Pose2D(1.0, -1.0, 4.0 - 2 * math.pi)),
        ),
        formation=FormationSpec(type="leader_follower", offsets={"f1": (-0.15, 0.0)}),
        agents={
            "leader": AgentSpec("go_to_goal", go(speed_mps=0.12)),
            "follower": AgentSpec("braitenberg", wander()),
            "wanderer": AgentSpec("braitenberg", wander()),  # the role's default stack
        },
        sensors={
            "leader": SensorSuiteSpec(ring=RingSpec(rays=8, range_m=1.0, rate_hz=10.0), gps=None)
        },
        radio=RadioSpec(drop_prob=0.1),
    )
    world = parse_world(GOOD, "good.yaml")
    assert world == expected
    assert world.source == "good.yaml"
    assert isinstance(world.sim.duration_s, float) and isinstance(world.robots, tuple)
    assert world.sensors_for("f1") == SensorSuiteSpec()


def test_load_world_reads_the_file_and_seed_override_replaces_the_seed(tmp_path) -> None:
    path = tmp_path / "good.yaml"
    path.write_text(GOOD)
    assert load_world(path).seed == 7
    world = load_world(str(path), seed_override=123)
    assert world.seed == 123
    assert world.source == str(path)
    assert dataclasses.replace(world, seed=7) == load_world(path)


@pytest.mark.parametrize("seed", [-1, 1.5, True])
def test_bad_seed_override_is_an_error(tmp_path, seed) -> None:
    path = tmp_path / "good.yaml"
    path.write_text(GOOD)
    with pytest.raises(WorldError, match=r"^.*good\.yaml: seed: --seed"):
        load_world(path, seed_override=seed)


def test_anchors_and_merge_keys_are_allowed() -> None:
    text = GOOD.replace(
        "sensors:\n  leader: {ring: {rays: 8, range_m: 1e0, rate_hz: 10}, gps: null}",
        "sensors:\n  leader: &suite {ring: {rays: 8}, gps: null}\n"
        "  follower: {<<: *suite, ring: null}\n  wanderer: *suite",
    )
    world = parse_world(text)
    assert world.sensors["wanderer"] == world.sensors["leader"]
    assert world.sensors["follower"] == dataclasses.replace(world.sensors["leader"], ring=None)


@dataclasses.dataclass(frozen=True)
class _Inner:
    k: Literal["a", "b"] = spec_field("a", doc="a choice")


@dataclasses.dataclass(frozen=True)
class _Outer:
    xs: tuple[float, ...] = spec_field(doc="numbers")
    named: dict[str, _Inner] = spec_field(factory=dict, doc="inner by name")
    maybe: int | None = spec_field(None, doc="optional")
    flag: bool = spec_field(False, doc="a flag")


def test_generic_converter_handles_every_supported_field_type() -> None:
    data = {"xs": [1, 2.5], "named": {"p": {"k": "b"}, "q": {}}, "maybe": 3, "flag": True}
    out = from_mapping(_Outer, data, "top")
    assert out == _Outer(
        xs=(1.0, 2.5), named={"p": _Inner("b"), "q": _Inner("a")}, maybe=3, flag=True
    )
    assert all(isinstance(x, float) for x in out.xs)
    with pytest.raises(WorldError, match=r"^top\.named\.p\.k: the string 'c' is not one of a \| b"):
        from_mapping(_Outer, {"xs": [], "named": {"p": {"k": "c"}}}, "top")
    with pytest.raises(WorldError, match=r"^top\.xs: required key is missing"):
        from_mapping(_Outer, {}, "top")


@dataclasses.dataclass(frozen=True)
class _SelfChecking:
    n: int = spec_field(2, doc="an even number")

    def __post_init__(self) -> None:
        if self.n % 2:
            raise ValueError(f"n must be even, got {self.n}")


def test_a_dataclass_own_check_becomes_a_world_error_at_its_path() -> None:
    assert from_mapping(_SelfChecking, {"n": 4}, "agents.x") == _SelfChecking(4)
    with pytest.raises(WorldError, match=r"^agents\.x: n must be even, got 3$"):
        from_mapping(_SelfChecking, {"n": 3}, "agents.x")
