"""Twist -> wheel speeds: exact inverse below the limit, curvature kept when saturating."""

from __future__ import annotations

import math

from hypothesis import given
from hypothesis import strategies as st

from lfbullet.control.wheels import twist_to_wheels, wheels_to_twist
from lfbullet.core.robot_model import EPUCK
from lfbullet.core.types import Twist, wrap_angle


def test_inverse_below_the_limit():
    twist = Twist(0.05, 0.8)
    back = wheels_to_twist(twist_to_wheels(twist))
    assert math.isclose(back.v, 0.05, abs_tol=1e-12) and math.isclose(back.omega, 0.8)


@given(st.floats(-1.0, 1.0), st.floats(-20.0, 20.0))
def test_saturation_keeps_the_turn_ratio(v, omega):
    command = twist_to_wheels(Twist(v, omega))
    assert max(abs(command.left), abs(command.right)) <= EPUCK.max_wheel_speed + 1e-9
    back = wheels_to_twist(command)
    # Same curvature: omega / v preserved (cross-multiplied to avoid dividing by zero).
    assert math.isclose(back.omega * v, back.v * omega, abs_tol=1e-9)


@given(st.floats(-50.0, 50.0))
def test_wrap_angle_range(angle):
    wrapped = wrap_angle(angle)
    assert -math.pi < wrapped <= math.pi
    assert math.isclose(math.sin(wrapped), math.sin(angle), abs_tol=1e-9)
