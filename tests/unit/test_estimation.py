"""Each estimator on noise-free synthetic runs against the exact unicycle trajectory."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lfbullet.core.robot_model import EPUCK, DiffDriveGeometry
from lfbullet.core.types import Observation, Pose2D, wrap_angles
from lfbullet.estimation import (
    ESTIMATORS,
    PAPER_PRESETS,
    Estimator,
    OdometryParams,
    make_estimator,
)
from lfbullet.estimation.synthetic import (
    SyntheticSensors,
    position_error,
    run_estimator,
    synthesize,
)

DT = 0.05
START = Pose2D(0.3, -0.2, 2.0)
SPEED = 0.1
N = 600  # 30 s


def straight():
    return synthesize(np.full(N, SPEED), np.zeros(N), DT, START)


def circle():
    return synthesize(np.full(N, SPEED), np.full(N, SPEED / 0.25), DT, START)  # r = 0.25 m


# Bounds on noise-free runs (1e6 ticks/rev, 0.13 µm per tick): the arc model's chord error
# (Δs·Δθ²/24 per step), quantisation, and the one-step heading lag of position fixes.
CONTINUOUS = ("odometry", "accelerometer", "kf_accel_gps", "ekf_encoders_gps")


@pytest.mark.parametrize("name", CONTINUOUS)
@pytest.mark.parametrize(("make_run", "bound_m"), [(straight, 1e-5), (circle, 1e-4)])
def test_estimator_follows_the_closed_form(name, make_run, bound_m):
    run = make_run()
    est = run_estimator(make_estimator(name, control_dt=DT), run, START)
    assert position_error(est, run).max() < bound_m
    yaw_error = wrap_angles(est[:, 2] - run.truth[:, 2])
    assert np.abs(yaw_error).max() < 1e-4


@pytest.mark.parametrize("make_run", [straight, circle])
def test_gps_only_holds_each_fix_until_the_next(make_run):
    run = make_run()
    est = run_estimator(make_estimator("gps", control_dt=DT), run, START)
    err = position_error(est, run)
    fix = np.array([obs.gps is not None for obs in run.observations])
    assert fix.sum() == N * DT + 1
    assert err[fix].max() < 1e-12
    since_fix = run.t - run.t[np.maximum.accumulate(np.where(fix, np.arange(N + 1), 0))]
    assert np.all(err <= SPEED * since_fix + 1e-12)
    assert err.max() > 0.9 * SPEED * (1.0 - DT)  # really held, not interpolated


def test_gps_only_reports_the_start_pose_before_the_first_fix():
    run = synthesize(
        np.full(100, SPEED), np.zeros(100), DT, START, SyntheticSensors(gps_outages=((0.0, 2.5),))
    )
    est = run_estimator(make_estimator("gps", control_dt=DT), run, START)
    before = run.t < 3.0
    np.testing.assert_allclose(est[before, 0:2], [[START.x, START.y]] * int(before.sum()))
    assert position_error(est, run)[60] < 1e-12


def test_kf_without_fixes_is_exactly_the_accelerometer_odometry():
    sensors = SyntheticSensors(gps_outages=((0.0, 1e9),), accel_bias=(0.03, 0.0))
    v = np.concatenate((np.zeros(20), np.linspace(0.0, SPEED, 40), np.full(200, SPEED)))
    omega = np.concatenate((np.zeros(60), np.full(200, -0.4)))
    run = synthesize(v, omega, DT, START, sensors)
    kf = run_estimator(make_estimator("kf_accel_gps", control_dt=DT), run, START)
    odo = run_estimator(make_estimator("accelerometer", control_dt=DT), run, START)
    np.testing.assert_allclose(kf, odo, atol=1e-12)


def test_model_geometry_defaults_to_the_robots_own():
    robot = DiffDriveGeometry(wheel_radius_m=0.02, axle_m=0.06)
    run = synthesize(np.full(N, SPEED), np.full(N, 0.4), DT, START, geometry=robot)
    own = run_estimator(make_estimator("odometry", geometry=robot, control_dt=DT), run, START)
    assert position_error(own, run).max() < 1e-4
    # The paper's tuned b, R on a robot that is not built that way: a systematic drift.
    paper = make_estimator("odometry", PAPER_PRESETS["odometry"], robot, DT)
    assert position_error(run_estimator(paper, run, START), run).max() > 0.05


def test_coarse_encoders_stay_within_quantisation():
    # 1000 ticks/rev: one tick is 0.13 mm of wheel travel.
    run = synthesize(
        np.full(N, SPEED), np.zeros(N), DT, START, SyntheticSensors(ticks_per_rev=1000)
    )
    est = run_estimator(make_estimator("odometry", control_dt=DT), run, START)
    tick_m = 2 * math.pi * EPUCK.wheel_radius_m / 1000
    assert position_error(est, run).max() < 2 * tick_m


def test_registry_names_and_defaults():
    assert set(ESTIMATORS) == {
        "odometry",
        "accelerometer",
        "gps",
        "kf_accel_gps",
        "ekf_encoders_gps",
    }
    for name, cls in ESTIMATORS.items():
        est = make_estimator(name)
        assert isinstance(est, cls) and isinstance(est, Estimator)
        assert est.params == cls.Params()
        assert isinstance(PAPER_PRESETS[name], cls.Params)
        assert PAPER_PRESETS[name].resolve(EPUCK) == (0.02, 0.05)
    with pytest.raises(ValueError, match="unknown estimator"):
        make_estimator("sonar")
    with pytest.raises(TypeError):
        make_estimator("gps", OdometryParams())


@pytest.mark.parametrize("name", ["accelerometer", "kf_accel_gps"])
def test_accelerometer_estimators_need_an_accelerometer(name):
    obs = straight().observations[0]
    no_accel = Observation(t=obs.t, dt=obs.dt, name="r1", role="solo", encoders=obs.encoders)
    est = make_estimator(name, control_dt=DT)
    est.reset(START)
    with pytest.raises(ValueError, match="accelerometer"):
        est.update(no_accel)
