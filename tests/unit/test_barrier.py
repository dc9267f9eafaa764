"""Safety barrier certificates (lfbullet.control.barrier): the filter is the exact least-squares
projection onto the safe set, and robots driven straight at each other through it never close
in beyond their clearance (forward invariance), also after the unicycle's limits."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize

from lfbullet.control.barrier import barrier_rows, closest_feasible, limit_rows
from lfbullet.control.offset_point import heading


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10_000), st.integers(1, 6))
def test_the_filter_is_the_closest_safe_command(seed, k):
    """Oracle: a general-purpose solver (SLSQP) on the same quadratic programme."""
    rng = np.random.default_rng(seed)
    point = rng.uniform(-0.2, 0.2, 2)
    others = point + rng.uniform(0.12, 0.3, (k, 1)) * heading(rng.uniform(-np.pi, np.pi, k))
    nominal = rng.uniform(-0.2, 0.2, 2)
    a, b = barrier_rows(point, others, 0.1, 2.0, 1.0)
    u = closest_feasible(nominal, a, b)
    assert np.all(a @ u <= b + 1e-9)
    oracle = minimize(
        lambda x: np.sum((x - nominal) ** 2),
        np.zeros(2),
        constraints=[{"type": "ineq", "fun": lambda x: b - a @ x}],
        method="SLSQP",
        options={"ftol": 1e-14},
    )
    assert np.sum((u - nominal) ** 2) <= oracle.fun + 1e-9


def test_a_safe_nominal_command_passes_unchanged():
    a, b = barrier_rows(np.zeros(2), np.array([[0.5, 0.0]]), 0.1, 2.0, 1.0)
    nominal = np.array([-0.1, 0.05])  # driving away
    np.testing.assert_array_equal(closest_feasible(nominal, a, b), nominal)


def _unicycle_step(xy, yaw, nominal, points, last_u, clearance, d, dt):
    """Each of two unicycles filters its own command (half duty around the pair's mean
    velocity, limits 0.1 m/s and 3 rad/s as constraints) and moves one Euler step."""
    us = []
    for i in range(2):
        e = heading(yaw[i])
        a, b = barrier_rows(
            points[i], points[1 - i : 2 - i], clearance, 2.0, 0.5, 0.5 * (last_u[i] + last_u[1 - i])
        )
        la, lb = limit_rows(yaw[i], d, 0.1, 3.0)
        u = closest_feasible(nominal[i], np.vstack([a, la]), np.concatenate([b, lb]))
        v, omega = float(e @ u), float(e[0] * u[1] - e[1] * u[0]) / d
        assert abs(v) <= 0.1 + 1e-9 and abs(omega) <= 3.0 + 1e-9
        us.append(u)
        xy[i] += dt * v * e
        yaw[i] += dt * omega
    return np.array(us)


def test_unicycles_driven_head_on_keep_their_clearance_and_pass():
    """Points commanded straight through each other: never closer than the clearance (forward
    invariance), and the small sideways offset lets them slide past."""
    d, clearance, dt = 0.03, 0.15, 0.01
    xy, yaw = np.array([[-0.5, 0.0], [0.5, 0.01]]), np.array([0.0, np.pi])
    last_u, gaps = np.zeros((2, 2)), []
    for _ in range(2000):
        points = xy + d * heading(yaw)
        nominal = 0.12 * heading(yaw)  # full speed at the other robot
        last_u = _unicycle_step(xy, yaw, nominal, points, last_u, clearance, d, dt)
        gaps.append(np.hypot(*(points[0] - points[1])))
    assert min(gaps) >= clearance - 2e-3  # Euler steps of 10 ms
    assert xy[0, 0] > xy[1, 0]  # they got past each other


def test_a_mate_moving_with_the_robot_does_not_brake_it():
    """Reciprocal share around the pair's mean velocity: two robots one behind the other at the
    same velocity keep it (a split over absolute velocities would brake the one behind)."""
    d, clearance, dt = 0.03, 0.15, 0.01
    xy, yaw = np.array([[0.0, 0.0], [-0.2, 0.0]]), np.zeros(2)
    last_u = np.array([[0.08, 0.0], [0.08, 0.0]])
    nominal = np.array([[0.08, 0.0], [0.08, 0.0]])
    for _ in range(100):
        points = xy + d * heading(yaw)
        last_u = _unicycle_step(xy, yaw, nominal, points, last_u, clearance, d, dt)
    np.testing.assert_allclose(last_u, nominal, atol=1e-12)
