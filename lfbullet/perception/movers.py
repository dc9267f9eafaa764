"""Moving obstacles seen on the robot's own ring: tracks with a velocity.

:class:`MoverTracker` turns each ring scan (team mates already removed) into small blobs: runs of
adjacent hit rays whose points lie within ``join_m`` of each other, span at most ``max_width_m``
and stand out — the rays either side miss or read at least ``depth_m`` farther (single rays sliding
along a wall do not). A blob's centre is that of the disc of radius ``radius_m`` through its two
outer hit points, or, seen by one ray, its hit pushed ``radius_m`` out along the ray (the centre of
a round obstacle stays put while the robot drives past a static one, unlike the hit points). Blobs
are matched to tracks by nearest predicted centre within ``gate_m``; a track's velocity is the
least-squares slope of its centres over the last ``window_s`` with one intercept per kind of
estimate (one ray, disc through two hits): the offset between the two kinds is a bias, not motion
(a static post would seem to move when a second ray hits it, and a mover seen by one and two rays
in turn from a turning robot would seem to race). Across a gap in a track's history (hidden,
missed) its last velocity is held until the window holds enough new samples. Tracks seen within
``fresh_s`` — or possibly hidden by a team mate, whose hits were taken out of the scan — and moving
between ``min_speed_mps`` and ``max_speed_mps`` are movers. Everything lives in fixed arrays.

The parameters also hold those of the velocity obstacle that keeps clear of the tracks
(:mod:`lfbullet.planning.velocity_obstacle`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lfbullet.core.schema import spec_field
from lfbullet.core.types import Pose2D, RangeScan

_TRACKS = 8
_HISTORY = 32


@dataclass(frozen=True)
class MoverParams:
    radius_m: float = spec_field(
        0.037, doc="assumed radius of a moving obstacle (a robot)", unit="m", gt=0.0
    )
    join_m: float = spec_field(
        0.08, doc="hits of adjacent rays closer than this form one blob", unit="m", gt=0.0
    )
    max_width_m: float = spec_field(
        0.09, doc="blobs wider than this (walls) are not tracked", unit="m", gt=0.0
    )
    depth_m: float = spec_field(
        0.08,
        doc="a blob's neighbour rays must miss or read this much farther (else: a surface)",
        unit="m",
        ge=0.0,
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
    max_speed_mps: float = spec_field(
        0.13,
        doc="tracks faster than an e-puck drives are artefacts, not movers",
        unit="m/s",
        gt=0.0,
    )
    fresh_s: float = spec_field(
        0.25, doc="only tracks seen within this long are avoided", unit="s", gt=0.0
    )
    horizon_s: float = spec_field(
        3.0, doc="velocity-obstacle look-ahead for movers", unit="s", gt=0.0, le=10.0
    )
    static_horizon_s: float = spec_field(
        1.0, doc="look-ahead for static ring hits while dodging", unit="s", ge=0.0, le=10.0
    )
    clearance_m: float = spec_field(
        0.12, doc="closest centre-to-centre approach to a mover that is safe", unit="m", gt=0.0
    )
    static_clearance_m: float = spec_field(
        0.05,
        doc="closest approach of the robot's centre to a static ring hit while dodging",
        unit="m",
        ge=0.0,
    )
    mate_clearance_m: float = spec_field(
        0.09,
        doc="closest centre-to-centre approach to a team mate while dodging",
        unit="m",
        ge=0.0,
    )
    headings: int = spec_field(
        15, doc="candidate headings, evenly over ±heading_span_rad", ge=1, le=181
    )
    heading_span_rad: float = spec_field(
        2.8,
        doc="candidate headings up to this far either side of the robot's",
        unit="rad",
        ge=0.0,
        le=3.1416,
    )
    speeds: int = spec_field(4, doc="candidate forward speeds per heading", ge=1, le=32)
    turn_gain: float = spec_field(
        4.0, doc="k: turn rate per radian of heading error towards a candidate", unit="1/s", gt=0.0
    )
    collision_weight_m: float = spec_field(
        0.05,
        doc="w in the penalty w/t_c + |u - u*| of a candidate violating the clearance",
        unit="m",
        ge=0.0,
    )
    step_s: float = spec_field(
        0.05, doc="time step of the candidates' predicted motion", unit="s", gt=0.0, le=1.0
    )


def ring_points(pose: Pose2D, scan: RangeScan) -> np.ndarray:
    """(rays, 2) world-frame end points of the scan's rays (hit points where ``scan.hits``)."""
    heading = scan.angles + pose.yaw
    reach = scan.origin_radius_m + scan.ranges
    return np.column_stack([pose.x + reach * np.cos(heading), pose.y + reach * np.sin(heading)])


class MoverTracker:
    """Tracks of small blobs on the ring and their velocities; see the module docstring."""

    def __init__(self, params: MoverParams) -> None:
        self.params = params
        self._xy = np.zeros((_TRACKS, _HISTORY, 2))
        self._t = np.full((_TRACKS, _HISTORY), -np.inf)
        self._count = np.zeros(_TRACKS, dtype=int)
        self._last = np.full(_TRACKS, -np.inf)
        self.velocity = np.zeros((_TRACKS, 2))
        self._disc = np.zeros((_TRACKS, _HISTORY), dtype=bool)  # centre from two hits
        self._hidden = np.full(_TRACKS, -np.inf)  # last time possibly hidden by a team mate
        self._static = np.zeros(_TRACKS, dtype=bool)  # once seen wider than a mover

    def blobs(self, pose: Pose2D, scan: RangeScan) -> tuple[np.ndarray, np.ndarray]:
        """(k, 2) world-frame centres of this scan's small blobs and (k,) their ray counts."""
        p = self.params
        heading = scan.angles + pose.yaw
        pts = ring_points(pose, scan)
        hit = scan.hits
        n = len(hit)
        if not np.any(hit):
            return np.zeros((0, 2)), np.zeros(0, dtype=int)
        # Links between ray i and i+1 (circular): both hit and their points close.
        nxt = np.roll(np.arange(n), -1)
        link = hit & hit[nxt] & (np.hypot(*(pts - pts[nxt]).T) < p.join_m)
        if np.all(link):
            return np.zeros((0, 2)), np.zeros(0, dtype=int)  # surrounded: one wall
        start = int(np.flatnonzero(~link)[0]) + 1  # a ray that does not continue the previous
        order = (np.arange(n) + start) % n
        centres, rays = [], []
        run: list[int] = []
        for i in order:
            if hit[i]:
                run.append(int(i))
            if run and (not hit[i] or not link[i]):
                group = pts[run]
                width = float(np.hypot(*(group.max(axis=0) - group.min(axis=0))))
                if width <= p.max_width_m and self._stands_out(scan, run):
                    centres.append(self._centre(group, heading[run], (pose.x, pose.y)))
                    wide = np.hypot(*(group[-1] - group[0])) > 2.0 * p.radius_m
                    rays.append(-1 if wide else len(run))  # -1: bigger than a mover
                run = []
        return np.array(centres).reshape(-1, 2), np.array(rays, dtype=int)

    def _centre(
        self, points: np.ndarray, headings: np.ndarray, origin: tuple[float, float]
    ) -> np.ndarray:
        """Centre of a disc of radius ``radius_m`` through a blob's outer hit points (the one
        beyond the chord, seen from ``origin``); one point, or a chord longer than the
        diameter: the mean hit pushed out along the mean ray."""
        r = self.params.radius_m
        chord = points[-1] - points[0]
        half = 0.5 * float(np.hypot(*chord))
        if 0.0 < half < r:
            middle = 0.5 * (points[0] + points[-1])
            normal = np.array([-chord[1], chord[0]]) / (2.0 * half)
            if normal @ (middle - origin) < 0.0:
                normal = -normal
            return middle + math.sqrt(r * r - half * half) * normal
        mean = math.atan2(np.sin(headings).sum(), np.cos(headings).sum())
        return points.mean(axis=0) + r * np.array([math.cos(mean), math.sin(mean)])

    def _stands_out(self, scan: RangeScan, run: list[int]) -> bool:
        """Whether the rays either side of a run miss or read at least ``depth_m`` farther
        than its nearest hit: a piece of a wall has a neighbour at about its range."""
        n = len(scan.hits)
        nearest = float(scan.ranges[run].min())
        sides = ((run[0] - 1) % n, (run[-1] + 1) % n)
        return all(
            not scan.hits[i] or scan.ranges[i] >= nearest + self.params.depth_m for i in sides
        )

    def update(
        self,
        pose: Pose2D,
        scan: RangeScan,
        t: float,
        hidden: np.ndarray | None = None,
        hidden_m: float = 0.0,
    ) -> None:
        """Add one scan taken at time t (s) from ``pose``. ``hidden`` (k, 2): centres of discs
        of radius ``hidden_m`` (m) whose hits were taken out of the scan (team mates); a track
        unseen now whose predicted centre is within hidden_m + radius_m of one may be hidden
        by it, and stays avoided (see :meth:`movers`)."""
        p = self.params
        stale = t - self._last > p.window_s
        self._count[stale] = 0
        self.velocity[stale] = 0.0
        for centre, rays in zip(*self.blobs(pose, scan), strict=True):
            live = np.flatnonzero(self._count > 0)
            k = -1
            if live.size:
                d = np.hypot(*(self._predicted(live, t) - centre).T)
                j = int(np.argmin(d))
                if d[j] < p.gate_m and self._last[live[j]] < t:
                    k = int(live[j])
            if k < 0:
                free = np.flatnonzero(self._count == 0)
                k = int(free[0]) if free.size else int(np.argmin(self._last))
                self._count[k] = 0
                self._static[k] = False
                self.velocity[k] = 0.0
            slot = self._count[k] % _HISTORY
            self._xy[k, slot] = centre
            self._t[k, slot] = t
            self._disc[k, slot] = rays > 1
            self._count[k] += 1
            self._last[k] = t
            self._static[k] |= rays < 0
            slope = self._slope(k, t)
            if slope is not None:  # else held: a gap in the history keeps the last velocity
                self.velocity[k] = slope
        self._drop_duplicates(t)
        unseen = np.flatnonzero((self._count > 0) & (self._last < t))
        if hidden is not None and len(hidden) and unseen.size:
            gap = np.hypot(*(self._predicted(unseen, t)[:, None] - hidden[None]).transpose(2, 0, 1))
            near = np.any(gap < hidden_m + p.radius_m, axis=1)
            self._hidden[unseen[near]] = t

    def _predicted(self, tracks: np.ndarray, t: float) -> np.ndarray:
        """(k, 2) centres of the given tracks carried to time t at their velocities."""
        last = self._xy[tracks, (self._count[tracks] - 1) % _HISTORY]
        return last + self.velocity[tracks] * (t - self._last[tracks])[:, None]

    def _drop_duplicates(self, t: float) -> None:
        """End the tracks not seen at t that lie within gate_m of one seen at t: the same
        obstacle, whose blob this scan continued the other track (no ghost extrapolated on)."""
        seen = np.flatnonzero((self._count > 0) & (self._last == t))
        unseen = np.flatnonzero((self._count > 0) & (self._last < t))
        if not seen.size or not unseen.size:
            return
        here = self._xy[seen, (self._count[seen] - 1) % _HISTORY]
        there = self._xy[unseen, (self._count[unseen] - 1) % _HISTORY]
        there = there + self.velocity[unseen] * (t - self._last[unseen])[:, None]
        near = np.hypot(*(there[:, None] - here[None]).transpose(2, 0, 1)) < self.params.gate_m
        gone = unseen[np.any(near, axis=1)]
        self._count[gone] = 0
        self.velocity[gone] = 0.0

    def _slope(self, k: int, t: float) -> np.ndarray | None:
        """Least-squares velocity of track k over the last window_s, with one intercept per
        kind of centre estimate (one ray, disc through two hits: their offset is a bias, not
        motion); None while no kind has 3 samples over half the window."""
        p = self.params
        m = min(int(self._count[k]), _HISTORY)
        times, xy, disc = self._t[k, :m], self._xy[k, :m], self._disc[k, :m]
        recent = times >= t - p.window_s
        kinds = [recent & (disc == kind) for kind in (False, True)]
        if not any(
            np.count_nonzero(kind) >= 3 and np.ptp(times[kind]) >= 0.5 * p.window_s
            for kind in kinds
        ):
            return None
        return _fit(times[recent], xy[recent], disc[recent])

    def movers(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(positions now, velocities) of the tracks seen — or possibly hidden by a team mate —
        within ``fresh_s``, moving between min_speed_mps and max_speed_mps (faster: a wall's
        end seen from a turning robot)."""
        p = self.params
        recent = np.maximum(self._last, self._hidden)
        live = (self._count > 0) & (t - recent <= p.fresh_s)
        speed = np.hypot(*self.velocity.T)
        live &= ~self._static & (speed >= p.min_speed_mps) & (speed <= p.max_speed_mps)
        idx = np.flatnonzero(live)
        return self._predicted(idx, t), self.velocity[idx]


def _fit(times: np.ndarray, xy: np.ndarray, group: np.ndarray) -> np.ndarray:
    """Least-squares common slope (2,) of positions xy (n, 2) over times (n,) with one
    intercept per value of ``group`` (n,) bool: each group centred on its own means."""
    dt = times.astype(float).copy()
    dxy = xy.astype(float).copy()
    for kind in (False, True):
        sel = group == kind
        if np.any(sel):
            dt[sel] -= dt[sel].mean()
            dxy[sel] -= dxy[sel].mean(axis=0)
    spread = float((dt * dt).sum())
    if spread <= 0.0:
        return np.zeros(2)
    return (dt[:, None] * dxy).sum(axis=0) / spread
