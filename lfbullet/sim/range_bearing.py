"""Range-and-bearing radio sensor: relative positioning from pings, never positions.

The model is the relative-positioning radio of Pugh, Raemy, Favre, Falconi & Martinoli, "A fast
onboard relative positioning module for multirobot systems", IEEE/ASME Trans. Mechatronics
14(2), 2009, as simulated with Webots radio devices: every robot pings each control tick and
every other robot within ``range_m`` hears it, through obstacles (radio is not occluded). The
receiver measures the range r from the signal strength and the bearing β of the arrival
direction in its own frame:

    r̃ = r (1 + σ_r n₁),   β̃ = wrap(β + σ_β n₂),   n₁, n₂ ~ N(0, 1)

(range noise proportional to the range, as an RSSI-derived range errs). A ping is lost with
probability ``drop_prob``. Each robot draws from its own stream ``sensors/<robot>/range_bearing``
and draws the same numbers every tick whoever is in range, so adding a robot or moving one away
never changes another robot's noise.
"""

from __future__ import annotations

import numpy as np

from lfbullet.rng import RngBank
from lfbullet.sim.interface import TruthState
from lfbullet.types import RangeBearing, wrap_angles
from lfbullet.world.spec import WorldSpec


class RangeBearingSensor:
    """All robots' range-and-bearing readings of one tick, from the tick's truth (vectorised)."""

    def __init__(self, world: WorldSpec, rngs: RngBank) -> None:
        specs = [world.sensors_for(r.role).range_bearing for r in world.robots]
        self.names = [r.name for r in world.robots]
        self.fitted = np.array([s is not None for s in specs])
        self.max_range = np.array([s.range_m if s else 0.0 for s in specs])
        self.range_noise = np.array([s.range_noise if s else 0.0 for s in specs])
        self.bearing_noise = np.array([s.bearing_noise_std if s else 0.0 for s in specs])
        self.drop = np.array([s.drop_prob if s else 0.0 for s in specs])
        self._rngs = [
            rngs.get(f"sensors/{name}/range_bearing") if fitted else None
            for name, fitted in zip(self.names, self.fitted, strict=True)
        ]

    def read(self, truth: TruthState) -> list[tuple[RangeBearing, ...]]:
        """Per robot (world order), the pings it heard: (sender, range m, bearing rad)."""
        n = len(self.names)
        if not self.fitted.any():
            return [()] * n
        # noise[i, j] = receiver i's draws for sender j: (range, bearing, drop)
        noise = np.zeros((n, n, 3))
        for i, rng in enumerate(self._rngs):
            if rng is not None:
                noise[i] = np.column_stack([rng.normal(0.0, 1.0, (n, 2)), rng.random(n)])
        delta = truth.xy[None, :, :] - truth.xy[:, None, :]  # (receiver, sender, 2)
        distance = np.hypot(delta[..., 0], delta[..., 1])
        bearing = np.arctan2(delta[..., 1], delta[..., 0]) - truth.yaw[:, None]
        heard = (
            self.fitted[:, None]
            & (distance <= self.max_range[:, None])
            & (noise[..., 2] >= self.drop[:, None])
            & ~np.eye(n, dtype=bool)
        )
        measured_range = np.maximum(
            0.0, distance * (1.0 + self.range_noise[:, None] * noise[..., 0])
        )
        measured_bearing = wrap_angles(bearing + self.bearing_noise[:, None] * noise[..., 1])
        out: list[tuple[RangeBearing, ...]] = []
        for i in range(n):
            senders = np.flatnonzero(heard[i])
            out.append(
                tuple(
                    RangeBearing(
                        self.names[j], float(measured_range[i, j]), float(measured_bearing[i, j])
                    )
                    for j in senders
                )
            )
        return out
