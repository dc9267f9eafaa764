"""The estimators' pure models against closed forms and finite differences."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lfbullet.estimation.models import (
    accel_kf_matrices,
    actuator_noise,
    arc_jacobians,
    arc_step,
    ticks_to_arc,
)

AXLE = 0.052


def test_ticks_to_arc_is_one_circumference_per_revolution():
    assert ticks_to_arc(1000, 1000, 0.0205) == pytest.approx(2 * math.pi * 0.0205)
    assert ticks_to_arc(-250, 1000, 0.02) == pytest.approx(-0.5 * math.pi * 0.02)


def test_arc_step_straight_and_spin_in_place():
    x, y, yaw = arc_step((1.0, 2.0, math.pi / 2), 0.1, 0.1, AXLE)
    assert (x, y, yaw) == pytest.approx((1.0, 2.1, math.pi / 2))
    x, y, yaw = arc_step((1.0, 2.0, 0.3), 0.01, -0.01, AXLE)
    assert (x, y) == pytest.approx((1.0, 2.0))
    assert yaw == pytest.approx(0.3 + 0.02 / AXLE)


def test_arc_step_moves_along_the_chord_of_the_true_arc():
    # One step on a circle of radius r: the chord has the mid-step direction; its length
    # differs from the arc length Δs by Δs·Δθ²/24 only.
    r, dyaw = 0.3, 0.2
    ds_r, ds_l = (r + AXLE / 2) * dyaw, (r - AXLE / 2) * dyaw
    x, y, yaw = arc_step((0.0, 0.0, 0.0), ds_r, ds_l, AXLE)
    exact = (r * math.sin(dyaw), r * (1 - math.cos(dyaw)))
    assert yaw == pytest.approx(dyaw)
    assert math.hypot(x - exact[0], y - exact[1]) < r * dyaw**3 / 24 * 1.01


@pytest.mark.parametrize(
    ("yaw", "ds_r", "ds_l"),
    [(0.0, 0.006, 0.006), (2.5, 0.007, -0.002), (-1.2, -0.004, 0.003), (3.1, 0.0, 0.0)],
)
def test_jacobians_match_finite_differences(yaw, ds_r, ds_l):
    f_x, f_u = arc_jacobians(yaw, ds_r, ds_l, AXLE)
    pose = np.array([0.4, -0.7, yaw])
    h = 1e-6

    def step(p, u):
        return np.array(arc_step(tuple(p), u[0], u[1], AXLE))

    u = np.array([ds_r, ds_l])
    num_x = np.column_stack(
        [(step(pose + h * e, u) - step(pose - h * e, u)) / (2 * h) for e in np.eye(3)]
    )
    num_u = np.column_stack(
        [(step(pose, u + h * e) - step(pose, u - h * e)) / (2 * h) for e in np.eye(2)]
    )
    np.testing.assert_allclose(f_x, num_x, atol=1e-6)
    np.testing.assert_allclose(f_u, num_u, atol=1e-6)


def test_actuator_noise_grows_with_each_wheel_travel():
    np.testing.assert_allclose(actuator_noise(0.01, -0.004, 0.05), np.diag([5e-4, 2e-4]))


def test_accel_kf_matrices_are_the_papers_when_not_turning():
    dt = 0.016
    a, b = accel_kf_matrices(dt)
    expected_a = np.block([[np.eye(2), dt * np.eye(2)], [np.zeros((2, 2)), np.eye(2)]])
    np.testing.assert_allclose(a, expected_a)
    np.testing.assert_allclose(b, np.vstack((dt * dt * np.eye(2), dt * np.eye(2))))


def test_accel_kf_matrices_turn_the_velocity_with_the_robot():
    # Moving at speed s with heading 0, turning by dθ with forward acceleration a: the new
    # velocity points along dθ, the position advances (s + a·dt)·dt along dθ/2.
    dt, dyaw, speed, acc = 0.05, 0.3, 0.1, 0.4
    a, b = accel_kf_matrices(dt, dyaw)
    state = np.array([0.0, 0.0, speed, 0.0])
    new = a @ state + b @ (acc * np.array([math.cos(dyaw), math.sin(dyaw)]))
    new_speed = speed + acc * dt
    np.testing.assert_allclose(new[2:], new_speed * np.array([math.cos(dyaw), math.sin(dyaw)]))
    half = 0.5 * dyaw
    np.testing.assert_allclose(new[:2], new_speed * dt * np.array([math.cos(half), math.sin(half)]))
