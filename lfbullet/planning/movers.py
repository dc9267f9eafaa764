"""Moving obstacles seen on the robot's own ring: tracks with a velocity, and a safe speed.

:class:`MoverTracker` turns each ring scan (team mates already removed) into small blobs —
runs of adjacent hit rays whose points lie within ``join_m`` of each other and span at most
``max_width_m`` — and places each blob's centre ``radius_m`` beyond its mean hit point along the
mean ray (the centre of a round obstacle, which stays put while the robot drives past a static
one, unlike the hit points). Blobs are matched to tracks by nearest predicted centre within
``gate_m``; a track's velocity is the least-squares slope of its centres over the last
``window_s``. Wide blobs (walls, big boxes) are never tracked. Everything lives in fixed arrays.

:func:`safe_speed` is a velocity-obstacle test restricted to the robot's own axis (it keeps its
turn rate): among a few candidate forward speeds it returns the one nearest the wanted speed
whose straight-line motion keeps every moving track at least ``clearance_m`` (centre to centre)
away over the next ``horizon_s`` seconds, given the tracks' constant velocities (Fiorini &
Shiller 1998, "Motion planning in dynamic environments using velocity obstacles"); if none is
safe, the one with the largest closest approach.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfbullet.schema import spec_field
from lfbullet.types import Pose2D, RangeScan

_TRACKS = 8
_HISTORY = 32


@dataclass(frozen=True)
class MoverParams:
    radius_m: float = spec_field(
        0.037, doc="assumed radius of a moving obstacle (a robot)", unit="m", gt=0.0
    )
    join_m: float = spec_field(
        0.05, doc="hits of adjacent rays closer than this form one blob", unit="m", gt=0.0
    )
    max_width_m: float = spec_field(
        0.09, doc="blobs wider than this (walls) are not tracked", unit="m", gt=0.0
    )
    gate_m: float = spec_field(
        0.1, doc="a blob continues the track predicted within this distance", unit="m", gt=0.0
    )
    window_s: float = spec_field(
        1.0, doc="velocity: least-squares slope over this much history", unit="s", gt=0.0
    )
    min_speed_mps: float = spec_field(
        0.03, doc="tracks slower than this are static", unit="m/s", ge=0.0
    )
    horizon_s: float = spec_field(1.5, doc="velocity-obstacle look-ahead", unit="s", gt=0.0)
    clearance_m: float = spec_field(
        0.1, doc="closest centre-to-centre approach to a mover that is safe", unit="m", gt=0.0
    )


class MoverTracker:
    """Tracks of small blobs on the ring and their velocities; see the module docstring."""

    def __init__(self, params: MoverParams) -> None:
        self.params = params
        self._xy = np.zeros((_TRACKS, _HISTORY, 2))
        self._t = np.full((_TRACKS, _HISTORY), -np.inf)
        self._count = np.zeros(_TRACKS, dtype=int)
        self._last = np.full(_TRACKS, -np.inf)
        self.velocity = np.zeros((_TRACKS, 2))

    def blobs(self, pose: Pose2D, scan: RangeScan) -> np.ndarray:
        """(k, 2) world-frame centres of this scan's small blobs."""
        p = self.params
        heading = scan.angles + pose.yaw
        reach = scan.origin_radius_m + scan.ranges
        pts = np.column_stack([pose.x + reach * np.cos(heading), pose.y + reach * np.sin(heading)])
        hit = scan.hits
        n = len(hit)
        if not np.any(hit):
            return np.zeros((0, 2))
        # Links between ray i and i+1 (circular): both hit and their points close.
        nxt = np.roll(np.arange(n), -1)
        link = hit & hit[nxt] & (np.hypot(*(pts - pts[nxt]).T) < p.join_m)
        if np.all(link):
            return np.zeros((0, 2))  # surrounded: one wall
        start = int(np.flatnonzero(~link)[0]) + 1  # a ray that does not continue the previous
        order = (np.arange(n) + start) % n
        centres = []
        run: list[int] = []
        for i in order:
            if hit[i]:
                run.append(int(i))
            if run and (not hit[i] or not link[i]):
                group = pts[run]
                width = float(np.hypot(*(group.max(axis=0) - group.min(axis=0))))
                if width <= p.max_width_m:
                    mean_heading = np.arctan2(
                        np.sin(heading[run]).sum(), np.cos(heading[run]).sum()
                    )
                    direction = np.array([np.cos(mean_heading), np.sin(mean_heading)])
                    centres.append(group.mean(axis=0) + p.radius_m * direction)
                run = []
        return np.array(centres) if centres else np.zeros((0, 2))

    def update(self, pose: Pose2D, scan: RangeScan, t: float) -> None:
        """Add one scan taken at time t (s) from ``pose``."""
        p = self.params
        stale = t - self._last > p.window_s
        self._count[stale] = 0
        self.velocity[stale] = 0.0
        for centre in self.blobs(pose, scan):
            live = np.flatnonzero(self._count > 0)
            k = -1
            if live.size:
                last = self._xy[live, (self._count[live] - 1) % _HISTORY]
                predicted = last + self.velocity[live] * (t - self._last[live])[:, None]
                d = np.hypot(*(predicted - centre).T)
                j = int(np.argmin(d))
                if d[j] < p.gate_m and self._last[live[j]] < t:
                    k = int(live[j])
            if k < 0:
                free = np.flatnonzero(self._count == 0)
                k = int(free[0]) if free.size else int(np.argmin(self._last))
                self._count[k] = 0
            slot = self._count[k] % _HISTORY
            self._xy[k, slot] = centre
            self._t[k, slot] = t
            self._count[k] += 1
            self._last[k] = t
            self.velocity[k] = self._slope(k, t)

    def _slope(self, k: int, t: float) -> np.ndarray:
        """Least-squares velocity of track k over the last window_s (0 while too short)."""
        m = min(int(self._count[k]), _HISTORY)
        times, xy = self._t[k, :m], self._xy[k, :m]
        recent = times >= t - self.params.window_s
        times, xy = times[recent], xy[recent]
        if len(times) < 3 or times.max() - times.min() < 0.5 * self.params.window_s:
            return np.zeros(2)
        dt = times - times.mean()
        return (dt[:, None] * (xy - xy.mean(axis=0))).sum(axis=0) / float((dt * dt).sum())

    def movers(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(positions now, velocities) of the tracks moving faster than min_speed_mps."""
        p = self.params
        live = (self._count > 0) & (t - self._last <= p.window_s)
        live &= np.hypot(*self.velocity.T) >= p.min_speed_mps
        idx = np.flatnonzero(live)
        last = self._xy[idx, (self._count[idx] - 1) % _HISTORY]
        return last + self.velocity[idx] * (t - self._last[idx])[:, None], self.velocity[idx]


def safe_speed(
    pose: Pose2D,
    wanted: float,
    candidates: np.ndarray,
    positions: np.ndarray,
    velocities: np.ndarray,
    params: MoverParams,
) -> float:
    """The candidate forward speed nearest ``wanted`` that keeps clear of the movers."""
    if len(positions) == 0:
        return wanted
    speeds = np.concatenate([[wanted], candidates])
    times = np.linspace(0.0, params.horizon_s, 21)
    heading = np.array([np.cos(pose.yaw), np.sin(pose.yaw)])
    # Robot at p + s·t·heading, mover at c + v·t: (speeds, movers, times, 2).
    robot = np.array([pose.x, pose.y]) + speeds[:, None, None] * times[None, :, None] * heading
    mover = positions[:, None, :] + velocities[:, None, :] * times[None, :, None]
    distance = np.hypot(*np.moveaxis(robot[:, None] - mover[None], -1, 0))  # (speeds, movers, t)
    gap = distance.min(axis=(1, 2))
    safe = gap >= params.clearance_m
    if not np.any(safe):  # already too close: the speed that opens the gap most on average
        return float(speeds[int(np.argmax(distance.min(axis=1).mean(axis=1)))])
    choice = np.flatnonzero(safe)
    return float(speeds[choice[int(np.argmin(np.abs(speeds[choice] - wanted)))]])
