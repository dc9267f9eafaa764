"""Study helpers: the Student-t interval, held-back seeds out of the tuning's range."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lfbullet.studies.pso_tuning import held_back_seeds, interval95
from lfbullet.tuner.run import SEED_LIMIT


def test_interval_is_the_student_t_half_width():
    mean, half = interval95(np.array([1.0, 2.0, 3.0]))
    assert mean == 2.0
    assert half == pytest.approx(4.302652729911275 / math.sqrt(3.0))  # t(0.975, 2) · s / √n


def test_held_back_seeds_are_never_tuning_seeds():
    seeds = held_back_seeds(10)
    assert len(set(seeds)) == 10 and min(seeds) >= SEED_LIMIT
    draws = np.random.default_rng(0).integers(SEED_LIMIT, size=10_000)  # how the tuner draws
    assert draws.max() < min(seeds)
