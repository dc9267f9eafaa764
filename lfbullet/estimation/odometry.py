"""Single-sensor estimators (Cosson et al. 2021 §II): wheel and accelerometer odometry, GPS only."""

from __future__ import annotations

import math
from dataclasses import dataclass

from lfbullet.core.robot_model import DiffDriveGeometry
from lfbullet.core.types import Observation, Pose2D, wrap_angle
from lfbullet.estimation.base import (
    AccelDeadReckoning,
    EncoderPose,
    WheelModel,
    require_accel,
)


@dataclass(frozen=True)
class OdometryParams(WheelModel):
    """Wheel-encoder odometry: only the assumed wheel geometry."""


@dataclass(frozen=True)
class AccelOdometryParams(WheelModel):
    """Accelerometer odometry: the wheel geometry gives the encoder heading it projects onto."""


@dataclass(frozen=True)
class GpsParams(WheelModel):
    """GPS only: the wheel geometry gives the encoder heading reported beside the fix."""


class WheelOdometry:
    """Pose from the wheel encoders alone (arc-increment model); drifts without bound."""

    Params = OdometryParams
    requires: tuple[str, ...] = ()  # sensors read besides the encoders

    def __init__(self, params: OdometryParams, geometry: DiffDriveGeometry, control_dt: float):
        self.params = params
        self._pose = EncoderPose(*params.resolve(geometry))

    def reset(self, start_pose: Pose2D) -> None:
        self._pose.reset(start_pose)

    def update(self, obs: Observation) -> Pose2D:
        self._pose.step(obs.encoders)
        return self._pose.pose()


class AccelerometerOdometry(AccelDeadReckoning):
    """Forward acceleration integrated twice along the encoder heading (paper: odo_compute_acc).

    speed += (a_fwd − bias)·dt, then the position advances speed·dt along the mid-step encoder
    heading. The bias is the mean reading while the robot rests at the start (see
    :class:`~lfbullet.estimation.base.StandstillBias`); nothing is integrated until it moves.
    """

    Params = AccelOdometryParams

    def __init__(self, params: AccelOdometryParams, geometry: DiffDriveGeometry, control_dt: float):
        super().__init__(params, geometry, control_dt)
        self.x = self.y = self.speed = 0.0

    def reset(self, start_pose: Pose2D) -> None:
        self._reset_heading_and_bias(start_pose)
        self.x, self.y, self.speed = start_pose.x, start_pose.y, 0.0

    def update(self, obs: Observation) -> Pose2D:
        accel = require_accel(obs)
        yaw_before = self._heading.yaw
        ds_r, ds_l = self._heading.step(obs.encoders)
        if not self._bias.observe(accel, ds_r, ds_l):
            self.speed += (accel.forward - self._bias.bias) * self.dt
            phi = 0.5 * (yaw_before + self._heading.yaw)
            self.x += self.speed * self.dt * math.cos(phi)
            self.y += self.speed * self.dt * math.sin(phi)
        return Pose2D(self.x, self.y, wrap_angle(self._heading.yaw))


class GpsOnly:
    """The last GPS fix, held between fixes; the start pose before the first fix.

    GPS gives no heading (two fixes a second apart make a poor one, the paper notes), so the yaw
    reported with the fix is the wheel-encoder heading.
    """

    Params = GpsParams
    requires: tuple[str, ...] = ()  # sensors read besides the encoders

    def __init__(self, params: GpsParams, geometry: DiffDriveGeometry, control_dt: float):
        self.params = params
        self._heading = EncoderPose(*params.resolve(geometry))
        self.x = self.y = 0.0

    def reset(self, start_pose: Pose2D) -> None:
        self._heading.reset(start_pose)
        self.x, self.y = start_pose.x, start_pose.y

    def update(self, obs: Observation) -> Pose2D:
        self._heading.step(obs.encoders)
        if obs.gps is not None:
            self.x, self.y = obs.gps.x, obs.gps.y
        return Pose2D(self.x, self.y, wrap_angle(self._heading.yaw))
