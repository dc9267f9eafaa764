"""The batched path: the same trajectories as robot-by-robot, and its vectorised parts
against the scalar originals (no pybullet: kinematic engine)."""

from __future__ import annotations

import numpy as np
import pytest

from lfbullet.control.wheels import twist_to_wheels, twists_to_wheels
from lfbullet.core.robot_model import EPUCK
from lfbullet.core.types import EncoderReading, GpsFix, Observation, Pose2D, RangeScan, Twist
from lfbullet.estimation import make_estimator
from lfbullet.estimation.batch import BatchEkf, BatchOdometry
from lfbullet.estimation.kalman import EkfEncoderGpsParams
from lfbullet.estimation.odometry import OdometryParams
from lfbullet.planning.potential import (
    PotentialParams,
    attraction,
    attraction_rows,
    repulsion,
    repulsion_rows,
    with_vortex,
)
from lfbullet.simulation import batch_groups as batches
from lfbullet.simulation.loop import Simulation
from tests.helpers import world


def _swarm(estimator: str) -> str:
    robots = "\n".join(
        f"  - {{name: r{k}, role: swarm, pose: [{-0.8 + 0.25 * (k % 4):.2f}, "
        f"{-0.4 + 0.25 * (k // 4):.2f}, {0.3 * k:.1f}]}}"
        for k in range(12)
    )
    return f"""
name: batch
sim: {{duration_s: 8, stop: duration, engine: kinematic}}
arena: {{size: [2.4, 1.6]}}
goal: {{position: [0.9, 0.5], tolerance: 0.1}}
obstacles:
  - {{shape: box, center: [0.2, 0.0], size: [0.2, 0.5], yaw: 0.3}}
  - {{shape: cylinder, center: [-0.2, 0.4], radius: 0.08}}
robots:
{robots}
agents: {{swarm: {{stack: go_to_goal, estimator: {estimator}}}}}
sensors: {{swarm: {{ring: {{rays: 16, range_m: 0.4, rate_hz: 10}}}}}}
"""


def _run(spec, team_size: int, monkeypatch) -> tuple[Simulation, np.ndarray]:
    monkeypatch.setattr(batches, "MIN_BATCH", team_size)
    sim = Simulation(spec)
    result = sim.run()
    sim.close()
    return sim, result.trajectory


@pytest.mark.parametrize("estimator", ["odometry", "ekf_encoders_gps"])
def test_batched_team_gives_the_per_robot_trajectories(estimator, monkeypatch):
    spec = world(_swarm(estimator))
    batched_sim, batched = _run(spec, 2, monkeypatch)
    single_sim, single = _run(spec, 10**9, monkeypatch)
    assert len(batched_sim.batches) == 1 and single_sim.batches == []
    moved = np.hypot(*(batched.pose[-1, :, :2] - batched.pose[0, :, :2]).T)
    assert moved.min() > 0.1  # everybody drove
    assert np.array_equal(batched.pose, single.pose)
    assert np.array_equal(batched.wheels, single.wheels)
    assert np.array_equal(batched.estimate, single.estimate, equal_nan=True)
    assert list(batched.modes) == list(single.modes)


def _readings(rng: np.random.Generator, ticks: int):
    """Random encoder counts (forward-biased) and a GPS fix every 20th tick."""
    counts = np.cumsum(rng.integers(-3, 12, (ticks, 2)), axis=0)
    for k, (left, right) in enumerate(counts):
        fix = GpsFix(float(rng.normal(0.1, 0.02)), float(rng.normal(-0.2, 0.02)), 0.05 * k)
        yield EncoderReading(int(left), int(right), 1000), fix if k % 20 == 19 else None


def test_team_odometry_is_the_scalar_odometry_row_by_row():
    start = Pose2D(0.1, -0.2, 3.0)
    scalar = make_estimator("odometry", OdometryParams(), EPUCK, 0.05)
    scalar.reset(start)
    batch = BatchOdometry(OdometryParams(), EPUCK, np.array([[start.x, start.y, start.yaw]]))
    for enc, _ in _readings(np.random.default_rng(3), 300):
        p = scalar.update(Observation(t=0.0, dt=0.05, name="r", role="x", encoders=enc))
        row = batch.update(
            np.array([[enc.left_ticks, enc.right_ticks]]), np.array([1000]), np.full((1, 2), np.nan)
        )
        assert row[0] == pytest.approx([p.x, p.y, p.yaw], abs=1e-12)


def test_team_ekf_follows_the_filterpy_ekf():
    start = Pose2D(0.1, -0.2, 3.0)
    params = EkfEncoderGpsParams(k=1e-3)
    scalar = make_estimator("ekf_encoders_gps", params, EPUCK, 0.05)
    scalar.reset(start)
    batch = BatchEkf(params, EPUCK, np.array([[start.x, start.y, start.yaw]]))
    for enc, fix in _readings(np.random.default_rng(4), 400):
        p = scalar.update(Observation(t=0.0, dt=0.05, name="r", role="x", encoders=enc, gps=fix))
        gps = np.array([[fix.x, fix.y]]) if fix else np.full((1, 2), np.nan)
        row = batch.update(np.array([[enc.left_ticks, enc.right_ticks]]), np.array([1000]), gps)
        assert row[0] == pytest.approx([p.x, p.y, p.yaw], abs=1e-9)
    assert batch.P[0] == pytest.approx(scalar.covariance, abs=1e-12)


def test_row_helpers_match_the_scalar_helpers():
    rng = np.random.default_rng(5)
    params = PotentialParams()
    angles = np.linspace(-np.pi, np.pi, 16, endpoint=False)
    ranges = rng.uniform(0.0, 0.3, (50, 16))
    hits = rng.random((50, 16)) < 0.5
    to_goal = rng.normal(0.0, 0.5, (50, 2))
    rows = repulsion_rows(ranges, hits, angles, params)
    pulls = attraction_rows(to_goal, params)
    vortex = with_vortex(rows, pulls, 0.7)
    v, omega = rng.normal(0.0, 0.2, 50), rng.normal(0.0, 5.0, 50)
    wheels = twists_to_wheels(v, omega, EPUCK)
    for k in range(50):
        scan = RangeScan(angles, ranges[k], hits[k], 0.3)
        assert rows[k] == pytest.approx(repulsion(scan, params), rel=1e-12, abs=1e-15)
        assert pulls[k] == pytest.approx(attraction(to_goal[k], params), rel=1e-12)
        assert vortex[k] == pytest.approx(with_vortex(rows[k], pulls[k], 0.7), rel=1e-12, abs=1e-15)
        command = twist_to_wheels(Twist(v[k], omega[k]), EPUCK)
        assert wheels[k] == pytest.approx([command.left, command.right], rel=1e-12)


@pytest.mark.parametrize("estimator", ["odometry", "ekf_encoders_gps"])
def test_the_array_tick_gives_the_object_tick_to_the_bit(estimator, monkeypatch):
    """step_arrays (arrays from the sensors through the batch to the engine and recorder) is
    step (one Observation and one AgentOutput per robot) and the per-robot agents, bit for bit,
    ring log included."""
    text = _swarm(estimator) + "render: {rays: 'on'}\n"
    if estimator == "ekf_encoders_gps":
        text = text.replace("rate_hz: 10}", "rate_hz: 10}, gps: {rate_hz: 5, noise_std: 0.02}")
    spec = world(text)
    runs = []
    for team, arrays in ((2, True), (2, False), (10**9, False)):
        monkeypatch.setattr(batches, "MIN_BATCH", team)
        with Simulation(spec) as sim:
            assert sim.arrays == (team == 2)
            sim.arrays = arrays
            runs.append(sim.run().trajectory)
    first = runs[0]
    assert first.ring is not None and not np.isnan(first.ring).all()
    for other in runs[1:]:
        assert np.array_equal(first.pose, other.pose)
        assert np.array_equal(first.wheels, other.wheels)
        assert np.array_equal(first.estimate, other.estimate, equal_nan=True)
        assert np.array_equal(first.ring, other.ring, equal_nan=True)
        assert list(first.modes) == list(other.modes)


def test_worlds_with_faults_or_unbatched_robots_tick_robot_by_robot():
    faulted = world(_swarm("odometry") + "faults: [{kind: motor_failure, robot: r3, start_s: 1}]\n")
    with Simulation(faulted) as sim:
        assert not sim.arrays
    with Simulation(world(_swarm("odometry"))) as sim:
        assert sim.arrays
