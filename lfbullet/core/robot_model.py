"""What the firmware knows about its own robot: drive geometry and the ranging ring it carries.

The e-puck's numbers (body diameter 0.074 m, wheel radius 0.0205 m, axle 0.052 m, wheel speed
at most 6.28 rad/s ≈ 0.129 m/s; Mondada et al. 2009, "The e-puck, a robot designed for education
in engineering") are kept here, once, for every layer: control, estimation and planning use them
on board, the simulator builds the body from ``urdf/epuck.urdf`` (a test checks they agree), and
the loader's placement checks and the renderer draw the body with :data:`EPUCK`.
"""

from __future__ import annotations

from dataclasses import dataclass

from lfbullet.core.schema import spec_field

FULL_TURN = 6.283185307179586  # 2π


@dataclass(frozen=True, slots=True)
class DiffDriveGeometry:
    """Differential-drive geometry the firmware knows about its own robot."""

    wheel_radius_m: float = 0.0205
    axle_m: float = 0.052
    max_wheel_speed: float = 6.28  # rad/s
    body_radius_m: float = 0.037  # the shell (diameter 0.074 m)
    max_wheel_torque_nm: float = 0.005  # motor torque bound per wheel (N m)

    @property
    def max_speed_mps(self) -> float:
        return self.wheel_radius_m * self.max_wheel_speed

    @property
    def max_turn_rate(self) -> float:
        """Turn rate (rad/s) when spinning in place with both wheels at full speed."""
        return 2.0 * self.max_speed_mps / self.axle_m


EPUCK = DiffDriveGeometry()

# Height of the IR ring and of the ranging ring's rays above the floor (m): obstacles lower than
# this are invisible to them.
SENSOR_HEIGHT_M = 0.033
MAX_RAYS = 4096  # rays of one ranging ring (a lidar has a few thousand)


# A ranging ring, as a world's ``sensors.<role>.ring`` fits it (its docs are generated from the
# fields, so the class has no docstring of its own).
@dataclass(frozen=True)
class RingSpec:
    rays: int = spec_field(16, doc="number of rays, evenly spread over fov", gt=0, le=MAX_RAYS)
    fov: float = spec_field(
        6.283185307179586,
        doc="angular spread of the rays",
        unit="rad",
        gt=0.0,
        le=6.283185307179587,
    )
    angles: tuple[float, ...] | None = spec_field(
        None, doc="explicit ray yaws in the robot frame (overrides rays and fov)", unit="rad"
    )
    range_m: float = spec_field(0.5, doc="maximum range", unit="m", gt=0.0)
    noise_std: float = spec_field(0.005, doc="Gaussian range noise", unit="m", ge=0.0)
    rate_hz: float = spec_field(20.0, doc="scan rate (at most control_hz)", unit="Hz", gt=0.0)
