"""The recorder spools ticks to disk in chunks and maps them back unchanged."""

from __future__ import annotations

import numpy as np
import pytest

from lfbullet.core.types import AgentOutput, Pose2D, WheelCommand
from lfbullet.sim.interface import ContactEvent, TruthState
from lfbullet.simulation.recorder import Recorder


def _feed(recorder: Recorder, ticks: range, rng: np.random.Generator) -> None:
    for k in ticks:
        xy = rng.normal(size=(3, 2))
        truth = TruthState(xy, rng.normal(size=3), np.zeros((3, 2)), np.zeros(3), np.zeros((3, 2)))
        outputs = [
            AgentOutput(WheelCommand(float(k), -float(k)), mode=f"m{(k + i) % 3}", estimate=e)
            for i, e in enumerate([Pose2D(1.0, 2.0, 0.5), None, Pose2D(k, 0.0, 0.0)])
        ]
        recorder.record(0.05 * k, truth, outputs, np.full((1, 2), float(k)))
        recorder.contacts(0.05 * k, [ContactEvent(0, "wall", -1)] if k == 5 else [], truth)


def test_chunked_log_reads_back_like_one_chunk_even_mid_run():
    whole, chunked = Recorder(3, chunk_ticks=10_000), Recorder(3, chunk_ticks=4)
    _feed(whole, range(30), np.random.default_rng(1))
    _feed(chunked, range(13), np.random.default_rng(1))
    early = chunked.trajectory()  # read mid-run, then go on recording
    rng = np.random.default_rng(1)
    _feed(Recorder(3), range(13), rng)  # advance the twin generator by the same 13 ticks
    _feed(chunked, range(13, 30), rng)
    a, b = whole.trajectory(), chunked.trajectory()
    assert early.pose.shape == (13, 3, 3) and np.array_equal(early.pose, a.pose[:13])
    for field in ("t", "pose", "wheels", "moving"):
        assert np.array_equal(getattr(a, field), getattr(b, field)), field
    assert np.array_equal(a.estimate, b.estimate, equal_nan=True)
    assert np.isnan(b.estimate[:, 1]).all() and b.estimate[7, 2, 0] == 7.0
    assert list(b.modes) == list(a.modes) and b.modes[4] == ["m1", "m2", "m0"]
    assert [c.t for c in b.contacts] == [0.25]


def test_an_empty_log_has_empty_arrays():
    trajectory = Recorder(2).trajectory()
    assert trajectory.pose.shape == (0, 2, 3) and len(trajectory.modes) == 0


def test_mode_logs_compare_by_their_rows():
    a, b = Recorder(3), Recorder(3)
    _feed(a, range(5), np.random.default_rng(2))
    _feed(b, range(5), np.random.default_rng(2))
    modes = a.trajectory().modes
    assert modes == b.trajectory().modes
    assert modes == [list(row) for row in modes]
    assert modes != modes[:4]


class _Interrupted:
    """An agent output whose mode cannot be read: Ctrl-C (or SIGTERM) lands mid-record."""

    command = WheelCommand(0.0, 0.0)
    estimate = None

    @property
    def mode(self) -> str:
        raise KeyboardInterrupt


def test_an_interrupt_mid_record_leaves_no_half_recorded_tick():
    recorder = Recorder(3, chunk_ticks=4)
    _feed(recorder, range(6), np.random.default_rng(3))
    zeros = np.zeros((3, 2))
    truth = TruthState(zeros, np.zeros(3), zeros, np.zeros(3), zeros)
    with pytest.raises(KeyboardInterrupt):
        recorder.record(0.3, truth, [_Interrupted()] * 3, np.zeros((1, 2)))
    trajectory = recorder.trajectory()  # what an interrupted run writes
    assert len(trajectory.t) == 6 and trajectory.estimate.shape == (6, 3, 3)


def test_array_records_give_the_mode_codes_and_log_of_per_robot_records():
    """Modes passed as codes (two batches joined, names repeated across them, an entry no row
    uses) are coded in the order the names first appear, as record() codes them."""
    from lfbullet.agents.batched import ModeRows

    rng = np.random.default_rng(3)
    per_robot, arrays = Recorder(4), Recorder(4)
    first = ModeRows(np.array(["b", "a", "unused"], dtype=object), np.zeros(2, dtype=np.intp))
    second = ModeRows.of(["c", "b"])
    for k in range(6):
        first = ModeRows(first.names, np.array([k % 2, 1 - k % 2]))
        modes = ModeRows.join([(np.array([0, 2]), first), (np.array([1, 3]), second)], 4)
        names = modes.tolist()
        xy, yaw = rng.normal(size=(4, 2)), rng.normal(size=4)
        truth = TruthState(xy, yaw, np.zeros((4, 2)), np.zeros(4), np.zeros((4, 2)))
        outputs = [AgentOutput(WheelCommand(0.0, 0.0), mode=m) for m in names]
        per_robot.record(0.05 * k, truth, outputs, np.zeros((0, 2)))
        arrays.record_arrays(
            0.05 * k, truth, np.full((4, 3), np.nan), np.zeros((4, 2)), modes, np.zeros((0, 2))
        )
    a, b = per_robot.trajectory(), arrays.trajectory()
    assert list(a.modes) == list(b.modes) and a.modes[0] == ["b", "c", "a", "b"]
    assert a.modes._names == b.modes._names == ["b", "c", "a"]  # noqa: SLF001 - the coding
    assert np.array_equal(a.modes._codes, b.modes._codes)  # noqa: SLF001
