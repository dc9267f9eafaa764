"""Formation feedback: a leader that slows while a team mate is heard far from its slot.

Ögren, Egerstedt & Hu, "A control Lyapunov function approach to multiagent coordination", IEEE
Transactions on Robotics and Automation 18(5), 2002, let the formation's reference move only as
fast as the formation error allows, so the group cannot leave a member behind. Here the
reference is the leader itself: from each team mate's ping (range r, bearing θ in the leader's
frame) and the leader's own heading estimate ψ, the mate's offset in the world frame is
R(ψ) r (cos θ, sin θ); its distance from its slot s (world frame, leader at the origin) is

    e = || R(ψ) r (cos θ, sin θ) − s ||,

low-passed per mate (the pings are noisy). With ê the largest of those, the leader's speed
limit is scaled by

    σ(ê) = clip(1 − (ê − e₀) / b, σ_min, 1),

full speed while every mate is within e₀ of its slot, σ_min (0: wait) once one is e₀ + b away.
A mate not heard for a while keeps its last error, so a mate gone out of radio range keeps the
leader waiting. Pure numpy; no state but what :class:`MateLag` holds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfbullet.core.schema import spec_field


@dataclass(frozen=True)
class FeedbackParams:
    slack_m: float = spec_field(
        0.15,
        doc="formation feedback: full speed while every mate is within this of its slot (0: off, "
        "the paper's plain leader)",
        unit="m",
        ge=0.0,
    )
    band_m: float = spec_field(
        0.15,
        doc="formation feedback: the speed falls to its floor this far beyond the slack",
        unit="m",
        gt=0.0,
    )
    floor: float = spec_field(
        0.3, doc="formation feedback: the least share of the speed limit kept", ge=0.0, le=1.0
    )
    smoothing_s: float = spec_field(
        1.0, doc="formation feedback: time constant of each mate's error filter", unit="s", ge=0.0
    )


def slot_errors(
    ranges: np.ndarray, bearings: np.ndarray, yaw: float, slots: np.ndarray
) -> np.ndarray:
    """Each mate's distance from its slot: pings (K,) in the leader's frame, slots (K, 2)
    world-frame offsets from the leader, ``yaw`` the leader's heading estimate."""
    angle = np.asarray(bearings) + yaw
    offsets = np.asarray(ranges)[:, None] * np.stack([np.cos(angle), np.sin(angle)], axis=-1)
    return np.hypot(*(offsets - np.asarray(slots, dtype=float).reshape(-1, 2)).T)


def speed_share(error: float, params: FeedbackParams) -> float:
    """σ(ê) = clip(1 − (ê − e₀)/b, σ_min, 1); 1 when feedback is off (e₀ = 0)."""
    if params.slack_m <= 0.0:
        return 1.0
    share = 1.0 - (error - params.slack_m) / params.band_m
    return float(np.clip(share, params.floor, 1.0))


class MateLag:
    """Low-passed slot errors of a leader's team mates (held while a mate is not heard)."""

    def __init__(self, params: FeedbackParams, slots: dict[str, tuple[float, float]]) -> None:
        self.params = params
        self.slots = slots
        self.error: dict[str, float] = {}

    def update(
        self, names: list[str], ranges: np.ndarray, bearings: np.ndarray, yaw: float, dt: float
    ) -> float:
        """Fold in this tick's pings of ``names`` (mates only); the speed share σ(ê)."""
        if self.params.slack_m <= 0.0:
            return 1.0
        known = [k for k, name in enumerate(names) if name in self.slots]
        if known:
            slots = np.array([self.slots[names[k]] for k in known])
            errors = slot_errors(ranges[known], bearings[known], yaw, slots)
            tau = self.params.smoothing_s
            gain = 1.0 if tau <= 0.0 else min(1.0, dt / tau)
            for k, error in zip(known, errors, strict=True):
                last = self.error.get(names[k], float(error))
                self.error[names[k]] = last + gain * (float(error) - last)
        return speed_share(max(self.error.values(), default=0.0), self.params)
