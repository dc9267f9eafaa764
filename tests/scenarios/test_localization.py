"""On-board localization closed loop: per-role estimators, no truth, outage recovery, the study."""

from __future__ import annotations

import dataclasses
import typing

import numpy as np
import pytest

from lfbullet.core.registry import stacks
from lfbullet.core.types import Observation, Pose2D
from lfbullet.estimation import ESTIMATORS
from lfbullet.sim.interface import TruthState
from lfbullet.simulation.loop import Simulation
from lfbullet.studies import localization
from lfbullet.world import WorldError, load_world
from lfbullet.world.sensor_spec import EncoderSlipSpec
from tests.helpers import world

DT = 0.05


def _goal_world(estimator: str, gps: str) -> str:
    return f"""
name: wrong_start
sim: {{duration_s: 20, stop: leader_at_goal}}
arena: {{size: [1.5, 1.5]}}
goal: {{position: [0.3, 0.0], tolerance: 0.02}}
robots:
  - {{name: solo, role: leader, pose: [-0.3, 0.0, 0.0]}}
  - {{name: w, role: wanderer, pose: [0.0, 0.6, 0.0]}}
agents: {{leader: {{stack: go_to_goal, speed_mps: 0.1, estimator: {estimator}}}}}
sensors: {{leader: {{ring: null, gps: {gps}}}}}
"""


def _types(tp, seen: set) -> set:
    """Every type reachable from a field annotation (through unions, tuples, dataclasses)."""
    for arg in typing.get_args(tp) or (tp,):
        if arg in seen or arg is Ellipsis:
            continue
        seen.add(arg)
        if typing.get_args(arg):
            _types(arg, seen)
        elif dataclasses.is_dataclass(arg):
            for hint in typing.get_type_hints(arg).values():
                _types(hint, seen)
    return seen


def test_observation_types_hold_no_truth():
    reachable = _types(Observation, set())
    assert Pose2D not in reachable and TruthState not in reachable
    names = {
        f.name for t in reachable if dataclasses.is_dataclass(t) for f in dataclasses.fields(t)
    }
    assert not names & {"pose", "truth", "yaw", "velocity", "heading", "wheel_angles"}


def test_each_role_gets_the_estimator_its_world_names():
    sim = Simulation(world(_goal_world("gps", "{rate_hz: 1.0}")))
    assert sim.agents[0].estimator.name == "gps"
    sim.close()
    default = world(_goal_world("gps", "{rate_hz: 1.0}").replace(", estimator: gps", ""))
    assert default.agents["leader"].estimator == "ekf_encoders_gps"
    sim = Simulation(default)
    assert sim.agents[0].estimator.name == "ekf_encoders_gps"
    sim.close()
    with pytest.raises(WorldError, match="did you mean 'ekf_encoders_gps'"):
        world(_goal_world("ekf_encoder_gps", "{rate_hz: 1.0}"))
    with pytest.raises(WorldError, match="agents.leader.estimator: 'kf_accel_gps' reads the acc"):
        world(_goal_world("kf_accel_gps", "null").replace("ring: null", "accelerometer: null"))


def _drive_from_wrong_start(estimator: str, gps: str) -> np.ndarray:
    """Tell the leader it starts 10 cm east of where it stands; return where it really stops."""
    spec = world(_goal_world(estimator, gps))
    sim = Simulation(spec)
    agent = sim.agents[0]
    told = Pose2D(agent.context.start_pose.x + 0.1, agent.context.start_pose.y, 0.0)
    context = dataclasses.replace(agent.context, start_pose=told)
    sim.agents[0] = stacks()["go_to_goal"].build(context, spec.agents["leader"].params)
    result = sim.run()
    sim.close()
    assert result.stop_reason == "duration"  # the true pose never reaches the goal
    return result.trajectory.pose[-1, 0, :2]


def test_a_wrong_start_pose_is_never_corrected_from_truth_without_gps():
    final = _drive_from_wrong_start("odometry", "null")
    # It believes it reached the goal (0.3, 0): it truly stops 10 cm short of it.
    assert final == pytest.approx([0.2, 0.0], abs=0.015)


def test_ekf_gps_outage_error_grows_smoothly_and_recovers():
    spec = localization.without_faults(load_world("worlds/localization.yaml"))
    solo = spec.sensors["solo"]
    gps = dataclasses.replace(solo.gps, outages=((10.0, 20.0),))
    # A 5 % slip of the left encoder during the outage makes dead reckoning drift well past the
    # GPS noise (without it, drift over 10 s is below the noise and "drifts" is a coin toss).
    slip = (EncoderSlipSpec("left", 1.05, 10.0, 20.0),)
    encoders = dataclasses.replace(solo.encoders, slip=slip)
    spec = dataclasses.replace(
        spec,
        sim=dataclasses.replace(spec.sim, duration_s=26.0),
        sensors={"solo": dataclasses.replace(solo, gps=gps, encoders=encoders)},
    )
    sim = Simulation(spec)
    traj = sim.run().trajectory
    sim.close()
    error = np.hypot(*(traj.estimate[:, 0, :2] - traj.pose[:, 0, :2]).T)
    t = traj.t

    def level(start: float, end: float) -> float:
        return float(error[(t >= start - 1e-9) & (t < end - 1e-9)].mean())

    pre = level(5.0, 10.0)
    outage = (t >= 10.0) & (t < 20.0)
    assert np.abs(np.diff(error[outage])).max() < 0.01  # no jump: < 1 cm per 50 ms tick
    assert error[outage].max() < 0.5  # drifts, does not blow up
    assert error[outage].max() > 5.0 * pre  # dead reckoning alone does drift
    assert level(22.0, 23.0) < 0.2 * error[outage].max()  # GPS pulls it back within 3 s


def test_study_is_deterministic_per_seed():
    spec = load_world("worlds/localization.yaml")
    spec = dataclasses.replace(spec, sim=dataclasses.replace(spec.sim, duration_s=6.0))
    first, again = localization.record(spec), localization.record(spec)
    other = localization.record(dataclasses.replace(spec, seed=spec.seed + 1))
    assert np.array_equal(first.truth, again.truth)
    a, b, c = (localization.compare(log) for log in (first, again, other))
    for name in ESTIMATORS:
        assert np.array_equal(a[name], b[name])
    assert not np.array_equal(a["gps"], c["gps"])  # another seed, other GPS noise


def test_ekf_is_best_and_accelerometer_worst_on_the_localization_world():
    log = localization.record(load_world("worlds/localization.yaml"))
    summary = localization.summarize(localization.compare(log))
    means = {name: s["mean"] for name, s in summary.items()}
    assert min(means, key=means.get) == "ekf_encoders_gps"
    assert max(means, key=means.get) == "accelerometer"
    assert len(log.observations) == len(log.t) == 1200
