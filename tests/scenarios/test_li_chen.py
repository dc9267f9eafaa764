"""worlds/li_chen_2005.yaml closed loop (Li & Chen 2005): the leader plans on board and drives the
planned path, the follower (formation_follower) keeps its slot, and the pair reaches the goal
without a collision."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from lfbullet.metrics.mission import clearance, formation_error
from lfbullet.planning.polynomial import PAPER_A3, PAPER_A5
from lfbullet.simulation.loop import Simulation
from lfbullet.world.load import load_world

WORLD = Path(__file__).resolve().parents[2] / "worlds" / "li_chen_2005.yaml"


@pytest.fixture(scope="module")
def run():
    world = load_world(WORLD)
    with Simulation(world) as sim:
        result = sim.run()
        leader = sim.agents[0]
        return world, result, leader


def test_pair_reaches_goal_without_collision(run):
    world, result, _ = run
    traj = result.trajectory
    assert result.stop_reason == "leader_at_goal"
    assert traj.contacts == ()
    goal = np.asarray(world.goal.position)
    assert np.hypot(*(traj.pose[-1, 0, :2] - goal)) <= world.goal.tolerance
    slot_error = formation_error(traj, 0, 1, world.formation.offsets["f1"])
    assert slot_error[-1] < 0.03 and slot_error.max() < 0.06
    for robot in (0, 1):
        assert clearance(world, traj, robot).min() > 0.01


def test_leader_drives_the_paper_path(run):
    """The on-board plan is the paper's polynomial and the leader's true track follows it."""
    _, result, leader = run
    assert leader.path.a5 == pytest.approx(PAPER_A5, rel=0.05)
    assert leader.path.a3 == pytest.approx(PAPER_A3, rel=0.05)
    planned = leader.tracker.path.points
    track = result.trajectory.pose[:, 0, :2]
    gap = np.hypot(*(track[:, None, :] - planned[None, ::5, :]).transpose(2, 0, 1)).min(axis=1)
    assert gap.max() < 0.02
