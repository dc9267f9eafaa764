"""Range-and-bearing radio sensor: relative positioning from pings, never positions.

The model is the relative-positioning radio of Pugh, Raemy, Favre, Falconi & Martinoli, "A fast
onboard relative positioning module for multirobot systems", IEEE/ASME Trans. Mechatronics
14(2), 2009, as simulated with Webots radio devices: every robot pings each control tick and
every other robot within ``range_m`` hears it, through obstacles (radio is not occluded). The
receiver measures the range r from the signal strength and the bearing β of the arrival
direction in its own frame:

    r̃ = r (1 + σ_r n₁),   β̃ = wrap(β + σ_β n₂),   n₁, n₂ ~ N(0, 1)

(range noise proportional to the range, as an RSSI-derived range errs). A ping is lost with
probability ``drop_prob``. Each receiver draws from its own stream
``sensors/<robot>/range_bearing`` the same count every tick whoever is in range, so moving a
robot away never changes another robot's noise.
"""

from __future__ import annotations

import math
from statistics import NormalDist

import numpy as np

from lfbullet.core.rng import NormalBlocks, RngBank
from lfbullet.core.types import RangeBearing, wrap_angles
from lfbullet.sim.interface import TruthState
from lfbullet.world.spec import WorldSpec


class RangeBearingSensor:
    """All robots' range-and-bearing readings of one tick, from the tick's truth (vectorised)."""

    def __init__(self, world: WorldSpec, rngs: RngBank) -> None:
        specs = [world.sensors_for(r.role).range_bearing for r in world.robots]
        self.names = [r.name for r in world.robots]
        n = len(specs)
        self.fitted = np.array([s is not None for s in specs])
        self.max_range = np.array([s.range_m if s else 0.0 for s in specs])
        self.range_noise = np.array([s.range_noise if s else 0.0 for s in specs])
        self.bearing_noise = np.array([s.bearing_noise_std if s else 0.0 for s in specs])
        # A ping is lost when a standard normal draw falls below the drop probability's quantile.
        self.drop_below = np.array([_quantile(s.drop_prob) if s else -np.inf for s in specs])
        receivers = np.flatnonzero(self.fitted)
        self.receivers = receivers
        self._noise = NormalBlocks(
            [rngs.get(f"sensors/{self.names[i]}/range_bearing") for i in receivers],
            [3 * n] * len(receivers),
        )

    def read(self, truth: TruthState) -> list[tuple[RangeBearing, ...]]:
        """Per robot (world order), the pings it heard: (sender, range m, bearing rad)."""
        n = len(self.names)
        out: list[tuple[RangeBearing, ...]] = [()] * n
        rx = self.receivers
        if not len(rx):
            return out
        noise = self._noise.next().reshape(len(rx), n, 3)  # per receiver, per sender
        delta = truth.xy[None, :, :] - truth.xy[rx, None, :]  # (receiver, sender, 2)
        distance = np.hypot(delta[..., 0], delta[..., 1])
        bearing = np.arctan2(delta[..., 1], delta[..., 0]) - truth.yaw[rx, None]
        heard = (
            (distance <= self.max_range[rx, None])
            & (noise[..., 2] >= self.drop_below[rx, None])
            & (np.arange(n)[None, :] != rx[:, None])
        )
        scale = 1.0 + self.range_noise[rx, None] * noise[..., 0]
        measured_range = np.maximum(0.0, distance * scale)
        measured_bearing = wrap_angles(bearing + self.bearing_noise[rx, None] * noise[..., 1])
        for row, i in enumerate(rx):
            senders = np.flatnonzero(heard[row])
            out[i] = tuple(
                RangeBearing(self.names[j], float(r), float(b))
                for j, r, b in zip(
                    senders,
                    measured_range[row, senders],
                    measured_bearing[row, senders],
                    strict=True,
                )
            )
        return out


def _quantile(p: float) -> float:
    """The standard normal quantile of ``p`` (−inf at 0, +inf at 1)."""
    if p <= 0.0:
        return -math.inf
    if p >= 1.0:
        return math.inf
    return NormalDist().inv_cdf(p)
