"""On-board localization (Cosson et al. 2021 §II): five estimators behind one interface.

``make_estimator(name, params, geometry, control_dt)`` builds one of :data:`ESTIMATORS`; every
estimator is ``reset(start_pose)`` then ``update(obs) -> Pose2D`` once per control tick.
"""

from lfbullet.estimation.base import Estimator, WheelModel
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
from lfbullet.estimation.registry import (
    DEFAULT_ESTIMATOR,
    ESTIMATORS,
    PAPER_PRESETS,
    make_estimator,
)

__all__ = [
    "DEFAULT_ESTIMATOR",
    "ESTIMATORS",
    "PAPER_PRESETS",
    "AccelOdometryParams",
    "AccelerometerOdometry",
    "EkfEncoderGps",
    "EkfEncoderGpsParams",
    "Estimator",
    "GpsOnly",
    "GpsParams",
    "KfAccelGps",
    "KfAccelGpsParams",
    "OdometryParams",
    "WheelModel",
    "WheelOdometry",
    "make_estimator",
]
