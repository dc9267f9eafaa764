"""Per-tick log of a run: ground truth, estimates, commands, modes, contacts (docs/architecture.md
§1 step 6).

Rows are buffered for a chunk of ticks and then appended to raw files in a spool directory, so
a run's memory stays flat however long it runs (1000 robots for 600 s log about 0.8 GB). The
finished :class:`Trajectory` maps those files back read-only (``numpy.memmap``): metrics,
results and the video renderer index it like any array and only the pages they touch are read.
The files are anonymous (unlinked from the start), so nothing is left behind on disk.
"""

from __future__ import annotations

import tempfile
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from lfbullet.agents.batched import ModeRows
from lfbullet.core.types import AgentOutput, RangeScan
from lfbullet.sim.interface import ContactEvent, TruthState

CHUNK_TICKS = 256  # ticks buffered in memory before they are appended to the spool files


@dataclass(frozen=True)
class Contact:
    t: float
    robot: int
    kind: str
    other: int
    xy: tuple[float, float]


class ModeLog(Sequence):
    """The active behaviour of every robot at every tick, stored as codes into ``names``."""

    def __init__(self, codes: np.ndarray, names: Sequence[str]) -> None:
        self._codes = codes  # (T, N) integer codes
        self._names = list(names)

    def __len__(self) -> int:
        return len(self._codes)

    def __getitem__(self, k):  # noqa: ANN001 - int or slice, as for a list
        if isinstance(k, slice):
            return [self[i] for i in range(*k.indices(len(self)))]
        return [self._names[c] for c in self._codes[k]]

    def __iter__(self) -> Iterator[list[str]]:
        return (self[k] for k in range(len(self)))

    def __eq__(self, other: object) -> bool:
        """Equal to any sequence of the same rows (another log, or a list of lists)."""
        if not isinstance(other, Sequence) or len(other) != len(self):
            return False
        return all(list(a) == list(b) for a, b in zip(self, other, strict=True))

    __hash__ = None  # type: ignore[assignment]  # mutable-looking sequence: not hashable

    def __repr__(self) -> str:
        return f"ModeLog({len(self)} ticks x {self._codes.shape[1] if self._codes.ndim > 1 else 0})"


@dataclass(frozen=True)
class Trajectory:
    """Stacked log of a run: T ticks, N robots, M moving obstacles."""

    t: np.ndarray  # (T,)
    pose: np.ndarray  # (T, N, 3) true x, y, yaw
    estimate: np.ndarray  # (T, N, 3) agent's belief (NaN where the agent keeps none)
    wheels: np.ndarray  # (T, N, 2) commanded wheel speeds, rad/s (torque drive: N m)
    modes: Sequence[Sequence[str]]  # T rows of N mode names
    moving: np.ndarray  # (T, M, 2) moving obstacle centres
    contacts: tuple[Contact, ...]
    ring: np.ndarray | None = None
    """(T, N, R) ranging-ring ranges (m) of the scan taken at each tick, NaN where a robot has
    no ring, took no scan that tick or has fewer than R rays; None when not logged."""


class _Spool:
    """Append-only anonymous files (already unlinked: nothing is left on disk), mapped back."""

    def __init__(self, fields: Sequence[str]) -> None:
        # Open for the recorder's whole life (closed with it), so no context manager.
        self._files = {
            name: tempfile.TemporaryFile(prefix="lfbullet-")  # noqa: SIM115
            for name in fields
        }

    def append(self, name: str, rows: np.ndarray) -> None:
        self._files[name].write(np.ascontiguousarray(rows).tobytes())

    def map(self, name: str, dtype: type, shape: tuple[int, ...]) -> np.ndarray:
        """The first ``shape`` of file ``name`` as a read-only array."""
        f = self._files[name]
        f.flush()
        if int(np.prod(shape)) == 0:
            return np.zeros(shape, dtype=dtype)
        return np.memmap(f, dtype=dtype, mode="r", shape=shape)

    def close(self) -> None:
        """Close the files (arrays already mapped from them stay readable)."""
        for f in self._files.values():
            f.close()


class Recorder:
    """Collects a run's ticks; ``ring_rays`` (rays per robot, 0 without a ring) turns on the
    ring log that the videos' ray overlay draws."""

    def __init__(
        self, n_robots: int, ring_rays: list[int] | None = None, chunk_ticks: int = CHUNK_TICKS
    ) -> None:
        self.n = n_robots
        self.chunk_ticks = chunk_ticks
        self._ring_width = max(ring_rays) if ring_rays else 0
        self._ticks = 0
        self._ring_ticks = 0
        self._m: int | None = None
        fields = ("t", "pose", "estimate", "wheels", "modes", "moving", "ring")
        self._spool = _Spool(fields if self._ring_width else fields[:-1])
        self._mode_codes: dict[str, int] = {}
        self._luts: dict[tuple[Any, ...], np.ndarray] = {}  # mode names -> their codes
        self._contacts: list[Contact] = []
        self._clear()

    def _clear(self) -> None:
        # One entry per tick, (t, pose, estimate, wheels, mode codes, moving), appended in one
        # step: a Ctrl-C or SIGTERM (raised between any two bytecodes) never leaves a tick
        # recorded in some fields and not in others.
        self._rows: list[tuple[float, np.ndarray, np.ndarray, np.ndarray, Any, np.ndarray]]
        self._rows = []
        self._ring: list[np.ndarray] = []

    def record(
        self, t: float, truth: TruthState, outputs: list[AgentOutput], moving: np.ndarray
    ) -> None:
        est = np.full((self.n, 3), np.nan)
        for i, out in enumerate(outputs):
            if out.estimate is not None:
                est[i] = out.estimate.x, out.estimate.y, out.estimate.yaw
        wheels = np.array([[o.command.left, o.command.right] for o in outputs])
        codes = self._mode_codes
        modes = [codes.setdefault(o.mode, len(codes)) for o in outputs]
        pose = np.column_stack([truth.xy, truth.yaw])
        self._rows.append((t, pose, est, wheels, modes, moving))
        self._m = moving.shape[0]
        if len(self._rows) >= self.chunk_ticks:
            self._flush()

    def record_arrays(
        self,
        t: float,
        truth: TruthState,
        estimates: np.ndarray,
        wheels: np.ndarray,
        modes: ModeRows,
        moving: np.ndarray,
    ) -> None:
        """:meth:`record` from arrays over robots: ``estimates`` (N, 3) with NaN rows for no
        belief, commanded ``wheels`` (N, 2), every robot's mode. Mode codes are given in the
        order the names first appear, as :meth:`record` gives them."""
        names = tuple(modes.names.tolist())
        lut = self._luts.get(names)
        if lut is None:
            codes = self._mode_codes
            for name in modes.first_seen():
                codes.setdefault(name, len(codes))
            lut = np.array([codes.get(str(m), -1) for m in names], np.int32)
            if (lut >= 0).all():  # every name has its code for good: the same lookup next time
                self._luts[names] = lut
        row = np.take(lut, modes.index)
        pose = np.empty((len(truth.yaw), 3))
        pose[:, :2], pose[:, 2] = truth.xy, truth.yaw
        self._rows.append((t, pose, estimates, wheels, row, moving))
        self._m = moving.shape[0]
        if len(self._rows) >= self.chunk_ticks:
            self._flush()

    def scan_rows(self, due: np.ndarray, ranges: np.ndarray) -> None:
        """:meth:`scans` from arrays: ``due`` (N,) robots that scanned, their ``ranges`` (N, R)."""
        if not self._ring_width:
            return
        row = np.full((self.n, self._ring_width), np.nan, np.float32)
        if due.all():
            row[:, : ranges.shape[1]] = ranges
        else:
            row[due, : ranges.shape[1]] = ranges[due]
        self._ring.append(row)

    def _flush(self) -> None:
        if not self._rows:
            return
        spool, k = self._spool, len(self._rows)
        t, pose, est, wheels, modes, moving = zip(*self._rows, strict=True)
        spool.append("t", np.array(t))
        spool.append("pose", np.array(pose))
        spool.append("estimate", np.array(est))
        spool.append("wheels", np.array(wheels).reshape(k, self.n, 2))
        spool.append("modes", np.array(modes, dtype=np.int32))
        spool.append("moving", np.array(moving).reshape(k, -1, 2))
        if self._ring:
            spool.append("ring", np.array(self._ring))
            self._ring_ticks += len(self._ring)
        self._ticks += k
        self._clear()

    def scans(self, scans: list[RangeScan | None]) -> None:
        """This tick's ring scans (call once per tick, before :meth:`record`)."""
        if not self._ring_width:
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

    @property
    def contact_log(self) -> list[Contact]:
        """The contact episodes so far, in order (read-only by convention)."""
        return self._contacts

    def close(self) -> None:
        """Close the spool's temp files (idempotent); trajectories taken before stay readable."""
        self._spool.close()

    def trajectory(self) -> Trajectory:
        """The log so far, mapped from the spool (the recorder may go on recording after)."""
        self._flush()
        spool, ticks, n, m = self._spool, self._ticks, self.n, self._m or 0
        mapped = {
            "t": spool.map("t", np.float64, (ticks,)),
            "pose": spool.map("pose", np.float64, (ticks, n, 3)),
            "estimate": spool.map("estimate", np.float64, (ticks, n, 3)),
            "wheels": spool.map("wheels", np.float64, (ticks, n, 2)),
            "modes": spool.map("modes", np.int32, (ticks, n)),
            "moving": spool.map("moving", np.float64, (ticks, m, 2)),
        }
        names = sorted(self._mode_codes, key=self._mode_codes.get)
        return Trajectory(
            t=mapped["t"],
            pose=mapped["pose"],
            estimate=mapped["estimate"],
            wheels=mapped["wheels"],
            modes=ModeLog(mapped["modes"], names),
            moving=mapped["moving"],
            contacts=tuple(self._contacts),
            ring=self._ring_log(ticks),
        )

    def _ring_log(self, ticks: int) -> np.ndarray | None:
        """The ring log, with NaN rows for ticks without scans (the final state's row)."""
        if not self._ring_width:
            return None
        shape = (self._ring_ticks, self.n, self._ring_width)
        # A tick's scan is logged when it is observed, before its record: read between the two,
        # the log holds one scan more than ticks.
        logged = self._spool.map("ring", np.float32, shape)[:ticks]
        missing = np.full((ticks - len(logged), self.n, self._ring_width), np.nan, np.float32)
        return np.concatenate([logged, missing]) if len(missing) else logged


class ContactLog:
    """The recorder of a Simulation run with ``RunOptions(record=False)`` (the RL environments):
    it keeps only the contact episodes, in :attr:`contact_log`, which its owner may clear; no
    trajectory, no files."""

    def __init__(self) -> None:
        self.contact_log: list[Contact] = []

    def record(
        self, t: float, truth: TruthState, outputs: list[AgentOutput], moving: np.ndarray
    ) -> None:
        pass

    def scans(self, scans: list[RangeScan | None]) -> None:
        pass

    def record_arrays(
        self,
        t: float,
        truth: TruthState,
        estimates: np.ndarray,
        wheels: np.ndarray,
        modes: ModeRows,
        moving: np.ndarray,
    ) -> None:
        pass

    def scan_rows(self, due: np.ndarray, ranges: np.ndarray) -> None:
        pass

    def contacts(self, t: float, events: list[ContactEvent], truth: TruthState) -> None:
        for e in events:
            xy = (float(truth.xy[e.robot, 0]), float(truth.xy[e.robot, 1]))
            self.contact_log.append(Contact(t=t, robot=e.robot, kind=e.kind, other=e.other, xy=xy))

    def trajectory(self) -> Trajectory:
        raise RuntimeError("this Simulation records no trajectory (RunOptions(record=False))")

    def close(self) -> None:
        pass
