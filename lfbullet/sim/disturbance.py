"""Bounded wheel-torque disturbances τ̄d of torque-driven robots (world key robots[i].disturbance).

Li & Chen (2005) write the robot's dynamics M0 T p̈ + M0 Ṫ ṗ = Sᵀ B τ − τ̄d with τ̄d a bounded
disturbance; here τ̄d is a torque on each wheel about its axle, against forward rolling (the
engine applies it every physics step, whatever the robot's drive mode). Three
kinds, each bounded by the spec's per-wheel amplitude a: constant (τ̄d = a), sinusoidal
(τ̄d = a sin 2πft) and noise (uniform in [−|a|, |a|], redrawn every ``hold_s`` from the robot's
own seeded stream, so a run is reproducible from its seed).
"""

from __future__ import annotations

import math

import numpy as np

from lfbullet.world.spec import DisturbanceSpec


class TorqueDisturbance:
    """τ̄d(t) of one robot: (2,) [left, right] wheel torques in N m."""

    def __init__(self, spec: DisturbanceSpec, rng: np.random.Generator) -> None:
        self.spec = spec
        self.amplitude = np.array([spec.left_nm, spec.right_nm])
        self._rng = rng
        self._held = np.zeros(2)
        self._next_draw_s = 0.0

    def at(self, t: float) -> np.ndarray:
        """The disturbance at sim time ``t`` (s); call with non-decreasing ``t``."""
        kind = self.spec.kind
        if kind == "constant":
            return self.amplitude
        if kind == "sinusoidal":
            return self.amplitude * math.sin(2.0 * math.pi * self.spec.frequency_hz * t)
        while t + 1e-12 >= self._next_draw_s:
            self._held = np.abs(self.amplitude) * self._rng.uniform(-1.0, 1.0, 2)
            self._next_draw_s += self.spec.hold_s
        return self._held
