"""GPS-fused estimators of Cosson et al. 2021 §II-B, on filterpy: accelerometer KF and encoder EKF.

Both predict every control tick and correct x, y whenever the observation carries a GPS fix.
Heading is never measured from GPS (two fixes a second apart make a poor heading, the paper
notes); the EKF's heading moves at a fix only through its position–heading covariance, as in the
paper's kalman.c, where the heading "measurement" is the filter's own heading.

Noise names follow the paper (R_t actuator, Q GPS); in filterpy they are ``Q`` and ``R``.

filterpy is imported when a filter is built, not with this module: it imports scipy.stats, about
a second of CPU that every script and run paid at start whether it used these filters or not.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from typing import Any

import numpy as np

from lfbullet.core.robot_model import DiffDriveGeometry
from lfbullet.core.types import GpsFix, Observation, Pose2D, wrap_angle
from lfbullet.estimation.base import (
    AccelDeadReckoning,
    WheelArcs,
    WheelModel,
    param,
    require_accel,
)
from lfbullet.estimation.models import accel_kf_matrices, actuator_noise, arc_jacobians, arc_step

# GPS observes x and y of either state vector.
_H_POSE = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
_H_POS_VEL = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]])


@dataclass(frozen=True)
class KfAccelGpsParams(WheelModel):
    """Accelerometer + GPS KF (state x, y, vx, vy).

    ``k1``/``k2`` are the actuator-noise rates of position and velocity (R = diag(k1, k1, k2, k2),
    applied as R·dt per step); the paper tuned k1 = k2 = 0.05. ``gps_std_m`` sets the GPS noise
    Q = σ²·I: default 0.01 m, our GPS sensor's default noise, so the filter weighs fixes by the
    noise they really have (the paper's Q = 0.001 is σ ≈ 0.032 m, tuned against Webots' noise-free
    GPS; see PAPER_PRESETS). ``initial_var`` is Σ0 = initial_var·I (the paper's 0.001).
    """

    k1: float = param(
        0.05, "actuator-noise rate of x, y (R = diag(k1, k1, k2, k2)·dt)", "m^2/s", ge=0.0
    )
    k2: float = param(0.05, "actuator-noise rate of vx, vy", "m^2/s^3", ge=0.0)
    gps_std_m: float = param(0.01, "GPS noise the filter assumes (Q = σ²·I)", "m", gt=0.0)
    initial_var: float = param(0.001, "initial covariance Σ0 = initial_var·I", ge=0.0)


@dataclass(frozen=True)
class EkfEncoderGpsParams(WheelModel):
    """Wheel encoders + GPS EKF (state x, y, θ).

    ``k`` scales the actuator noise R_t = diag(k|Δs_r|, k|Δs_l|). The paper tuned k = 0.05 for
    Webots, whose odometry drifts; pybullet's wheels barely slip, and with k = 0.05 GPS noise
    drags the heading by tens of degrees through the x–θ coupling, so the default is 1e-4 (the
    grid search of ``scripts/study_localization.py`` puts the optimum at 1e-5..1e-4; the paper's
    value stays available in PAPER_PRESETS). ``gps_std_m``
    sets Q = σ²·I for x, y (default 0.01 m, as for :class:`KfAccelGpsParams`); ``initial_var``
    is Σ0 (the paper's diag(1, 1, 0.01)).
    """

    k: float = param(1e-4, "actuator noise R_t = diag(k|Δs_r|, k|Δs_l|)", "m", ge=0.0)
    gps_std_m: float = param(0.01, "GPS noise the filter assumes (Q = σ²·I)", "m", gt=0.0)
    initial_var: tuple[float, float, float] = param(
        (1.0, 1.0, 0.01), "initial covariance Σ0 = diag(x, y, θ)", "m^2, m^2, rad^2", ge=0.0
    )


def _gps_z(fix: GpsFix) -> np.ndarray:
    return np.array([[fix.x], [fix.y]])


def _gps_noise(std_m: float) -> np.ndarray:
    if std_m <= 0.0:
        raise ValueError(f"gps_std_m must be positive, got {std_m}")
    return (std_m * std_m) * np.eye(2)


class KfAccelGps(AccelDeadReckoning):
    """Kalman filter fusing bias-corrected forward acceleration with 1 Hz GPS.

    Prediction is the accelerometer odometry written as a linear model (see
    :func:`~lfbullet.estimation.models.accel_kf_matrices`); without fixes its mean equals
    :class:`~lfbullet.estimation.odometry.AccelerometerOdometry` exactly.
    """

    Params = KfAccelGpsParams

    def __init__(self, params: KfAccelGpsParams, geometry: DiffDriveGeometry, control_dt: float):
        super().__init__(params, geometry, control_dt)
        self._process = np.diag([params.k1, params.k1, params.k2, params.k2]) * control_dt
        from filterpy.kalman import KalmanFilter

        self._kf = KalmanFilter(dim_x=4, dim_z=2)
        self._kf.H = _H_POS_VEL
        self._kf.R = _gps_noise(params.gps_std_m)

    @property
    def covariance(self) -> np.ndarray:
        return self._kf.P.copy()

    def reset(self, start_pose: Pose2D) -> None:
        self._reset_heading_and_bias(start_pose)
        self._kf.x = np.array([[start_pose.x], [start_pose.y], [0.0], [0.0]])
        self._kf.P = self.params.initial_var * np.eye(4)

    def update(self, obs: Observation) -> Pose2D:
        accel = require_accel(obs)
        yaw_before = self._heading.yaw
        ds_r, ds_l = self._heading.step(obs.encoders)
        if not self._bias.observe(accel, ds_r, ds_l):
            yaw = self._heading.yaw
            a_fwd = accel.forward - self._bias.bias
            f, b = accel_kf_matrices(self.dt, yaw - yaw_before)
            u = np.array([[a_fwd * math.cos(yaw)], [a_fwd * math.sin(yaw)]])
            self._kf.predict(u=u, B=b, F=f, Q=self._process)
        if obs.gps is not None:
            self._kf.update(_gps_z(obs.gps))
        x = self._kf.x
        return Pose2D(float(x[0, 0]), float(x[1, 0]), wrap_angle(self._heading.yaw))


@cache
def _arc_ekf_class() -> type:
    """filterpy's EKF with the arc-increment model as its state propagation (the class is made
    on first use so that filterpy is imported only then; ``_ArcEKF`` of this module, so pickle
    finds it by name)."""
    from filterpy.kalman import ExtendedKalmanFilter

    class _ArcEKF(ExtendedKalmanFilter):
        x: np.ndarray  # the state (3, 1), set by filterpy's constructor

        def __init__(self, axle_m: float) -> None:
            super().__init__(dim_x=3, dim_z=2)
            self.axle_m = axle_m

        def predict_x(self, u: tuple[float, float] = (0.0, 0.0)) -> None:
            x, y, yaw = arc_step(
                (self.x[0, 0], self.x[1, 0], self.x[2, 0]), u[0], u[1], self.axle_m
            )
            self.x = np.array([[x], [y], [wrap_angle(yaw)]])

    _ArcEKF.__qualname__ = "_ArcEKF"
    globals()["_ArcEKF"] = _ArcEKF
    return _ArcEKF


def __getattr__(name: str) -> Any:  # PEP 562: ``_ArcEKF`` on demand (unpickling an EKF)
    if name == "_ArcEKF":
        return _arc_ekf_class()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _h_jacobian(_x: np.ndarray) -> np.ndarray:
    return _H_POSE


def _h_pose(x: np.ndarray) -> np.ndarray:
    return x[0:2]


class EkfEncoderGps:
    """EKF on the arc-increment model, R_t from the wheel increments, GPS correcting x and y.

    Σ⁻ = F_x Σ F_xᵀ + F_u R_t F_uᵀ every tick; a fix z = (x, y) updates with Q = σ²·I.
    """

    Params = EkfEncoderGpsParams
    requires: tuple[str, ...] = ()  # sensors read besides the encoders

    def __init__(self, params: EkfEncoderGpsParams, geometry: DiffDriveGeometry, control_dt: float):
        self.params = params
        radius, axle = params.resolve(geometry)
        self._arcs = WheelArcs(radius)
        self._gps_noise = _gps_noise(params.gps_std_m)
        self._ekf = _arc_ekf_class()(axle)

    @property
    def covariance(self) -> np.ndarray:
        return self._ekf.P.copy()

    def reset(self, start_pose: Pose2D) -> None:
        self._arcs.reset()
        self._ekf.x = np.array([[start_pose.x], [start_pose.y], [start_pose.yaw]])
        self._ekf.P = np.diag(self.params.initial_var)

    def update(self, obs: Observation) -> Pose2D:
        ekf = self._ekf
        ds_r, ds_l = self._arcs.step(obs.encoders)
        f_x, f_u = arc_jacobians(ekf.x[2, 0], ds_r, ds_l, ekf.axle_m)
        ekf.F = f_x
        ekf.Q = f_u @ actuator_noise(ds_r, ds_l, self.params.k) @ f_u.T
        ekf.predict(u=(ds_r, ds_l))
        if obs.gps is not None:
            ekf.update(_gps_z(obs.gps), _h_jacobian, _h_pose, R=self._gps_noise)
        x = ekf.x
        return Pose2D(float(x[0, 0]), float(x[1, 0]), wrap_angle(float(x[2, 0])))
