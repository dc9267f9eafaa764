"""worlds/li_chen_2005_torque.yaml closed loop: the torque-driven leader (adaptive NN, payload,
disturbance) and its velocity-driven follower reach the goal without a collision, and the NN
tracks its reference more closely than the no-learning PD baseline on the same world."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from lfbullet.core.registry import stacks
from lfbullet.metrics.mission import clearance
from lfbullet.simulation.loop import Simulation
from lfbullet.world.load import load_world

WORLD = Path(__file__).resolve().parents[2] / "worlds" / "li_chen_2005_torque.yaml"


def run(stack: str):
    """Run the world with the leader on ``stack``; (world, result, per-tick |e| on board)."""
    world = load_world(WORLD)
    leader = world.agents["leader"]
    if leader.stack != stack:
        params_cls = stacks()[stack].params
        shared = {f.name: getattr(leader.params, f.name) for f in dataclasses.fields(params_cls)}
        leader = dataclasses.replace(leader, stack=stack, params=params_cls(**shared))
        world = dataclasses.replace(world, agents={**world.agents, "leader": leader})
    sim = Simulation(world)
    errors = []
    try:
        while sim.stop_reason() is None:
            errors.append(sim.step()[0].stats["error_m"])
        return world, sim.run(), np.array(errors)
    finally:
        sim.close()


@pytest.fixture(scope="module")
def nn():
    return run("path_follower_nn")


def test_pair_reaches_goal_without_collision_in_torque_mode(nn):
    world, result, _ = nn
    assert world.robots[0].drive == "torque" and world.robots[0].disturbance
    assert result.stop_reason == "leader_at_goal"
    assert result.trajectory.contacts == ()
    for robot in (0, 1):
        assert clearance(world, result.trajectory, robot).min() > 0.01


def test_nn_tracks_closer_than_pd_under_payload_and_disturbance(nn):
    _, _, nn_error = nn
    _, pd_result, pd_error = run("path_follower_pd")
    assert np.sqrt(np.mean(nn_error**2)) < 0.5 * np.sqrt(np.mean(pd_error**2))
    assert nn_error[-20:].max() < 0.005
