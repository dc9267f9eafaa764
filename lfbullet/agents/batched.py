"""The batched path: many robots running one stack, one vectorised call per tick.

A :class:`BatchStack` is a stack's firmware written over rows: row k holds robot k's own state
and is fed only robot k's own readings (:class:`BatchObservation`), so each robot still runs its
own firmware on its own observation; the arithmetic of all rows is done at once in numpy. A
stack with a batched form registers it with :func:`register_batch`; its per-robot :class:`Agent`
is the same batch code run with one row, so both paths compute exactly the same thing (a test
checks that their trajectories are identical).

The loop runs robots as a batch when they run the same stack with the same parameters,
estimator and sensors and the world has no faults (see :mod:`lfbullet.simulation.batch_groups`).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from lfbullet.agents.base import AgentContext
from lfbullet.core.types import AgentOutput, Observation, Pose2D, WheelCommand
from lfbullet.estimation import ESTIMATORS
from lfbullet.estimation.batch import BATCH_ESTIMATORS


@dataclass(frozen=True)
class BatchObservation:
    """One tick's observations of a batch, one row per robot (row k: robot k's readings only).

    ``gps`` is NaN in rows without a fix this tick; ``ring_due`` marks rows with a ring scan this
    tick (``ring_ranges``/``ring_hits`` are meaningless elsewhere). ``observations`` carries the
    per-robot observations when there are any (the one-row path), for estimators that have no
    batched form.
    """

    t: float
    dt: float
    ticks: np.ndarray  # (G, 2) cumulative encoder ticks [left, right]
    ticks_per_rev: np.ndarray  # (G,)
    gps: np.ndarray  # (G, 2) m
    ring_due: np.ndarray  # (G,) bool
    ring_ranges: np.ndarray  # (G, R) m
    ring_hits: np.ndarray  # (G, R) bool
    ring_angles: np.ndarray  # (R,) rad, robot frame
    goal: tuple[float, float] | None
    observations: tuple[Observation, ...] | None = None
    ir_due: np.ndarray | None = None  # (G,) bool: rows with an IR scan this tick
    ir_ranges: np.ndarray | None = None  # (G, 8) m (meaningless where not due)
    ir_hits: np.ndarray | None = None  # (G, 8) bool

    @classmethod
    def of(cls, observations: Sequence[Observation], rays: int) -> BatchObservation:
        """Rows built from per-robot observations (rings of ``rays`` rays, if fitted)."""
        n = len(observations)
        first = observations[0]
        ring_due = np.array([o.ring is not None for o in observations], dtype=bool)
        ranges, hits, angles = np.zeros((n, rays)), np.zeros((n, rays), dtype=bool), np.zeros(rays)
        for k, o in enumerate(observations):
            if o.ring is not None:
                ranges[k], hits[k], angles = o.ring.ranges, o.ring.hits, o.ring.angles
        ir_due = np.array([o.ir is not None for o in observations], dtype=bool)
        ir_rays = max((len(o.ir.ranges) for o in observations if o.ir is not None), default=0)
        ir_ranges, ir_hits = np.zeros((n, ir_rays)), np.zeros((n, ir_rays), dtype=bool)
        for k, o in enumerate(observations):
            if o.ir is not None:
                ir_ranges[k], ir_hits[k] = o.ir.ranges, o.ir.hits
        return cls(
            t=first.t,
            dt=first.dt,
            ticks=np.array([[o.encoders.left_ticks, o.encoders.right_ticks] for o in observations]),
            ticks_per_rev=np.array([o.encoders.ticks_per_rev for o in observations]),
            gps=np.array([[o.gps.x, o.gps.y] if o.gps else [np.nan, np.nan] for o in observations]),
            ring_due=ring_due,
            ring_ranges=ranges,
            ring_hits=hits,
            ring_angles=angles,
            goal=first.goal,
            observations=tuple(observations),
            ir_due=ir_due,
            ir_ranges=ir_ranges,
            ir_hits=ir_hits,
        )


@dataclass(frozen=True)
class ModeRows:
    """Mode names of rows as codes: row k is in mode ``names[index[k]]`` (a batch's few modes
    for many rows, without one string per row)."""

    names: np.ndarray  # (K,) object: mode names (repeats allowed)
    index: np.ndarray  # (G,) integer: each row's entry of ``names``

    @classmethod
    def of(cls, modes: Sequence[str] | ModeRows) -> ModeRows:
        """``modes`` as codes (a list of names: one code per distinct name)."""
        if isinstance(modes, ModeRows):
            return modes
        codes: dict[str, int] = {}
        index = np.array([codes.setdefault(m, len(codes)) for m in modes], dtype=np.intp)
        return cls(np.array(list(codes), dtype=object), index)

    @classmethod
    def join(cls, parts: Sequence[tuple[np.ndarray, ModeRows]], n: int) -> ModeRows:
        """The modes of ``n`` rows put together from parts (rows, their modes)."""
        if len(parts) == 1 and len(parts[0][0]) == n:  # one batch of every row, in order
            return parts[0][1]
        index, offset = np.zeros(n, dtype=np.intp), 0
        for rows, modes in parts:
            index[rows] = modes.index + offset
            offset += len(modes.names)
        names = [modes.names for _, modes in parts]
        return cls(np.concatenate(names) if names else np.zeros(0, dtype=object), index)

    def __len__(self) -> int:
        return len(self.index)

    def tolist(self) -> list[str]:
        """One name per row."""
        return list(self.names[self.index])

    def first_seen(self) -> list[str]:
        """The distinct names in the order of the first row in each (as a scan of the rows
        meets them)."""
        entries, first = np.unique(self.index, return_index=True)
        seen: dict[str, None] = {}
        for entry in entries[np.argsort(first, kind="stable")]:
            seen.setdefault(str(self.names[entry]))
        return list(seen)


@dataclass(frozen=True)
class BatchOutput:
    """What a batch's firmware returns for one tick, one row per robot."""

    wheels: np.ndarray  # (G, 2) commanded [left, right] wheel speeds, rad/s
    modes: list[str] | ModeRows
    estimates: np.ndarray  # (G, 3) pose beliefs (NaN rows: none)

    def mode_names(self) -> list[str]:
        """Each row's mode name."""
        return self.modes.tolist() if isinstance(self.modes, ModeRows) else list(self.modes)

    def rows(self) -> list[AgentOutput]:
        """Every robot's output in the per-robot form (row order)."""
        return [
            AgentOutput(
                WheelCommand(left, right),
                mode=mode,
                estimate=None if x != x else Pose2D(x, y, yaw),  # NaN: no belief
            )
            for (left, right), mode, (x, y, yaw) in zip(
                self.wheels.tolist(), self.mode_names(), self.estimates.tolist(), strict=True
            )
        ]


class BatchStack(ABC):
    """A stack's firmware over rows of robots that share its parameters."""

    def __init__(self, contexts: Sequence[AgentContext], params: Any) -> None:
        self.contexts = list(contexts)
        self.params = params

    @abstractmethod
    def tick(self, obs: BatchObservation) -> BatchOutput:
        """One control tick of every robot of the batch."""


class BatchEstimator:
    """The role's estimator for every row: its batched form, or one instance per robot."""

    def __init__(self, contexts: Sequence[AgentContext]) -> None:
        first = contexts[0]
        self.name = first.estimator
        start = np.array([[c.start_pose.x, c.start_pose.y, c.start_pose.yaw] for c in contexts])
        batch = BATCH_ESTIMATORS.get(first.estimator)
        if batch is not None:
            params = first.estimator_params or ESTIMATORS[first.estimator].Params()
            self._team = batch(params, first.geometry, start)
            self._each = None
        else:
            self._team = None
            self._each = [c.new_estimator() for c in contexts]

    @staticmethod
    def batched(estimator: str) -> bool:
        """Whether ``estimator`` has a batched form (robots with another one run one by one)."""
        return estimator in BATCH_ESTIMATORS

    def reset_rows(self, rows: Sequence[int], starts: Sequence[Pose2D]) -> None:
        """Restart the estimators of ``rows`` at ``starts``; their encoder ticks must count from
        zero again (the RL vector env's copies restart this way)."""
        if not len(rows):
            return
        if self._team is not None:
            start = np.array([[p.x, p.y, p.yaw] for p in starts])
            self._team.reset_rows(np.asarray(rows), start)
            return
        assert self._each is not None
        for k, pose in zip(rows, starts, strict=True):
            self._each[k].reset(pose)

    def update(self, obs: BatchObservation) -> np.ndarray:
        """(G, 3) pose estimates after this tick's readings."""
        if self._team is not None:
            return self._team.update(obs.ticks, obs.ticks_per_rev, obs.gps)
        assert self._each is not None and obs.observations is not None
        poses = [e.update(o) for e, o in zip(self._each, obs.observations, strict=True)]
        return np.array([[p.x, p.y, p.yaw] for p in poses])


_BATCHES: dict[str, type[BatchStack]] = {}


def register_batch(stack: str) -> Callable[[type[BatchStack]], type[BatchStack]]:
    """Class decorator: ``stack``'s batched form (the stack module registers both)."""

    def decorate(cls: type[BatchStack]) -> type[BatchStack]:
        _BATCHES[stack] = cls
        return cls

    return decorate


def batch_form(stack: str) -> type[BatchStack] | None:
    """The batched form of a registered stack, if it has one (stacks must be imported first)."""
    return _BATCHES.get(stack)
