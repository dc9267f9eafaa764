"""robots[i].drive / payload / disturbance: good values load, bad ones are one-line errors."""

from __future__ import annotations

import pytest
import yaml

from lfbullet.world import WorldError
from lfbullet.world.load import world_from_data

FILE = "worlds/x.yaml"
BASE = """
name: drive
arena: {size: [2.0, 2.0]}
goal: {position: [0.5, 0.0]}
robots:
  - {name: a, role: leader, pose: [-0.5, 0, 0], drive: torque}
  - {name: b, role: follower, pose: [-0.7, 0, 0]}
agents:
  leader: {stack: path_follower_nn}
  follower: {stack: formation_follower}
"""


def load(**robot0) -> object:
    data = yaml.safe_load(BASE)
    data["robots"][0].update(robot0)
    return world_from_data(data, FILE)


def test_torque_robot_with_payload_and_disturbance_terms_loads():
    spec = load(
        payload={"mass_kg": 0.075, "inertia_kgm2": 5e-5},
        disturbance=[
            {"kind": "constant", "left_nm": 0.001},
            {"kind": "noise", "left_nm": 0.001, "right_nm": 0.002, "hold_s": 0.2},
        ],
    )
    leader, follower = spec.robots
    assert (leader.drive, follower.drive) == ("torque", "velocity")
    assert leader.payload.mass_kg == 0.075
    assert [t.kind for t in leader.disturbance] == ["constant", "noise"]


BAD = [
    ({"drive": "torq"}, "robots[0].drive", "did you mean 'torque'"),
    ({"drive": "velocity"}, "robots[0].drive", "stack 'path_follower_nn'"),
    ({"payload": {"mass_kg": -0.1}}, "robots[0].payload.mass_kg", "at least 0"),
    ({"payload": {"mas_kg": 0.1}}, "robots[0].payload.mas_kg", "did you mean 'mass_kg'"),
    ({"payload": {"inertia_kgm2": 1.0}}, "robots[0].payload.inertia_kgm2", "at most"),
    ({"disturbance": [{"kind": "gust"}]}, "robots[0].disturbance[0].kind", "not one of"),
    ({"disturbance": [{"left_nm": 0.001}]}, "robots[0].disturbance[0].kind", "missing"),
    ({"disturbance": {"kind": "constant"}}, "robots[0].disturbance", "expected list"),
    (
        {"disturbance": [{"kind": "constant", "left_nm": 0.01}]},
        "robots[0].disturbance[0].left_nm",
        "at most 0.005",
    ),
    (
        {"disturbance": [{"kind": "constant", "right_nm": 0.004}] * 2},
        "robots[0].disturbance",
        "add up to 0.008",
    ),
    (
        {"disturbance": [{"kind": "sinusoidal", "frequency_hz": 0}]},
        "robots[0].disturbance[0].frequency_hz",
        "> 0",
    ),
]


@pytest.mark.parametrize(("robot0", "where", "words"), BAD)
def test_bad_drive_keys_are_one_line_errors_naming_the_field(robot0, where, words):
    with pytest.raises(WorldError) as caught:
        load(**robot0)
    message = str(caught.value)
    assert message.startswith(f"{FILE}: {where}: ") and "\n" not in message
    assert words in message


def test_a_torque_robot_on_a_velocity_stack_is_refused():
    data = yaml.safe_load(BASE)
    data["robots"][1]["disturbance"] = [{"kind": "constant", "left_nm": 0.001}]
    assert world_from_data(data, FILE).robots[1].disturbance  # velocity motors resist τ̄d
    data["robots"][1]["drive"] = "torque"  # formation_follower sends wheel speeds
    with pytest.raises(WorldError, match=r"robots\[1\]\.drive: .*'formation_follower'"):
        world_from_data(data, FILE)
    data = yaml.safe_load(BASE)
    data["agents"].pop("follower")  # the default follower stack is a velocity stack too
    data["robots"][1]["drive"] = "torque"
    with pytest.raises(WorldError, match=r"robots\[1\]\.drive: .*by velocity"):
        world_from_data(data, FILE)


def test_the_kinematic_engine_refuses_a_disturbance_on_a_velocity_robot():
    data = yaml.safe_load(BASE)
    data["sim"] = {"engine": "kinematic"}
    data["robots"][1]["disturbance"] = [{"kind": "constant", "left_nm": 0.001}]
    data["robots"][0]["drive"] = "velocity"
    data["agents"]["leader"] = {"stack": "path_follower"}
    with pytest.raises(WorldError, match=r"robots\[1\]\.disturbance: .*kinematic engine"):
        world_from_data(data, FILE)
