"""The estimator interface and the building blocks the five estimators share.

An estimator turns one robot's on-board data (:class:`~lfbullet.core.types.Observation`) into a pose
belief, once per control tick. It never sees ground truth, and it applies no faults: GPS outages,
encoder slip and accelerometer bias drift are done to the readings by the sensor layer, so an
estimator meets them exactly as firmware would.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

from lfbullet.core.robot_model import DiffDriveGeometry
from lfbullet.core.schema import spec_field
from lfbullet.core.types import AccelReading, EncoderReading, Observation, Pose2D, wrap_angle
from lfbullet.estimation.models import arc_step, ticks_to_arc


def param(default: Any, doc: str, unit: str = "", **bounds: float) -> Any:
    """A params field documented (and bounded: ``gt``, ``ge``, ``le``) the way world-file fields
    are (docs/world_format.md)."""
    return spec_field(default, doc=doc, unit=unit, **bounds)


@runtime_checkable
class Estimator(Protocol):
    """Pose source of one robot: reset at the start pose, then one update per control tick.

    The two Kalman filters also expose ``covariance`` (their current Σ, a copy).
    """

    def reset(self, start_pose: Pose2D) -> None:
        """Forget everything and start from the pose the robot was placed at."""

    def update(self, obs: Observation) -> Pose2D:
        """Fold in this tick's readings and return the pose estimate (yaw wrapped)."""


@dataclass(frozen=True)
class WheelModel:
    """Wheel radius R and axle b the estimator assumes; None means the robot's own geometry.

    The paper tuned b and R away from the true e-puck values (b = 0.05, R = 0.02); the study's
    grid search over (b, R, k) sets them here.
    """

    wheel_radius_m: float | None = param(
        None, "wheel radius R assumed (null: the robot's own)", "m", gt=0.0
    )
    axle_m: float | None = param(None, "axle length b assumed (null: the robot's own)", "m", gt=0.0)

    def resolve(self, geometry: DiffDriveGeometry) -> tuple[float, float]:
        """(R, b) in metres: the explicit values, else the robot's own."""
        radius = geometry.wheel_radius_m if self.wheel_radius_m is None else self.wheel_radius_m
        axle = geometry.axle_m if self.axle_m is None else self.axle_m
        if radius <= 0.0 or axle <= 0.0:
            raise ValueError(f"wheel radius and axle must be positive, got R={radius}, b={axle}")
        return radius, axle


class WheelArcs:
    """Turns cumulative encoder ticks into per-tick wheel arc increments (Δs_r, Δs_l) in metres.

    Ticks count from the start of the run, so the baseline after :meth:`reset` is zero.
    """

    def __init__(self, wheel_radius_m: float) -> None:
        self.wheel_radius_m = wheel_radius_m
        self._left = 0
        self._right = 0

    def reset(self) -> None:
        self._left = 0
        self._right = 0

    def step(self, reading: EncoderReading) -> tuple[float, float]:
        d_right = reading.right_ticks - self._right
        d_left = reading.left_ticks - self._left
        self._right = reading.right_ticks
        self._left = reading.left_ticks
        return (
            ticks_to_arc(d_right, reading.ticks_per_rev, self.wheel_radius_m),
            ticks_to_arc(d_left, reading.ticks_per_rev, self.wheel_radius_m),
        )


class EncoderPose:
    """Dead-reckoned pose from the wheel encoders alone (the arc-increment model).

    Used as the odometry estimator itself and as the heading source of the accelerometer and
    GPS estimators; ``yaw`` is kept unwrapped so increments never see a 2π jump.
    """

    def __init__(self, wheel_radius_m: float, axle_m: float) -> None:
        self.axle_m = axle_m
        self.arcs = WheelArcs(wheel_radius_m)
        self.x = self.y = self.yaw = 0.0

    def reset(self, start_pose: Pose2D) -> None:
        self.arcs.reset()
        self.x, self.y, self.yaw = start_pose.x, start_pose.y, start_pose.yaw

    def step(self, reading: EncoderReading) -> tuple[float, float]:
        """Advance by this tick's encoder increments; returns them (Δs_r, Δs_l)."""
        ds_r, ds_l = self.arcs.step(reading)
        self.x, self.y, self.yaw = arc_step((self.x, self.y, self.yaw), ds_r, ds_l, self.axle_m)
        return ds_r, ds_l

    def pose(self) -> Pose2D:
        return Pose2D(self.x, self.y, wrap_angle(self.yaw))


class StandstillBias:
    """Forward accelerometer bias: the mean reading while the encoders show no motion yet.

    The paper measures it on a trajectory that does not move; here the robot's first ticks at
    rest serve (as many as there are). Once the wheels turn the estimate is frozen. With no
    resting samples at all the bias is taken as zero.
    """

    def __init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        self.moved = False
        self._sum = 0.0
        self.samples = 0

    def observe(self, accel: AccelReading, ds_r: float, ds_l: float) -> bool:
        """Feed one tick; True while still calibrating (robot at rest since the start)."""
        if not self.moved and ds_r == 0.0 and ds_l == 0.0:
            self._sum += accel.forward
            self.samples += 1
            return True
        self.moved = True
        return False

    @property
    def bias(self) -> float:
        """Forward-axis bias estimate (m/s²); the lateral axis is never used."""
        return self._sum / self.samples if self.samples else 0.0


class AccelDeadReckoning:
    """Shared state of the accelerometer estimators: encoder heading and the stand-still bias."""

    requires: tuple[str, ...] = ("accelerometer",)  # sensors read besides the encoders

    def __init__(self, params: WheelModel, geometry: DiffDriveGeometry, control_dt: float):
        self.params = params
        self.dt = control_dt
        self._heading = EncoderPose(*params.resolve(geometry))
        self._bias = StandstillBias()

    @property
    def bias(self) -> float:
        """Current forward-bias estimate (m/s²)."""
        return self._bias.bias

    def _reset_heading_and_bias(self, start_pose: Pose2D) -> None:
        self._heading.reset(start_pose)
        self._bias.reset()


def require_accel(obs: Observation) -> AccelReading:
    """The observation's accelerometer reading, or a clear error if the robot has none fitted."""
    if obs.accel is None:
        raise ValueError(f"robot {obs.name!r}: this estimator needs an accelerometer reading")
    return obs.accel
