"""Contact episodes are classified by kind and counted once each, the same on both engines."""

from __future__ import annotations

import pytest

from lfbullet.simulation.loop import Simulation
from tests.helpers import run_ticks, world

_BASE = """
name: crash
sim: {duration_s: 20, stop: duration, engine: ENGINE}
arena: {size: [1.0, 1.0]}
obstacles:
  - {shape: cylinder, center: [0.0, 0.3], radius: 0.05}
  - shape: box
    size: [0.05, 0.05]
    motion: {waypoints: [[-0.3, -0.3], [0.3, -0.3]], speed_mps: 0.1, mode: pingpong}
robots:
"""


@pytest.fixture(params=["dynamic", "kinematic"])
def engine(request) -> str:
    return request.param


def _kinds(sim: Simulation) -> list[str]:
    return [c.kind for c in sim.recorder.trajectory().contacts]


def test_driving_into_a_wall_is_one_wall_episode(engine):
    text = (
        _BASE
        + """  - {name: r, role: probe, pose: [0.3, 0.0, 0.0]}
agents: {probe: {stack: test_constant_wheels, left: 5.0, right: 5.0}}
"""
    )
    sim = Simulation(world(text.replace("ENGINE", engine)))
    run_ticks(sim, 60)  # pushes against the east wall for ~2 s
    assert _kinds(sim) == ["wall"]
    sim.close()


def test_driving_into_a_static_obstacle_is_an_obstacle_episode(engine):
    text = (
        _BASE
        + """  - {name: r, role: probe, pose: [0.0, 0.1, 1.5708]}
agents: {probe: {stack: test_constant_wheels, left: 5.0, right: 5.0}}
"""
    )
    sim = Simulation(world(text.replace("ENGINE", engine)))
    run_ticks(sim, 40)
    assert _kinds(sim)[0] == "obstacle"
    sim.close()


def test_moving_obstacle_hitting_a_robot_is_a_moving_obstacle_episode(engine):
    text = (
        _BASE
        + """  - {name: r, role: probe, pose: [0.1, -0.3, 1.5708]}
agents: {probe: {stack: test_constant_wheels}}
"""
    )
    sim = Simulation(world(text.replace("ENGINE", engine)))
    run_ticks(sim, 100)  # the box reaches the robot after about 3.4 s
    assert _kinds(sim)[0] == "moving_obstacle"
    sim.close()


def test_two_robots_meeting_head_on_count_one_robot_episode(engine):
    text = (
        _BASE
        + """  - {name: a, role: probe, pose: [-0.15, 0.0, 0.0]}
  - {name: b, role: probe, pose: [0.15, 0.0, 3.14159]}
agents: {probe: {stack: test_constant_wheels, left: 3.0, right: 3.0}}
"""
    )
    sim = Simulation(world(text.replace("ENGINE", engine)))
    run_ticks(sim, 60)
    contacts = sim.recorder.trajectory().contacts
    assert [c.kind for c in contacts] == ["robot"]
    sim.close()
