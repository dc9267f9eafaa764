"""Pure motion and noise models of the Cosson et al. 2021 estimators (docs/algorithms.md §4.6).

Small functions with no state, so tests can check them against closed forms and finite
differences. Naming follows the paper: ``R_t`` is the actuator (process) noise, ``Q`` the GPS
(measurement) noise — filterpy calls these Q and R the other way round.
"""

from __future__ import annotations

import math

import numpy as np


def ticks_to_arc(delta_ticks: int, ticks_per_rev: int, wheel_radius_m: float) -> float:
    """Arc length (m) a wheel rolled for an encoder increment: R·Δφ with Δφ = 2π·Δticks/tpr."""
    return wheel_radius_m * (2.0 * math.pi * delta_ticks / ticks_per_rev)


def arc_step(
    pose: tuple[float, float, float], ds_r: float, ds_l: float, axle_m: float
) -> tuple[float, float, float]:
    """Arc-increment odometry step: new (x, y, yaw) after the wheels roll ds_r, ds_l (m).

    Δs = (Δs_r + Δs_l)/2, Δθ = (Δs_r − Δs_l)/b, and the robot advances Δs along the mid-step
    heading φ = θ + Δθ/2. Yaw is returned unwrapped; callers wrap when they publish it.
    """
    x, y, yaw = pose
    ds = 0.5 * (ds_r + ds_l)
    dyaw = (ds_r - ds_l) / axle_m
    phi = yaw + 0.5 * dyaw
    return x + ds * math.cos(phi), y + ds * math.sin(phi), yaw + dyaw


def arc_jacobians(
    yaw: float, ds_r: float, ds_l: float, axle_m: float
) -> tuple[np.ndarray, np.ndarray]:
    """Jacobians of :func:`arc_step`: F_x (3×3, w.r.t. the pose) and F_u (3×2, w.r.t. Δs_r, Δs_l).

    These are the paper's matrices with the C integer-division bug fixed (½, not 1/2 == 0).
    """
    ds = 0.5 * (ds_r + ds_l)
    phi = yaw + 0.5 * (ds_r - ds_l) / axle_m
    c, s = math.cos(phi), math.sin(phi)
    f_x = np.array([[1.0, 0.0, -ds * s], [0.0, 1.0, ds * c], [0.0, 0.0, 1.0]])
    g = ds / (2.0 * axle_m)
    f_u = np.array(
        [
            [0.5 * c - g * s, 0.5 * c + g * s],
            [0.5 * s + g * c, 0.5 * s - g * c],
            [1.0 / axle_m, -1.0 / axle_m],
        ]
    )
    return f_x, f_u


def actuator_noise(ds_r: float, ds_l: float, k: float) -> np.ndarray:
    """Actuator noise R_t = diag(k|Δs_r|, k|Δs_l|) (m²): wheel-slip variance grows with travel."""
    return np.diag([k * abs(ds_r), k * abs(ds_l)])


def accel_kf_matrices(dt: float, dyaw: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Transition A (4×4) and input B (4×2) of the accelerometer KF, state (x, y, vx, vy).

    The input is u = a_fwd·[cos θ', sin θ'] with θ' the heading after the step. With
    ``dyaw = 0`` this is the paper's A = [[I, dt·I], [0, I]], with B = [[dt²·I], [dt·I]]: the
    dt² term makes position use the updated speed (semi-implicit Euler, as the paper's own
    accelerometer odometry does) where the paper's KF, B = [[0], [dt·I]], lags one step.
    A non-zero ``dyaw`` (the encoder heading change over the step) turns the velocity with the
    robot, the no-slide assumption the paper states: the paper's constant A keeps the world
    velocity pointing where the robot first accelerated, however much it turns. Position then
    advances along the mid-step heading, like :func:`arc_step`.
    """
    half = _rotation(0.5 * dyaw)
    a = np.eye(4)
    a[0:2, 2:4] = dt * half
    a[2:4, 2:4] = _rotation(dyaw)
    b = np.zeros((4, 2))
    b[0:2, :] = dt * dt * half.T
    b[2:4, :] = dt * np.eye(2)
    return a, b


def _rotation(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])
