"""Radio: next-tick delivery, latency in ticks, range and drop probability."""

from __future__ import annotations

import numpy as np
import pytest

from lfbullet.sim import radio as comms
from lfbullet.sim.radio import Radio
from lfbullet.world.sensor_spec import RadioSpec

NAMES = ["a", "b", "c"]
POSITIONS = np.array([[0.0, 0.0], [0.5, 0.0], [5.0, 0.0]])


def test_delivered_next_tick_within_range_only():
    radio = Radio(RadioSpec(range_m=1.0), NAMES, 0.05, np.random.default_rng(0))
    radio.send(0, 0.0, 0, {"v": 1}, POSITIONS)
    assert radio.deliver(0) == [(), (), ()]
    inbox = radio.deliver(1)
    assert [len(box) for box in inbox] == [0, 1, 0]
    assert inbox[1][0].sender == "a" and inbox[1][0].payload == {"v": 1}


def test_latency_rounds_up_to_ticks():
    radio = Radio(RadioSpec(latency_s=0.12), NAMES, 0.05, np.random.default_rng(0))
    radio.send(0, 0.0, 1, {}, POSITIONS)
    assert [len(b) for b in radio.deliver(2)] == [0, 0, 0]
    assert [len(b) for b in radio.deliver(3)] == [1, 0, 1]


def test_drop_probability_is_respected():
    radio = Radio(RadioSpec(drop_prob=0.3), NAMES, 0.05, np.random.default_rng(1))
    for tick in range(2000):
        radio.send(tick, 0.0, 0, {}, POSITIONS)
    assert abs(radio.dropped / radio.sent - 0.3) < 0.03


@pytest.mark.parametrize("dense_pairs", [10**9, 0])  # dense distances, then the k-d tree
def test_broadcasting_together_is_broadcasting_one_by_one(dense_pairs, monkeypatch):
    rng = np.random.default_rng(2)
    positions = rng.uniform(-2.0, 2.0, (200, 2))
    positions[7] = positions[3]  # two robots on one spot still hear each other
    names = [f"r{i}" for i in range(200)]
    spec = RadioSpec(range_m=0.5, drop_prob=0.2)
    together = Radio(spec, names, 0.05, np.random.default_rng(9))
    one_by_one = Radio(spec, names, 0.05, np.random.default_rng(9))
    senders = sorted(rng.choice(200, 120, replace=False).tolist())
    payloads = [{"i": i} for i in senders]
    for i, payload in zip(senders, payloads, strict=True):  # one sender: dense distances
        one_by_one.send(0, 0.0, i, payload, positions)
    monkeypatch.setattr(comms, "_DENSE_PAIRS", dense_pairs)
    together.send_all(0, 0.0, senders, payloads, positions)
    assert (together.sent, together.dropped) == (one_by_one.sent, one_by_one.dropped)
    assert together.sent > 500
    assert together.deliver(1) == one_by_one.deliver(1)
