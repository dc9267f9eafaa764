"""Closed-loop swarm runs: a free flock reaches its goal, formations cross the corridor with no
contact and nobody left behind, the crossing is deterministic per seed, the displacement
Laplacian holds an echelon on a path graph through a turn."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from lfbullet.core.robot_model import EPUCK
from lfbullet.core.types import AgentOutput, WheelCommand
from lfbullet.results.document import build_results
from lfbullet.simulation.loop import Simulation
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


ECHELON = """
name: echelon_path
seed: 3
sim: {control_hz: 20, duration_s: 30, stop: duration, engine: kinematic}
arena: {size: [4.0, 4.0]}
robots:
  - {name: r0, role: leader, pose: [-1.0, 0.0, 0]}
  - {name: r1, role: follower, pose: [-1.15, 0.0, 0]}
  - {name: r2, role: follower, pose: [-1.3, 0.0, 0]}
  - {name: r3, role: follower, pose: [-1.45, 0.0, 0]}
formation:
  teams:
    - name: echelon
      leader: r0
      slots: {r1: [-0.1, -0.1], r2: [-0.2, -0.2], r3: [-0.3, -0.3]}
      edges: [[r0, r1], [r1, r2], [r2, r3]]
      goal: [1.5, 1.5]  # swarm_leader needs one; the test drives the leader itself
agents:
  leader: {stack: swarm_leader}
  follower:
    {stack: laplacian_follower, estimator: odometry,
     gains: {form: FORM, k_u: 4.0, k_i: 3.0}}
sensors:
  leader: {ring: null, range_bearing: {}}
  follower: {ring: null, range_bearing: {}}
"""


def _scripted_turn(t: float) -> WheelCommand:
    """0.06 m/s (reached over 3 s), then a smooth 90° left turn between 10 s and 20 s."""
    v, radius, axle = 0.06, EPUCK.wheel_radius_m, EPUCK.axle_m
    ramp = min(1.0, t / 3.0)
    omega = (math.pi / 2) / 8 * float(np.clip(min(t - 10.0, 20.0 - t) / 2.0, 0.0, 1.0))
    d = omega * axle / 2 / radius
    return WheelCommand(ramp * v / radius - d, ramp * v / radius + d)


def _echelon_errors(form: str) -> tuple[np.ndarray, np.ndarray, float]:
    """Each follower's distance from its slot per tick, the times and the leader's final yaw."""
    spec = world(ECHELON.replace("FORM", form))
    with Simulation(spec) as sim:
        for k in range(int(spec.sim.duration_s * spec.sim.control_hz)):
            leader = AgentOutput(_scripted_turn(k / spec.sim.control_hz), mode="scripted")
            sim.act(sim.decide(sim.observe(), external={"r0": leader}))
        traj = sim.recorder.trajectory()
    slots = np.array([[0.0, 0.0], [-0.1, -0.1], [-0.2, -0.2], [-0.3, -0.3]])
    offset = traj.pose[:, :, :2] - traj.pose[:, :1, :2]
    return np.hypot(*(offset - slots).transpose(2, 0, 1))[:, 1:], traj.t, traj.pose[-1, 0, 2]


def test_displacement_laplacian_holds_an_echelon_on_a_path_graph_through_a_turn() -> None:
    """Started as a column, the echelon forms within 10 s and then holds within 0.05 m of every
    slot while the leader turns by 90°; the distance form (the paper's) folds it."""
    errors, t, yaw = _echelon_errors("displacement")
    assert yaw == pytest.approx(math.pi / 2, abs=0.02)
    assert errors[t >= 10.0].max() < 0.05
    folded, t, _ = _echelon_errors("distance")
    assert folded[t >= 10.0].max() > 0.1


def test_offset_teams_pass_each_other_without_contact() -> None:
    """Two wedges meeting head-on 0.3 m off each other's line both detour away and pass."""
    doc = build_results(
        run_world(load_world(WORLDS / "swarm/crossing_offset.yaml", seed_override=1)), {}
    )
    assert doc["team"]["collisions"]["robot"] == 0
    for team in doc["team"]["formation"].values():
        assert team["leader_reached_goal"]
        assert team["left_behind"] == []
