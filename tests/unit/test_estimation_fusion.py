"""GPS fusion under noise, slip and outages; bias calibration; determinism."""

from __future__ import annotations

import numpy as np
import pytest

from lfbullet.core.types import Pose2D
from lfbullet.estimation import ESTIMATORS, make_estimator
from lfbullet.estimation.synthetic import (
    SyntheticSensors,
    position_error,
    run_estimator,
    synthesize,
)

DT = 0.05
START = Pose2D(-0.5, 0.4, 0.0)
NOISY = SyntheticSensors(
    ticks_per_rev=1000, slip=(1.0, 1.01), gps_std_m=0.01, accel_std=0.01, accel_bias=(0.05, -0.02)
)
OUTAGE = (30.0, 40.0)


def route(duration_s: float = 60.0) -> tuple[np.ndarray, np.ndarray]:
    """1 s at rest, then 8 s straight and a 90° left turn over 3 s, repeated."""
    t = DT * np.arange(round(duration_s / DT))
    moving = t >= 1.0
    v = np.where(moving, 0.1, 0.0)
    omega = np.where(moving & ((t - 1.0) % 11.0 >= 8.0), np.pi / 6.0, 0.0)
    return v, omega


def errors(name: str, sensors: SyntheticSensors, seed: int) -> tuple[np.ndarray, np.ndarray]:
    run = synthesize(*route(), DT, START, sensors, rng=np.random.default_rng(seed))
    est = run_estimator(make_estimator(name, control_dt=DT), run, START)
    return run.t, position_error(est, run)


@pytest.mark.parametrize("seed", [0, 1])
def test_ekf_beats_odometry_with_noisy_gps_and_slipping_encoders(seed):
    _, ekf = errors("ekf_encoders_gps", NOISY, seed)
    _, odo = errors("odometry", NOISY, seed)
    # 1 % slip turns the odometry ~1 rad off over the route; the EKF stays at the GPS noise
    # scale plus one second of drift between fixes.
    assert odo[-1] > 0.2
    assert ekf.mean() < 0.03 and ekf.max() < 0.1
    assert ekf.mean() < 0.2 * odo.mean() and ekf[-1] < 0.2 * odo[-1]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_ekf_rides_out_a_gps_outage_and_recovers(seed):
    sensors = SyntheticSensors(**{**NOISY.__dict__, "gps_outages": (OUTAGE,)})
    t, err = errors("ekf_encoders_gps", sensors, seed)
    begin, end = OUTAGE
    before = err[(t >= begin - 10.0) & (t < begin)]
    during = err[(t >= begin) & (t < end)]
    # Smooth: dead reckoning moves the error by at most the distance driven per tick.
    assert np.abs(np.diff(during)).max() < 0.1 * DT
    assert during.max() < 0.5
    assert during.max() > before.max()  # the outage did happen
    # Back within 3 s: the error over the next GPS period stays under 1.5x the pre-outage
    # level, taken as the peak of the 1 Hz sawtooth over the 10 s before the outage.
    after = err[(t >= end + 3.0) & (t < end + 4.0)]
    assert after.max() < 1.5 * before.max()


def test_standstill_bias_converges_to_the_true_bias():
    bias, noise = 0.07, 0.01
    sensors = SyntheticSensors(accel_bias=(bias, 0.0), accel_std=noise)
    for rest_ticks in (10, 400):
        v = np.concatenate((np.zeros(rest_ticks), np.full(20, 0.1)))
        run = synthesize(v, np.zeros_like(v), DT, START, sensors, rng=np.random.default_rng(3))
        for name in ("accelerometer", "kf_accel_gps"):
            est = make_estimator(name, control_dt=DT)
            run_estimator(est, run, START)
            # rest_ticks + 1 samples (the t = 0 reading included): 4 standard errors.
            assert abs(est.bias - bias) < 4 * noise / np.sqrt(rest_ticks + 1)
            assert est.bias != 0.0


def test_bias_is_frozen_once_the_robot_moves():
    v = np.concatenate((np.zeros(20), np.full(40, 0.1), np.zeros(40)))
    run = synthesize(v, np.zeros_like(v), DT, START, SyntheticSensors(accel_bias=(0.02, 0.0)))
    est = make_estimator("accelerometer", control_dt=DT)
    run_estimator(est, run, START)
    # Were calibration to resume at the second stop, the -2 m/s² braking sample would show.
    assert est.bias == pytest.approx(0.02)


@pytest.mark.parametrize("name", sorted(ESTIMATORS))
def test_same_inputs_give_the_same_outputs(name):
    run = synthesize(*route(20.0), DT, START, NOISY, rng=np.random.default_rng(5))
    est = make_estimator(name, control_dt=DT)
    first = run_estimator(est, run, START)
    again = run_estimator(est, run, START)  # reset must clear all state
    fresh = run_estimator(make_estimator(name, control_dt=DT), run, START)
    np.testing.assert_array_equal(first, again)
    np.testing.assert_array_equal(first, fresh)
