"""Closed-loop swarm runs: a free flock reaches its goal, formations cross the corridor with no
contact and nobody left behind, the crossing is deterministic per seed."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from lfbullet.results.document import build_results
from lfbullet.world import load_world
from tests.helpers import run_world, world

WORLDS = Path(__file__).resolve().parents[2] / "worlds"

FREE_FLOCK = """
name: free_flock
sim: {duration_s: 40, stop: duration}
arena: {size: [3.0, 1.6]}
goal: {position: [0.7, 0.0], tolerance: 0.2}
robots:
  - {name: f0, role: flocker, pose: [-0.6, 0.0, 0.0]}
  - {name: f1, role: flocker, pose: [-0.75, -0.15, 0.4]}
  - {name: f2, role: flocker, pose: [-0.75, 0.15, -0.4]}
  - {name: f3, role: flocker, pose: [-0.9, -0.3, 0.8]}
  - {name: f4, role: flocker, pose: [-0.9, 0.3, -0.8]}
formation:
  teams:
    - {name: flock, members: [f0, f1, f2, f3, f4]}
agents:
  flocker: {stack: flocking, migration_weight: 0.03, boost_radius_m: 2.0}
sensors:
  flocker: {ring: null, range_bearing: {}}
"""


def test_flock_of_five_reaches_its_migration_goal_without_contact() -> None:
    result = run_world(world(FREE_FLOCK))
    doc = build_results(result, {})
    centroid = result.trajectory.pose[-1, :, :2].mean(axis=0)
    assert np.hypot(*(centroid - [0.7, 0.0])) < 0.2
    assert doc["team"]["collisions"]["robot"] == 0
    flock = doc["team"]["flocking"]["flock"]
    assert flock["robot_contacts"] == 0
    assert 0.0 < flock["mean"] < 1.0
    # the flock stays together: no mate farther than 0.6 m from the centroid at the end
    spread = np.hypot(*(result.trajectory.pose[-1, :, :2] - centroid).T)
    assert spread.max() < 0.6


@pytest.mark.parametrize("name", ["swarm/mataric_n3", "swarm/laplacian_k3"])
def test_formation_crosses_the_corridor(name: str) -> None:
    doc = build_results(run_world(load_world(WORLDS / f"{name}.yaml", seed_override=1)), {})
    team = doc["team"]["formation"]["wedge"]
    assert team["leader_reached_goal"]
    assert team["robot_contacts"] == 0
    assert team["left_behind"] == []
    assert 0.2 < team["mean"] < 1.0


def test_crossing_is_deterministic_per_seed() -> None:
    base = load_world(WORLDS / "swarm_crossing.yaml")
    short = dataclasses.replace(base, sim=dataclasses.replace(base.sim, duration_s=4.0))
    runs = [run_world(dataclasses.replace(short, seed=s)).trajectory for s in (4, 4, 5)]
    np.testing.assert_array_equal(runs[0].pose, runs[1].pose)
    assert runs[0].modes == runs[1].modes
    assert not np.array_equal(runs[0].pose, runs[2].pose)
