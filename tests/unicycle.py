"""Test-only: a torque-driven unicycle in numpy (known dynamics), closed with a TorqueTracker.

    m v̇ = (τ_l + τ_r − d_l − d_r) / r,   I ω̇ = b (τ_r − d_r − τ_l + d_l) / (2 r)

integrated at ``substeps`` per control tick (semi-implicit Euler), torques held over the tick
as the firmware's would be. Independent of pybullet, so a 600 s run takes a couple of seconds.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from lfbullet.control.nn_tracking import NNParams, TorqueGains, TorqueTracker
from lfbullet.control.reference import MovingReference
from lfbullet.control.tracking import Polyline
from lfbullet.core.robot_model import EPUCK
from lfbullet.planning.polynomial import PAPER_A3, PAPER_A5, PolynomialPath, waypoints


@dataclass(frozen=True)
class UnicycleRun:
    t: np.ndarray  # (T,)
    error: np.ndarray  # (T,) |e| of the tracked point, m
    weights: np.ndarray  # (T, 2) |W|_F, |V|_F
    torques: np.ndarray  # (T, 2)
    pose: np.ndarray  # (T, 3) after each tick


def li_chen_path(scale: float = 0.25) -> Polyline:
    """The paper's quintic from (−0.5, 0) to (0.5, 0), as the world li_chen_2005 scales it."""
    start, goal = np.array([-0.5, 0.0]), np.array([0.5, 0.0])
    points = waypoints(PolynomialPath(PAPER_A5, PAPER_A3, 4.0), start, goal, 0.002, scale)
    return Polyline(points)


def loop_path(radius: float = 0.3, turns: int = 1) -> Polyline:
    """A circle of ``radius`` started at (0, 0) heading +x, ``turns`` times round."""
    a = np.linspace(0.0, 2.0 * np.pi * turns, 400 * turns + 1)
    return Polyline(np.c_[radius * np.sin(a), radius * (1.0 - np.cos(a))])


def run(
    law: str,
    path: Polyline,
    duration_s: float,
    mass_kg: float = 0.15,
    inertia_kgm2: float = 1.05e-4,
    disturbance: Callable[[float], np.ndarray] = lambda t: np.zeros(2),
    speed_mps: float = 0.06,
    seed: int = 0,
    nn: NNParams | None = None,
    gains: TorqueGains | None = None,
    control_dt: float = 0.05,
    substeps: int = 12,
) -> UnicycleRun:
    """Track ``path`` for ``duration_s`` with the ``law`` tracker on the exact state."""
    gains = gains or TorqueGains()
    tracker = TorqueTracker(law, EPUCK, gains, nn or NNParams(), np.random.default_rng(seed))
    ref = MovingReference(path, speed_mps, 0.1, start_s=gains.lookahead_m)
    r, b = EPUCK.wheel_radius_m, EPUCK.axle_m
    x, y, yaw = path.points[0, 0], path.points[0, 1], float(path.pose_at(0.0)[0][2])
    v = omega = 0.0
    h = control_dt / substeps
    ticks = int(round(duration_s / control_dt))
    out = np.empty((ticks, 9))
    for k in range(ticks):
        t = k * control_dt
        state = ref.advance(control_dt)
        step = tracker.step(np.array([x, y, yaw]), v, omega, state, control_dt)
        tau_l, tau_r = step.torques
        for i in range(substeps):
            d_l, d_r = disturbance(t + i * h)
            v += h * (tau_l + tau_r - d_l - d_r) / (r * mass_kg)
            omega += h * b * (tau_r - d_r - tau_l + d_l) / (2.0 * r * inertia_kgm2)
            x += h * v * np.cos(yaw)
            y += h * v * np.sin(yaw)
            yaw += h * omega
        out[k] = (t, np.linalg.norm(step.error.e), *step.weight_norms, tau_l, tau_r, x, y, yaw)
    return UnicycleRun(
        t=out[:, 0],
        error=out[:, 1],
        weights=out[:, 2:4],
        torques=out[:, 4:6],
        pose=out[:, 6:9],
    )
