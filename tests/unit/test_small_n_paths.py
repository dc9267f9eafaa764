"""The small-team fast paths of the loop compute what the general code computes."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from lfbullet.agents.batched import ModeRows
from lfbullet.agents.budget import Budget
from lfbullet.bench.loop import bench_world
from lfbullet.core.robot_model import EPUCK
from lfbullet.core.types import AgentOutput, WheelCommand
from lfbullet.estimation.batch import BatchEkf
from lfbullet.estimation.kalman import EkfEncoderGpsParams
from lfbullet.sim import raycast
from lfbullet.sim.faults import FaultLayer
from lfbullet.sim.interface import TruthState
from lfbullet.sim.sensors import _RayGroup
from lfbullet.simulation.recorder import Recorder


def _rays(rng: np.random.Generator, m: int) -> tuple[np.ndarray, np.ndarray]:
    """Ray starts on a 0.1 m grid (on box edges) and headings with many along the axes."""
    origins = np.round(rng.uniform(-1.0, 1.0, (m, 2)), 1)
    heading = rng.uniform(-np.pi, np.pi, m)
    heading[: m // 2] = rng.choice([0.0, 0.5 * np.pi, np.pi, -0.5 * np.pi], m // 2)
    directions = np.column_stack([np.cos(heading), np.sin(heading)])
    directions[: m // 4] = np.round(directions[: m // 4])  # exact zeros: rays along an axis
    return origins, directions


def test_axis_aligned_boxes_give_what_the_rotated_frame_gives():
    """Boxes of yaw 0 skip the rotation into their frame: every (ray, box) distance is the
    one the rotation path gives (forced here by one rotated box among them)."""
    rng = np.random.default_rng(5)
    origins, directions = _rays(rng, 400)
    centres = np.round(rng.uniform(-1.0, 1.0, (6, 2)), 1)
    half = np.round(rng.uniform(0.1, 0.5, (6, 2)), 1)
    boxes = raycast.Boxes(centres, half, np.zeros(6))
    mixed = raycast.Boxes(
        np.vstack([centres, [[5.0, 5.0]]]), np.vstack([half, [[0.1, 0.1]]]), np.r_[np.zeros(6), 1.0]
    )
    o, d = origins[:, None, :], directions[:, None, :]
    aligned = raycast.ray_boxes(o, d, boxes.centres[None], boxes.half[None], boxes.yaw[None])
    rotated = raycast.ray_boxes(o, d, mixed.centres[None], mixed.half[None], mixed.yaw[None])
    assert np.isfinite(aligned).sum() > 200 and np.isinf(aligned).sum() > 200
    assert np.array_equal(aligned, rotated[:, :6])
    # A rotated box: the rays turned into its frame by hand meet it there, axis-aligned.
    yaw = 0.7
    turn = np.array([[np.cos(yaw), np.sin(yaw)], [-np.sin(yaw), np.cos(yaw)]])
    tilted = raycast.ray_boxes(
        origins, directions, np.zeros((400, 2)), np.full((400, 2), 0.3), np.full(400, yaw)
    )
    by_hand = raycast.ray_boxes(
        origins @ turn.T,
        directions @ turn.T,
        np.zeros((400, 2)),
        np.full((400, 2), 0.3),
        np.zeros(400),
    )
    assert np.isfinite(tilted).sum() > 40
    np.testing.assert_allclose(tilted, by_hand, rtol=1e-9, atol=1e-12)


def test_every_pair_cast_is_the_pair_by_pair_cast():
    """Few rays and shapes broadcast rays against shapes: the same fractions as solving the
    (ray, shape) pairs one row each, for circles, rotated and axis-aligned boxes."""
    rng = np.random.default_rng(9)
    origins, directions = _rays(rng, 60)
    lengths = rng.uniform(0.2, 1.5, 60)
    circles = raycast.Circles(rng.uniform(-1, 1, (5, 2)), rng.uniform(0.03, 0.3, 5))
    for yaw in (np.zeros(4), rng.uniform(-3, 3, 4)):
        boxes = raycast.Boxes(np.round(rng.uniform(-1, 1, (4, 2)), 1), np.full((4, 2), 0.2), yaw)
        ours = raycast._every_pair(origins, directions, lengths, circles, boxes)  # noqa: SLF001
        ray, shape = np.divmod(np.arange(60 * 5), 5)
        t_c = raycast.ray_circles(
            origins[ray], directions[ray], circles.centres[shape], circles.radii[shape]
        ).reshape(60, 5)
        ray, shape = np.divmod(np.arange(60 * 4), 4)
        t_b = raycast.ray_boxes(
            origins[ray], directions[ray], boxes.centres[shape], boxes.half[shape], yaw[shape]
        ).reshape(60, 4)
        best = np.minimum(t_c.min(axis=1), t_b.min(axis=1))
        assert (ours < 1.0).sum() > 10
        assert np.array_equal(ours, np.minimum(best / lengths, 1.0))


def test_a_world_without_faults_delivers_the_commands_as_copies():
    layer = FaultLayer(bench_world(4, 1.0))
    n = 4
    left, right = np.linspace(-9.0, 9.0, n), np.linspace(3.0, -3.0, n)
    layer.begin_tick(0.0)
    out_left, out_right = layer.wheels(left, right)
    assert np.array_equal(out_left, left) and np.array_equal(out_right, right)
    out_left[:] = 0.0
    assert left[-1] == 9.0  # the caller's array is untouched
    assert layer.can_send(0) and layer.removals() == []


def test_a_mode_name_first_used_late_gets_its_code_when_it_is_used():
    """A batch's mode names include one no row uses at first; when a row takes it later, it
    is coded then, as per-robot records code it (the recorder's code table is not frozen
    while a name of the batch is still uncoded)."""
    names = np.array(["cruise", "late", "stop"], dtype=object)
    per_robot, arrays = Recorder(2), Recorder(2)
    truth = TruthState(
        np.zeros((2, 2)), np.zeros(2), np.zeros((2, 2)), np.zeros(2), np.zeros((2, 2))
    )
    for k, rows in enumerate([[0, 0], [0, 2], [1, 0], [1, 1], [2, 0]]):
        modes = ModeRows(names, np.array(rows, dtype=np.intp))
        outputs = [AgentOutput(WheelCommand(0.0, 0.0), mode=m) for m in modes.tolist()]
        per_robot.record(0.05 * k, truth, outputs, np.zeros((0, 2)))
        arrays.record_arrays(
            0.05 * k, truth, np.full((2, 3), np.nan), np.zeros((2, 2)), modes, np.zeros((0, 2))
        )
    a, b = per_robot.trajectory(), arrays.trajectory()
    assert list(a.modes) == list(b.modes) and b.modes[2] == ["late", "cruise"]
    assert np.array_equal(a.modes._codes, b.modes._codes)  # noqa: SLF001 - the coding


def _encoder_gps_readings(
    rng: np.random.Generator, start: np.ndarray, count: int, all_fix_every: int
) -> Iterator[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Wheel ticks, ticks per revolution and GPS rows for each robot of ``start``: every
    ``all_fix_every``-th tick all rows have a fix, otherwise about half (NaN rows)."""
    n = len(start)
    ticks = np.zeros((n, 2), dtype=np.int64)
    per_rev = np.full(n, 1000)
    for k in range(count):
        ticks += rng.integers(0, 30, (n, 2))
        gps = start[:, :2] + rng.normal(0.0, 0.05, (n, 2))
        gps[rng.random(n) < (0.0 if k % all_fix_every == 0 else 0.5)] = np.nan
        yield ticks, per_rev, gps


def test_batch_ekf_rows_are_single_robot_filters_whatever_rows_have_a_fix():
    """Every row of a batch EKF is its own filter: ticks where all rows, some or none have a
    GPS fix give each row what a one-row filter fed the same readings gives, to the bit."""
    rng = np.random.default_rng(4)
    params = EkfEncoderGpsParams()
    start = rng.normal(size=(3, 3))
    team = BatchEkf(params, EPUCK, start)
    alone = [BatchEkf(params, EPUCK, start[i : i + 1]) for i in range(3)]
    for k, (ticks, per_rev, gps) in enumerate(_encoder_gps_readings(rng, start, 40, 4)):
        if k == 20:
            team.reset_rows(np.array([1]), start[1:2])
            alone[1].reset_rows(np.array([0]), start[1:2])
            ticks[1] = 0
        rows = team.update(ticks, per_rev, gps)
        for i, one in enumerate(alone):
            assert np.array_equal(
                rows[i], one.update(ticks[i : i + 1], per_rev[i : i + 1], gps[i : i + 1])[0]
            )
    assert np.array_equal(team.P[2], alone[2].P[0])


def _textbook_correct(ekf: BatchEkf, rows: np.ndarray | slice, z: np.ndarray) -> None:
    """The Joseph-form GPS update written out with fresh arrays (H picks x, y; R = σ² I)."""
    h = np.eye(3)[:2]
    p = ekf.P[rows]
    gain = p @ h.T @ np.linalg.inv(p[:, :2, :2] + ekf._gps_var * np.eye(2))
    ekf.x[rows] += np.einsum("gij,gj->gi", gain, z - ekf.x[rows, :2])
    i_kh = np.eye(3) - gain @ h
    joseph = i_kh @ p @ i_kh.transpose(0, 2, 1)
    ekf.P[rows] = joseph + ekf._gps_var * gain @ gain.transpose(0, 2, 1)


def test_batch_ekf_kept_i_kh_buffer_gives_the_textbook_update():
    """The (I - K H) rows kept between ticks (whole team) or copied (some rows) give the
    update written out with fresh arrays, bit for bit, over ticks of all, some and no fixes."""
    rng = np.random.default_rng(11)
    params = EkfEncoderGpsParams()
    start = rng.normal(size=(4, 3))
    fast, plain = BatchEkf(params, EPUCK, start), BatchEkf(params, EPUCK, start)
    plain._correct = lambda rows, z: _textbook_correct(plain, rows, z)  # type: ignore[method-assign]
    for ticks, per_rev, gps in _encoder_gps_readings(rng, start, 30, 3):
        assert np.array_equal(fast.update(ticks, per_rev, gps), plain.update(ticks, per_rev, gps))
    assert np.array_equal(fast.P, plain.P)


def test_a_whole_team_batch_is_accounted_as_its_rows_are():
    """A batch of every robot counts a tick for each (no indexing); a batch of some robots
    counts only those."""
    budget = Budget([f"r{i}" for i in range(4)])
    budget.measure_batch(np.arange(4), lambda: None)
    budget.measure_batch(np.array([1, 3]), lambda: None)
    ticks = [a.ticks for a in budget.per_agent.values()]
    assert ticks == [1, 2, 1, 2]


def test_a_ray_group_no_robot_carries_gives_read_only_zero_rows_every_tick():
    """A sensor no robot has (IR: null) reads as not scanned and zeros each tick, the same
    kept arrays (read-only, so no reader can change what the next tick hands out)."""
    group = _RayGroup([], [], [], [], [])
    empty = np.zeros(0)
    first = group.rows(3, empty.astype(bool), empty, empty.astype(bool), rays=8)
    again = group.rows(3, empty.astype(bool), empty, empty.astype(bool), rays=8)
    for a, b, shape in zip(first, again, [(3,), (3, 8), (3, 8)], strict=True):
        assert a is b and a.shape == shape and not a.any() and not a.flags.writeable
    assert first[0].dtype == bool and first[2].dtype == bool
