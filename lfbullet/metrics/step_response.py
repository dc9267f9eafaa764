"""Step-response metrics of a sampled response (Tutuko et al. 2019 Table III): rise, overshoot,
settling.

A response y(t) moves from its initial value y0 = y(t0) towards a target y_f (the set point, or
the response's own final value when no target is given). Everything is measured on the
normalised response s(t) = (y(t) - y0) / (y_f - y0), which goes from 0 to 1 whatever the sign
or size of the step:

- rise time: from the first time s reaches 0.1 to the first time it reaches 0.9 (10–90 %),
  crossings linearly interpolated between samples; NaN if s never reaches 0.9;
- maximum overshoot: 100 · max(0, max s - 1), in per cent of the step;
- settling time: from t0 to the time after which |s - 1| stays within ``band`` (0.02 or 0.05)
  for the rest of the record, interpolated at the last exit from the band; NaN ("oscillation")
  if the record ends outside the band;
- ITAE: the integral of (t - t0) · |s(t) - 1| (s²), which keeps counting an overshoot or a slow
  tail for as long as it lasts (a smooth cost for tuning, defined even when settling is not).

Pure numpy; no simulator needed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class StepMetrics:
    """Rise time (s), maximum overshoot (%), settling time (s) of one response; NaN: undefined."""

    rise_time_s: float
    overshoot_pct: float
    settling_time_s: float

    def as_dict(self) -> dict[str, float]:
        return {
            "rise_time_s": self.rise_time_s,
            "overshoot_pct": self.overshoot_pct,
            "settling_time_s": self.settling_time_s,
        }


def _first_crossing(t: np.ndarray, s: np.ndarray, level: float) -> float:
    """First time s reaches ``level`` (from below), interpolated; NaN if it never does."""
    above = np.flatnonzero(s >= level)
    if not len(above):
        return math.nan
    i = int(above[0])
    if i == 0:
        return float(t[0])
    frac = (level - s[i - 1]) / (s[i] - s[i - 1])
    return float(t[i - 1] + frac * (t[i] - t[i - 1]))


def normalised(y: np.ndarray, target: float | None = None) -> np.ndarray:
    """s(t) = (y - y0) / (y_f - y0); y_f is ``target``, or the last sample when None."""
    y = np.asarray(y, dtype=float)
    final = float(y[-1]) if target is None else float(target)
    step = final - float(y[0])
    if step == 0.0:
        raise ValueError("a step response needs a non-zero step (target equals the start)")
    return (y - y[0]) / step


def step_metrics(
    t: np.ndarray, y: np.ndarray, target: float | None = None, band: float = 0.05
) -> StepMetrics:
    """Rise time, overshoot and settling time of samples ``y`` at times ``t`` (module docstring)."""
    t = np.asarray(t, dtype=float)
    s = normalised(y, target)
    if t.shape != s.shape or len(t) < 2:
        raise ValueError("t and y must be 1-D arrays of the same length (at least 2 samples)")
    rise = _first_crossing(t, s, 0.9) - _first_crossing(t, s, 0.1)
    overshoot = 100.0 * max(0.0, float(np.max(s)) - 1.0)
    outside = np.abs(s - 1.0) > band
    if outside[-1]:
        settling = math.nan
    elif not np.any(outside):
        settling = 0.0
    else:
        i = int(np.flatnonzero(outside)[-1])  # last sample outside; i + 1 is inside
        e0, e1 = abs(s[i] - 1.0), abs(s[i + 1] - 1.0)
        frac = (e0 - band) / (e0 - e1)
        settling = float(t[i] + frac * (t[i + 1] - t[i]) - t[0])
    return StepMetrics(rise_time_s=float(rise), overshoot_pct=overshoot, settling_time_s=settling)


def itae(t: np.ndarray, y: np.ndarray, target: float | None = None) -> float:
    """∫ (t - t0) |s(t) - 1| dt of the normalised response (trapezoids), in s²."""
    t = np.asarray(t, dtype=float)
    w = (t - t[0]) * np.abs(normalised(y, target) - 1.0)
    return float(np.sum(0.5 * (w[1:] + w[:-1]) * np.diff(t)))


Response = tuple[np.ndarray, np.ndarray, float | None]
"""(t, y, target) of one axis; a None target means the response's final value."""


def slot_responses(
    t: np.ndarray, leader: np.ndarray, follower: np.ndarray, offset: tuple[float, float]
) -> dict[str, Response]:
    """A follower's x, y, θ errors from its slot, in the leader's frame (poses (T, 3)); target 0.

    x is along the leader's heading (positive: ahead of the slot), y to its left, θ the
    follower's heading minus the leader's (wrapped).
    """
    c, s = np.cos(leader[:, 2]), np.sin(leader[:, 2])
    dx, dy = follower[:, 0] - leader[:, 0], follower[:, 1] - leader[:, 1]
    ex = c * dx + s * dy - offset[0]
    ey = -s * dx + c * dy - offset[1]
    et = np.angle(np.exp(1j * (follower[:, 2] - leader[:, 2])))
    return {"x": (t, ex, 0.0), "y": (t, ey, 0.0), "theta": (t, et, 0.0)}


def waypoint_responses(
    t: np.ndarray, pose: np.ndarray, waypoint: tuple[float, float]
) -> dict[str, Response]:
    """A robot's x and y towards a waypoint (targets: its coordinates) and its heading θ
    (unwrapped; target: its final value, the heading it settles at)."""
    return {
        "x": (t, pose[:, 0], float(waypoint[0])),
        "y": (t, pose[:, 1], float(waypoint[1])),
        "theta": (t, np.unwrap(pose[:, 2]), None),
    }
