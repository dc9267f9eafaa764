"""The estimator names a world may give a role, their params, and the paper's tuned presets."""

from __future__ import annotations

import math
from typing import Any

from lfbullet.core.robot_model import EPUCK, DiffDriveGeometry
from lfbullet.estimation.base import Estimator
from lfbullet.estimation.kalman import (
    EkfEncoderGps,
    EkfEncoderGpsParams,
    KfAccelGps,
    KfAccelGpsParams,
)
from lfbullet.estimation.odometry import (
    AccelerometerOdometry,
    AccelOdometryParams,
    GpsOnly,
    GpsParams,
    OdometryParams,
    WheelOdometry,
)

# Name -> estimator class; each class names its frozen params dataclass as ``Params`` and the
# optional sensors it reads (SensorSuiteSpec field names) as ``requires``.
ESTIMATORS: dict[str, type] = {
    "odometry": WheelOdometry,
    "accelerometer": AccelerometerOdometry,
    "gps": GpsOnly,
    "kf_accel_gps": KfAccelGps,
    "ekf_encoders_gps": EkfEncoderGps,
}

DEFAULT_ESTIMATOR = "ekf_encoders_gps"

# The paper's tuned model (Cosson et al. 2021 §II-B3): b = 0.05 m, R = 0.02 m, k = k1 = k2 = 0.05,
# and its
# GPS noise Q = 0.001 m² (σ ≈ 0.032 m). Our defaults use the robot's own b, R and our GPS's σ.
_PAPER_WHEELS: dict[str, Any] = {"wheel_radius_m": 0.02, "axle_m": 0.05}
_PAPER_GPS_STD_M = math.sqrt(0.001)
PAPER_PRESETS: dict[str, Any] = {
    "odometry": OdometryParams(**_PAPER_WHEELS),
    "accelerometer": AccelOdometryParams(**_PAPER_WHEELS),
    "gps": GpsParams(**_PAPER_WHEELS),
    "kf_accel_gps": KfAccelGpsParams(**_PAPER_WHEELS, k1=0.05, k2=0.05, gps_std_m=_PAPER_GPS_STD_M),
    "ekf_encoders_gps": EkfEncoderGpsParams(**_PAPER_WHEELS, k=0.05, gps_std_m=_PAPER_GPS_STD_M),
}


def make_estimator(
    name: str,
    params: Any = None,
    geometry: DiffDriveGeometry = EPUCK,
    control_dt: float = 0.05,
) -> Estimator:
    """Build the estimator ``name``; ``params`` None means its defaults.

    Call :meth:`Estimator.reset` with the start pose before the first update.
    """
    try:
        cls = ESTIMATORS[name]
    except KeyError:
        raise ValueError(
            f"unknown estimator {name!r}; known: {', '.join(sorted(ESTIMATORS))}"
        ) from None
    if params is None:
        params = cls.Params()
    elif not isinstance(params, cls.Params):
        raise TypeError(f"estimator {name!r} takes {cls.Params.__name__}, got {type(params)}")
    if control_dt <= 0.0:
        raise ValueError(f"control_dt must be positive, got {control_dt}")
    return cls(params, geometry, control_dt)
