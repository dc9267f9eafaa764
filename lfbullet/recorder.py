"""Per-tick log of a run: ground truth, estimates, commands, modes, contacts (docs/architecture.md
§1 step 6).

Rows are appended as small arrays and stacked once at the end, so recording costs a few list
appends per tick whatever the run's length.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfbullet.sim.interface import ContactEvent, TruthState
from lfbullet.types import AgentOutput, RangeScan


@dataclass(frozen=True)
class Contact:
    t: float
    robot: int
    kind: str
    other: int
    xy: tuple[float, float]


@dataclass(frozen=True)
class Trajectory:
    """Stacked log of a run: T ticks, N robots, M moving obstacles."""

    t: np.ndarray  # (T,)
    pose: np.ndarray  # (T, N, 3) true x, y, yaw
    estimate: np.ndarray  # (T, N, 3) agent's belief (NaN where the agent keeps none)
    wheels: np.ndarray  # (T, N, 2) commanded wheel speeds, rad/s (torque drive: N m)
    modes: list[list[str]]  # T lists of N mode names
    moving: np.ndarray  # (T, M, 2) moving obstacle centres
    contacts: tuple[Contact, ...]
    ring: np.ndarray | None = None
    """(T, N, R) ranging-ring ranges (m) of the scan taken at each tick, NaN where a robot has
    no ring, took no scan that tick or has fewer than R rays; None when not logged."""


class Recorder:
    """Collects a run's ticks; ``ring_rays`` (rays per robot, 0 without a ring) turns on the
    ring log that the videos' ray overlay draws."""

    def __init__(self, n_robots: int, ring_rays: list[int] | None = None) -> None:
        self.n = n_robots
        self._ring_width = max(ring_rays) if ring_rays else 0
        self._ring: list[np.ndarray] | None = [] if self._ring_width else None
        self._t: list[float] = []
        self._pose: list[np.ndarray] = []
        self._est: list[np.ndarray] = []
        self._wheels: list[np.ndarray] = []
        self._modes: list[list[str]] = []
        self._moving: list[np.ndarray] = []
        self._contacts: list[Contact] = []

    def record(
        self, t: float, truth: TruthState, outputs: list[AgentOutput], moving: np.ndarray
    ) -> None:
        self._t.append(t)
        self._pose.append(np.column_stack([truth.xy, truth.yaw]))
        est = np.full((self.n, 3), np.nan)
        for i, out in enumerate(outputs):
            if out.estimate is not None:
                est[i] = out.estimate.x, out.estimate.y, out.estimate.yaw
        self._est.append(est)
        self._wheels.append(np.array([[o.command.left, o.command.right] for o in outputs]))
        self._modes.append([o.mode for o in outputs])
        self._moving.append(moving)

    def scans(self, scans: list[RangeScan | None]) -> None:
        """This tick's ring scans (call once per tick, before :meth:`record`)."""
        if self._ring is None:
            return
        row = np.full((self.n, self._ring_width), np.nan, np.float32)
        for i, scan in enumerate(scans):
            if scan is not None:
                row[i, : len(scan.ranges)] = scan.ranges
        self._ring.append(row)

    def contacts(self, t: float, events: list[ContactEvent], truth: TruthState) -> None:
        for e in events:
            xy = (float(truth.xy[e.robot, 0]), float(truth.xy[e.robot, 1]))
            self._contacts.append(Contact(t=t, robot=e.robot, kind=e.kind, other=e.other, xy=xy))

    def trajectory(self) -> Trajectory:
        n, m, ticks = self.n, (self._moving[0].shape[0] if self._moving else 0), len(self._t)
        return Trajectory(
            t=np.array(self._t),
            pose=np.array(self._pose).reshape(ticks, n, 3),
            estimate=np.array(self._est).reshape(ticks, n, 3),
            wheels=np.array(self._wheels).reshape(ticks, n, 2),
            modes=self._modes,
            moving=np.array(self._moving).reshape(ticks, m, 2),
            contacts=tuple(self._contacts),
            ring=self._ring_log(ticks),
        )

    def _ring_log(self, ticks: int) -> np.ndarray | None:
        if self._ring is None:
            return None
        rows = self._ring + [np.full((self.n, self._ring_width), np.nan, np.float32)] * (
            ticks - len(self._ring)
        )  # the final state's row took no scan
        return np.array(rows[:ticks])
