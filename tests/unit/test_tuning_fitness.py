"""Fitness functions on synthetic trajectories (closed forms), and every bundled tuning file
loads against its world."""

from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from lfbullet.simulation.recorder import Trajectory
from lfbullet.tuning.fitness import FITNESSES, IR_FALLOFF_M, floreano_mondada
from lfbullet.tuning.spec import load_tuning
from lfbullet.world import parse_world

ROOT = Path(__file__).resolve().parents[2]
W_MAX = 6.28

ARENA = """\
name: open
arena: {size: [4.0, 4.0], walls: true}
robots:
  - {name: a, role: wanderer, pose: [0.0, 0.0, 0.0]}
  - {name: b, role: wanderer, pose: [1.0, 1.0, 0.0]}
agents: {wanderer: {stack: braitenberg}}
"""


def run(wheels: np.ndarray, xy: np.ndarray) -> SimpleNamespace:
    """A fake run: wheels (T, N, 2) rad/s, positions (T, N, 2), all that the fitness reads."""
    t = np.arange(len(wheels)) * 0.05
    pose = np.concatenate([xy, np.zeros(xy.shape[:2] + (1,))], axis=2)
    traj = Trajectory(
        t, pose, np.full(pose.shape, np.nan), wheels, [], np.zeros((len(t), 0, 2)), ()
    )
    return SimpleNamespace(world=parse_world(ARENA), trajectory=traj)


def test_floreano_mondada_closed_forms():
    """Straight at full speed far from everything: 1; spinning on the spot: 0; straight at half
    speed: 0.5; parked next to another robot at gap g: V = 0 whatever i."""
    T = 20
    xy = np.tile(np.array([[0.0, 0.0], [1.0, 1.0]]), (T, 1, 1))
    wheels = np.zeros((T, 2, 2))
    wheels[:, 0] = [W_MAX, W_MAX]  # robot a: straight, full speed
    wheels[:, 1] = [W_MAX, -W_MAX]  # robot b: spins
    np.testing.assert_allclose(floreano_mondada(run(wheels, xy), (0, 1)), [1.0, 0.0])
    wheels[:, 0] = [0.5 * W_MAX, 0.5 * W_MAX]
    wheels[:, 1] = [0.5 * W_MAX, 0.25 * W_MAX]
    expected_b = 0.375 * (1 - math.sqrt(0.125))
    np.testing.assert_allclose(floreano_mondada(run(wheels, xy), (0, 1)), [0.5, expected_b])


def test_floreano_mondada_pays_for_the_nearest_body():
    """Robot a drives past b with a 2 cm gap between the shells half the time: (1 − i) with
    i the mean of exp(−g/0.012 m) over the ticks it is within the IR range."""
    T, gap = 40, 0.02
    xy = np.zeros((T, 2, 2))
    xy[:, 1] = [1.0, 1.0]
    xy[T // 2 :, 0] = [1.0 - 0.074 - gap, 1.0]
    wheels = np.full((T, 2, 2), W_MAX)
    value = floreano_mondada(run(wheels, xy), (0,))
    np.testing.assert_allclose(value, [1.0 - 0.5 * math.exp(-gap / IR_FALLOFF_M)], rtol=1e-9)


@pytest.mark.parametrize(
    "name", sorted(p.stem for p in (ROOT / "worlds" / "tuning").glob("*.yaml"))
)
def test_every_bundled_tuning_file_loads(name):
    tuning = load_tuning(ROOT / "worlds" / "tuning" / f"{name}.yaml")
    assert tuning.spec.fitness in FITNESSES
    lower, upper = tuning.box()
    hand = tuning.hand_tuned()
    assert np.all(lower < upper) and np.all((lower <= hand) & (hand <= upper))
