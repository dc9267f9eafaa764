"""The steppable API: step() is observe -> decide -> act, a program can drive a robot itself,
and Simulation releases its physics client as a context manager."""

from __future__ import annotations

import numpy as np
import pytest

from lfbullet.core.types import AgentOutput, WheelCommand
from lfbullet.simulation.loop import Simulation
from tests.helpers import world

# A leader with the route planner (radio, sensors, estimator all in play) and a follower.
TWO_ROBOTS = """
name: api_test
seed: 5
sim: {duration_s: 2.0, stop: duration}
arena: {size: [1.5, 1.5]}
goal: {position: [0.5, 0.3], tolerance: 0.05}
obstacles: [{shape: cylinder, center: [0.0, 0.1], radius: 0.06}]
robots:
  - {name: leader, role: leader, pose: [-0.5, -0.3, 0.0]}
  - {name: f1, role: follower, pose: [-0.65, -0.3, 0.0]}
formation: {offsets: {f1: [-0.15, 0.0]}}
sensors: {leader: {gps: {rate_hz: 5.0}}}
"""


def test_observe_decide_act_reproduces_step_exactly():
    spec = world(TWO_ROBOTS)
    with Simulation(spec) as by_step, Simulation(spec) as by_parts:
        for _ in range(30):
            by_step.step()
            observations = by_parts.observe()
            assert by_parts.observe() is observations  # read once per tick
            by_parts.act(by_parts.decide(observations))
        a, b = by_step.recorder.trajectory(), by_parts.recorder.trajectory()
    np.testing.assert_array_equal(a.pose, b.pose)
    np.testing.assert_array_equal(a.wheels, b.wheels)
    assert a.modes == b.modes


def test_a_program_drives_one_robot_while_the_other_runs_its_stack():
    spec = world(TWO_ROBOTS)
    spin = AgentOutput(WheelCommand(-2.0, 2.0), mode="program")
    with Simulation(spec) as sim:
        for _ in range(20):
            sim.act(sim.decide(sim.observe(), external={"leader": spin}))
        traj = sim.recorder.trajectory()
        ticks = {name: b.ticks for name, b in sim.budget.per_agent.items()}
    assert np.all(traj.wheels[:, 0] == (-2.0, 2.0))
    assert {m[0] for m in traj.modes} == {"program"}
    # Spinning in place: the leader turns but hardly moves; the follower's stack drives on.
    assert np.hypot(*(traj.pose[-1, 0, :2] - traj.pose[0, 0, :2])) < 0.01
    assert abs(traj.pose[-1, 0, 2] - traj.pose[0, 0, 2]) > 0.5
    assert ticks == {"leader": 0, "f1": 20}


def test_act_without_observe_keeps_the_sensor_rhythm():
    spec = world(TWO_ROBOTS)
    with Simulation(spec) as by_step, Simulation(spec) as lazy:
        hold = [AgentOutput(WheelCommand(1.0, 1.0))] * 2
        for _ in range(10):
            by_step.act(hold)  # act() observes first when the program has not
            lazy.observe()
            lazy.act(hold)
        for a, b in zip(by_step.observe(), lazy.observe(), strict=True):
            assert (a.encoders, a.gps, a.accel) == (b.encoders, b.gps, b.accel)
            np.testing.assert_array_equal(a.ring.ranges, b.ring.ranges)


def test_act_needs_one_output_per_robot():
    with Simulation(world(TWO_ROBOTS)) as sim, pytest.raises(ValueError, match="2 outputs"):
        sim.act([AgentOutput(WheelCommand(0.0, 0.0))])


def test_context_manager_releases_the_physics_client_even_on_error():
    with pytest.raises(RuntimeError), Simulation(world(TWO_ROBOTS)) as sim:
        raise RuntimeError("boom")
    assert sim.engine is None
