"""The batched Braitenberg stack drives exactly as its robots' own agents do (kinematic
engine: no pybullet), on the array path and the observation path, in crowded scenes."""

from __future__ import annotations

import numpy as np
import pytest

from lfbullet.control.braitenberg import (
    BraitenbergParams,
    IrRows,
    braitenberg_speeds,
    braitenberg_wheels,
)
from lfbullet.core.types import RangeScan
from lfbullet.simulation import batch_groups as batches
from lfbullet.simulation.loop import Simulation
from tests.helpers import world


def _wanderers(n: int, seed: int, blind: int = 0) -> str:
    """``n`` wanderers packed into a small walled arena with posts and a tilted wall piece;
    the last ``blind`` of them are a second role of other weights (a second batch); "blind"
    to the bias: they cruise straighter."""
    rng = np.random.default_rng(seed)
    robots = "\n".join(
        f"  - {{name: w{k}, role: {'blind' if k >= n - blind else 'wander'}, "
        f"pose: [{-0.6 + 0.2 * (k % 7):.2f}, {-0.5 + 0.2 * (k // 7):.2f}, "
        f"{rng.uniform(-3, 3):.2f}]}}"
        for k in range(n)
    )
    blind_role = "  blind: {stack: braitenberg, bias: [66.0, 66.0], divisor: 200.0}\n"
    return f"""
name: wanderers
seed: {seed}
sim: {{duration_s: 12, stop: duration, engine: kinematic}}
arena: {{size: [1.6, 1.4]}}
obstacles:
  - {{shape: box, center: [0.25, 0.1], size: [0.3, 0.06], yaw: 0.7}}
  - {{shape: cylinder, center: [-0.3, 0.3], radius: 0.06}}
  - {{shape: cylinder, center: [0.5, -0.4], radius: 0.05}}
robots:
{robots}
agents:
  wander: {{stack: braitenberg, bias: [70.0, 60.0]}}
{blind_role if blind else ""}"""


def _runs(text: str, monkeypatch) -> list:
    """(batched, arrays), (batched, observations), (robot by robot) trajectories."""
    out = []
    for team, arrays in ((2, True), (2, False), (10**9, False)):
        monkeypatch.setattr(batches, "MIN_BATCH", team)
        with Simulation(world(text)) as sim:
            assert (len(sim.batches) > 0) == (team == 2)
            assert sim.arrays == (team == 2)
            sim.arrays = arrays
            out.append(sim.run().trajectory)
    return out


@pytest.mark.parametrize(("n", "seed", "blind"), [(12, 3, 0), (10, 8, 4)])
def test_batched_wanderers_give_the_per_robot_trajectories(n, seed, blind, monkeypatch):
    first, *others = _runs(_wanderers(n, seed, blind), monkeypatch)
    moved = np.hypot(*(first.pose[-1, :, :2] - first.pose[0, :, :2]).T)
    assert moved.min() > 0.05  # every wanderer drove
    steer = np.abs(np.diff(first.wheels[:-1], axis=2))[..., 0]
    assert (steer > 0.5).any(axis=0).all()  # the IR readings steered every one of them
    for other in others:
        assert np.array_equal(first.pose, other.pose)
        assert np.array_equal(first.wheels, other.wheels)
        assert list(first.modes) == list(other.modes)
    assert set(first.modes[0]) == {"wander"}


def test_law_rows_are_the_law_scan_by_scan():
    """braitenberg_speeds over rows of scans gives each scan's braitenberg_wheels, to the bit."""
    rng = np.random.default_rng(2)
    params = BraitenbergParams(bias=(40.0, 90.0))
    ranges = rng.uniform(0.0, 0.07, (300, 8))
    hits = rng.random((300, 8)) < 0.4
    rows = braitenberg_speeds(IrRows(ranges, hits), params, 6.28)
    for k in range(300):
        scan = RangeScan(np.zeros(8), ranges[k], hits[k], 0.07, 0.04)
        command = braitenberg_wheels(scan, params, 6.28)
        assert (rows[k, 0], rows[k, 1]) == (command.left, command.right)
    assert (np.abs(rows) == 6.28).any() and (np.abs(rows) < 6.28).any()  # clipped and not


def test_rows_without_an_ir_scan_stand_still_as_the_agent_does():
    """A row whose IR reading is missing (a sensor dropout) stops, mode no_ir, as one robot's
    agent given no scan; the other rows are unaffected."""
    from lfbullet.agents.batched import BatchObservation
    from lfbullet.agents.batched_braitenberg import BraitenbergBatch

    rng = np.random.default_rng(6)
    params = BraitenbergParams()
    due = np.array([True, False, True, True, False])
    ranges, hits = rng.uniform(0.0, 0.07, (5, 8)), rng.random((5, 8)) < 0.5
    none = np.zeros((5, 0))
    obs = BatchObservation(
        0.0, 0.05, np.zeros((5, 2)), np.full(5, 1000), np.full((5, 2), np.nan), np.zeros(5, bool),
        none, none.astype(bool), np.zeros(0), None, ir_due=due, ir_ranges=ranges, ir_hits=hits,
    )  # fmt: skip

    class _Context:
        from lfbullet.core.robot_model import EPUCK as geometry

    out = BraitenbergBatch([_Context()], params).tick(obs)  # type: ignore[list-item]
    assert out.mode_names() == ["wander", "no_ir", "wander", "wander", "no_ir"]
    for k in range(5):
        if due[k]:
            scan = RangeScan(np.zeros(8), ranges[k], hits[k], 0.07, 0.04)
            command = braitenberg_wheels(scan, params, 6.28)
            assert tuple(out.wheels[k]) == (command.left, command.right)
        else:
            assert tuple(out.wheels[k]) == (0.0, 0.0)
