"""The one Twist -> wheel-speed mapping, with turn-preserving saturation.

The contract: docs/architecture.md §3.
"""

from __future__ import annotations

import numpy as np

from lfbullet.core.robot_model import EPUCK, DiffDriveGeometry
from lfbullet.core.types import Twist, WheelCommand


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


def twists_to_wheels(
    v: np.ndarray, omega: np.ndarray, geometry: DiffDriveGeometry = EPUCK
) -> np.ndarray:
    """:func:`twist_to_wheels` for arrays of commands: (G, 2) [left, right] wheel speeds."""
    half_axle = 0.5 * geometry.axle_m
    wheels = (
        np.column_stack([v - half_axle * omega, v + half_axle * omega]) / geometry.wheel_radius_m
    )
    peak = np.abs(wheels).max(axis=1)
    over = peak > geometry.max_wheel_speed
    if over.any():
        wheels[over] *= (geometry.max_wheel_speed / peak[over])[:, None]
    return wheels
