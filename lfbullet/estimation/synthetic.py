"""Exact unicycle trajectories and the on-board readings they produce, without a simulator.

For testing and tuning the estimators against closed forms: the robot follows piecewise-constant
(v, ω) commands, one per control tick, integrated exactly (straight segments and circular arcs).
Readings follow the sensor conventions of :mod:`lfbullet.core.types`; the sensor faults (slip,
outages, bias, noise) are applied here, to the readings, never inside an estimator.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lfbullet.core.robot_model import EPUCK, DiffDriveGeometry
from lfbullet.core.types import AccelReading, EncoderReading, GpsFix, Observation, Pose2D
from lfbullet.estimation.base import Estimator


@dataclass(frozen=True)
class SyntheticSensors:
    """Sensor model of a synthetic run.

    ``slip`` scales each wheel's ticks (left, right): 1.01 reads 1 % more rotation than the wheel
    made on the ground. GPS fixes come every ``gps_period_s`` from t = 0, except inside the
    ``gps_outages`` windows [start, end). The accelerometer reads the mean acceleration over the
    tick just ended (forward Δv/dt, lateral v·ω) plus ``accel_bias`` and white noise.
    """

    ticks_per_rev: int = 1_000_000
    slip: tuple[float, float] = (1.0, 1.0)
    gps_period_s: float = 1.0
    gps_std_m: float = 0.0
    gps_outages: tuple[tuple[float, float], ...] = ()
    accel_bias: tuple[float, float] = (0.0, 0.0)
    accel_std: float = 0.0


@dataclass(frozen=True)
class SyntheticRun:
    """``truth[k]`` is the true (x, y, yaw) at ``t[k]``, when ``observations[k]`` is read."""

    t: np.ndarray
    truth: np.ndarray
    observations: tuple[Observation, ...]


def unicycle_poses(v: np.ndarray, omega: np.ndarray, dt: float, start: Pose2D) -> np.ndarray:
    """Exact poses (n+1, 3) under commands v[i], omega[i] held over tick i; yaw unwrapped."""
    v = np.asarray(v, dtype=float)
    omega = np.asarray(omega, dtype=float)
    yaw = start.yaw + np.concatenate(([0.0], np.cumsum(omega * dt)))
    y0, y1 = yaw[:-1], yaw[1:]
    turning = np.abs(omega) > 1e-12
    safe = np.where(turning, omega, 1.0)
    dx = np.where(turning, v / safe * (np.sin(y1) - np.sin(y0)), v * dt * np.cos(y0))
    dy = np.where(turning, -v / safe * (np.cos(y1) - np.cos(y0)), v * dt * np.sin(y0))
    x = start.x + np.concatenate(([0.0], np.cumsum(dx)))
    y = start.y + np.concatenate(([0.0], np.cumsum(dy)))
    return np.column_stack((x, y, yaw))


def synthesize(
    v: np.ndarray,
    omega: np.ndarray,
    dt: float,
    start: Pose2D,
    sensors: SyntheticSensors = SyntheticSensors(),
    geometry: DiffDriveGeometry = EPUCK,
    rng: np.random.Generator | None = None,
) -> SyntheticRun:
    """Truth and one Observation per tick (n+1 of them, the first at t = 0 before any motion).

    ``geometry`` is the robot's true geometry (wheel angles come from it); ``rng`` is needed
    only when the sensors have noise.
    """
    v = np.asarray(v, dtype=float)
    omega = np.asarray(omega, dtype=float)
    n = v.size
    t = dt * np.arange(n + 1)
    truth = unicycle_poses(v, omega, dt, start)
    if rng is None and (sensors.gps_std_m > 0.0 or sensors.accel_std > 0.0):
        raise ValueError("noisy synthetic sensors need an rng")

    half_axle = 0.5 * geometry.axle_m
    wheel_rate = np.column_stack((v - half_axle * omega, v + half_axle * omega))
    angles = np.vstack(([0.0, 0.0], np.cumsum(wheel_rate * dt, axis=0))) / geometry.wheel_radius_m
    ticks = np.floor(angles * np.asarray(sensors.slip) * sensors.ticks_per_rev / (2.0 * math.pi))
    ticks = ticks.astype(np.int64)

    # Reading k follows tick k - 1, driven at v[k - 1]; the robot starts at rest.
    forward = np.concatenate(([0.0], np.diff(v, prepend=0.0) / dt))
    lateral = np.concatenate(([0.0], v * omega))
    accel = np.column_stack((forward, lateral)) + np.asarray(sensors.accel_bias)
    gps = truth[:, 0:2].copy()
    if rng is not None:
        accel = accel + sensors.accel_std * rng.standard_normal((n + 1, 2))
        gps = gps + sensors.gps_std_m * rng.standard_normal((n + 1, 2))
    period = max(1, round(sensors.gps_period_s / dt))
    has_fix = np.arange(n + 1) % period == 0
    for begin, end in sensors.gps_outages:
        has_fix &= ~((t >= begin) & (t < end))

    observations = tuple(
        Observation(
            t=float(t[k]),
            dt=dt,
            name="synthetic",
            role="solo",
            encoders=EncoderReading(
                left_ticks=int(ticks[k, 0]),
                right_ticks=int(ticks[k, 1]),
                ticks_per_rev=sensors.ticks_per_rev,
            ),
            accel=AccelReading(forward=float(accel[k, 0]), lateral=float(accel[k, 1])),
            gps=GpsFix(float(gps[k, 0]), float(gps[k, 1]), float(t[k])) if has_fix[k] else None,
        )
        for k in range(n + 1)
    )
    return SyntheticRun(t=t, truth=truth, observations=observations)


def run_estimator(estimator: Estimator, run: SyntheticRun, start: Pose2D) -> np.ndarray:
    """Reset ``estimator`` at ``start``, feed it the run; its estimates (n+1, 3) per tick."""
    estimator.reset(start)
    poses = [estimator.update(obs) for obs in run.observations]
    return np.array([(p.x, p.y, p.yaw) for p in poses])


def position_error(estimates: np.ndarray, run: SyntheticRun) -> np.ndarray:
    """Euclidean position error (m) per tick."""
    return np.hypot(*(estimates[:, 0:2] - run.truth[:, 0:2]).T)
