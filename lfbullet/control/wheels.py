"""The one Twist -> wheel-speed mapping (DESIGN §3), with turn-preserving saturation."""

from __future__ import annotations

from dataclasses import dataclass

from lfbullet.types import Twist, WheelCommand


@dataclass(frozen=True, slots=True)
class DiffDriveGeometry:
    """Differential-drive geometry the firmware knows about its own robot (DESIGN §4)."""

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


def twist_to_wheels(twist: Twist, geometry: DiffDriveGeometry = EPUCK) -> WheelCommand:
    """Wheel speeds (rad/s) for a unicycle command, saturated at the motor limit.

    When a wheel would exceed the limit both are scaled by the same factor, so the ratio of
    the wheel speeds — and therefore the path curvature — is kept (a command that is too fast
    is driven slower along the same arc).
    """
    half_axle = 0.5 * geometry.axle_m
    left = (twist.v - half_axle * twist.omega) / geometry.wheel_radius_m
    right = (twist.v + half_axle * twist.omega) / geometry.wheel_radius_m
    peak = max(abs(left), abs(right))
    if peak > geometry.max_wheel_speed:
        scale = geometry.max_wheel_speed / peak
        left *= scale
        right *= scale
    return WheelCommand(left=left, right=right)


def wheels_to_twist(command: WheelCommand, geometry: DiffDriveGeometry = EPUCK) -> Twist:
    """The unicycle motion that wheel speeds produce (inverse of :func:`twist_to_wheels`)."""
    r = geometry.wheel_radius_m
    return Twist(
        v=0.5 * r * (command.right + command.left),
        omega=r * (command.right - command.left) / geometry.axle_m,
    )
