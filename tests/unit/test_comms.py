"""Radio: next-tick delivery, latency in ticks, range and drop probability."""

from __future__ import annotations

import numpy as np

from lfbullet.comms import Radio
from lfbullet.world.spec import RadioSpec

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
