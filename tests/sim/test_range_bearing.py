"""The range-and-bearing radio sensor against known geometry, its noise and its streams."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lfbullet.core.rng import RngBank
from lfbullet.sim.interface import TruthState
from lfbullet.sim.range_bearing import RangeBearingSensor
from tests.helpers import world


def _world(range_noise: float = 0.0, bearing_noise: float = 0.0, drop: float = 0.0) -> str:
    return f"""
name: rab
arena: {{size: [6.0, 6.0]}}
robots:
  - {{name: a, role: scout, pose: [0.0, 0.0, 0.0]}}
  - {{name: b, role: scout, pose: [1.0, 0.0, 0.0]}}
  - {{name: c, role: deaf, pose: [0.0, 0.5, 0.0]}}
  - {{name: d, role: scout, pose: [2.5, 2.5, 0.0]}}
agents:
  scout: {{stack: braitenberg}}
  deaf: {{stack: braitenberg}}
sensors:
  scout:
    range_bearing: {{range_m: 2.0, range_noise: {range_noise}, bearing_noise_std: {bearing_noise},
                     drop_prob: {drop}}}
"""


def _truth(xy: list[list[float]], yaw: list[float]) -> TruthState:
    n = len(xy)
    return TruthState(
        xy=np.array(xy, dtype=float),
        yaw=np.array(yaw, dtype=float),
        velocity=np.zeros((n, 2)),
        yaw_rate=np.zeros(n),
        wheel_angles=np.zeros((n, 2)),
    )


XY = [[0.0, 0.0], [1.0, 0.0], [0.0, 0.5], [2.5, 2.5]]


def test_exact_ranges_and_bearings_within_range_only() -> None:
    sensor = RangeBearingSensor(world(_world()), RngBank(0))
    heard = sensor.read(_truth(XY, [math.pi / 2, math.pi, 0.0, 0.0]))
    a = {p.id: p for p in heard[0]}
    assert set(a) == {"b", "c"}  # d is 3.5 m away; a never hears itself
    # a faces north: b (east, 1 m) is at -pi/2, c (north, 0.5 m) straight ahead
    assert a["b"].range_m == pytest.approx(1.0) and a["b"].bearing == pytest.approx(-math.pi / 2)
    assert a["c"].range_m == pytest.approx(0.5) and a["c"].bearing == pytest.approx(0.0)
    b = {p.id: p for p in heard[1]}
    assert b["a"].bearing == pytest.approx(0.0)  # b faces west, towards a
    assert b["c"].bearing == pytest.approx(-math.atan2(0.5, 1.0))
    assert heard[2] == ()  # c has no sensor fitted (its pings are still heard)
    assert [p.id for p in heard[3]] == []  # d is out of everyone's range


def test_noise_is_relative_in_range_and_gaussian_in_bearing() -> None:
    sensor = RangeBearingSensor(world(_world(range_noise=0.1, bearing_noise=0.05)), RngBank(3))
    truth = _truth(XY, [0.0, 0.0, 0.0, 0.0])
    ranges, bearings = [], []
    for _ in range(3000):
        b = next(p for p in sensor.read(truth)[0] if p.id == "b")
        ranges.append(b.range_m)
        bearings.append(b.bearing)
    assert np.mean(ranges) == pytest.approx(1.0, abs=0.01)
    assert np.std(ranges) == pytest.approx(0.1, rel=0.08)
    assert np.mean(bearings) == pytest.approx(0.0, abs=0.005)
    assert np.std(bearings) == pytest.approx(0.05, rel=0.08)


def test_drop_probability() -> None:
    sensor = RangeBearingSensor(world(_world(drop=0.3)), RngBank(1))
    truth = _truth(XY, [0.0] * 4)
    counts = [len(sensor.read(truth)[0]) for _ in range(2000)]
    assert np.mean(counts) / 2 == pytest.approx(0.7, abs=0.03)


def test_seeded_per_robot_and_independent_of_where_others_are() -> None:
    spec = world(_world(range_noise=0.1, bearing_noise=0.05))
    near = _truth(XY, [0.0] * 4)
    far = _truth([XY[0], XY[1], XY[2], [-2.9, -2.9]], [0.0] * 4)
    first = [RangeBearingSensor(spec, RngBank(7)).read(near) for _ in range(2)]
    assert first[0] == first[1]
    moved = RangeBearingSensor(spec, RngBank(7)).read(far)
    assert moved[0] == first[0][0]  # a's readings of b and c do not depend on where d is
    other_seed = RangeBearingSensor(spec, RngBank(8)).read(near)
    assert other_seed[0] != first[0][0]


def test_radio_blackout_silences_a_robot_and_deafens_it() -> None:
    from lfbullet.simulation.loop import Simulation
    from tests.helpers import run_ticks

    text = _world().replace("stack: braitenberg", "stack: test_constant_wheels")
    text += "faults:\n  - {kind: radio_blackout, robot: b, start_s: 0.1, end_s: 0.3}\n"
    sim = Simulation(world(text))
    try:
        run_ticks(sim, 8)
    finally:
        sim.close()
    a, b = sim.agents[0].seen, sim.agents[1].seen
    heard_by_a = [{p.id for p in obs.range_bearing} for obs in a]
    assert heard_by_a[0] == {"b", "c"} and heard_by_a[7] == {"b", "c"}
    assert all(ids == {"c"} for ids in heard_by_a[2:6])  # t = 0.1 .. 0.25 s
    assert all(obs.range_bearing == () for obs in b[2:6]) and b[7].range_bearing != ()
