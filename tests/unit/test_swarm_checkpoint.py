"""Swarm.state() / restore(): a swarm rebuilt from a JSON round trip continues identically."""

from __future__ import annotations

import json

import numpy as np
import pytest

from lfbullet.pso.swarm import Swarm
from lfbullet.pso.variants import DPSO, OPSO


def _swarm(variant, seed: int, topology: str, noise: bool) -> Swarm:
    return Swarm(
        variant,
        -np.ones(3),
        np.ones(3),
        6,
        np.random.default_rng(seed),
        budget=20,
        topology=topology,
        noise_resistant=noise,
    )


@pytest.mark.parametrize(
    ("variant", "topology", "noise"),
    [(OPSO(), "ring", True), (DPSO(), "global", False)],
)
def test_restored_swarm_continues_exactly(variant, topology, noise):
    noise_rng = np.random.default_rng(9)

    def fitness(x):  # a noisy sphere: the running means of the pbests matter
        return (x * x).sum(axis=1) + 0.01 * noise_rng.standard_normal(len(x))

    first = _swarm(variant, 4, topology, noise)
    first.step(5, fitness)
    saved = json.loads(json.dumps(first.state()))
    noise_state = noise_rng.bit_generator.state
    first.step(7, fitness)
    second = _swarm(variant, 123, topology, noise)  # a different seed: restore() must replace it
    second.restore(saved)
    noise_rng.bit_generator.state = noise_state
    second.step(7, fitness)
    for name in ("x", "v", "pbest", "pbest_f", "gbest"):
        np.testing.assert_array_equal(getattr(first, name), getattr(second, name))
    for name in ("gbest_f", "iteration", "evaluations", "rounds"):
        assert getattr(first, name) == getattr(second, name)


def test_state_refuses_a_half_done_round():
    swarm = _swarm(OPSO(), 0, "global", False)
    swarm.ask()
    with pytest.raises(RuntimeError, match="between ask"):
        swarm.state()
