"""Study helpers: the Student-t interval, held-back seeds out of the tuning's range, the
noise study's spread statistics and the personal-best spread."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lfbullet.pso.swarm import Swarm
from lfbullet.studies.pso_noise import spread, spread_difference
from lfbullet.studies.statistics import interval95
from lfbullet.studies.tuning_scores import held_back_seeds
from lfbullet.tuning.run import SEED_LIMIT, CourseVariant, pbest_spread
from tests.helpers import script_main

main = script_main("study_pso_tuning")


def test_interval_is_the_student_t_half_width():
    mean, half = interval95(np.array([1.0, 2.0, 3.0]))
    assert mean == 2.0
    assert half == pytest.approx(4.302652729911275 / math.sqrt(3.0))  # t(0.975, 2) · s / √n


def test_held_back_seeds_are_never_tuning_seeds():
    seeds = held_back_seeds(10)
    assert len(set(seeds)) == 10 and min(seeds) >= SEED_LIMIT
    draws = np.random.default_rng(0).integers(SEED_LIMIT, size=10_000)  # how the tuner draws
    assert draws.max() < min(seeds)


def test_spread_is_the_mean_across_seed_sd_over_the_box_width():
    vectors = np.array([[0.0, 0.0], [1.0, 2.0]])
    sd = np.array([1.0, 2.0]) / math.sqrt(2.0)  # ddof 1 of two values: |difference| / √2
    expected = np.mean(sd / np.array([1.0, 4.0]))
    assert spread(vectors, np.zeros(2), np.array([1.0, 4.0])) == pytest.approx(expected)


def test_spread_difference_of_one_group_with_itself_is_no_evidence():
    rng = np.random.default_rng(1)
    a = rng.uniform(0.0, 1.0, (8, 3))
    test = spread_difference(a, a.copy(), np.zeros(3), np.ones(3), np.random.default_rng(2))
    assert test.difference == 0.0 and test.p_value == 1.0
    assert test.low < 0.0 < test.high


def test_spread_difference_finds_a_tight_group_against_a_wide_one():
    rng = np.random.default_rng(3)
    tight = 0.5 + 0.01 * rng.standard_normal((8, 3))
    wide = rng.uniform(0.0, 1.0, (8, 3))
    test = spread_difference(tight, wide, np.zeros(3), np.ones(3), np.random.default_rng(4))
    assert test.difference < 0.0 and test.high < 0.0
    assert test.p_value < 0.01


def test_pbest_spread_is_the_mean_distance_to_the_centroid_over_the_diagonal():
    swarm = Swarm(
        CourseVariant(0.6, 2.0, 2.0), np.zeros(2), np.ones(2), 2, np.random.default_rng(0)
    )
    swarm.pbest[:] = [[0.0, 0.0], [1.0, 1.0]]
    assert pbest_spread(swarm) == pytest.approx(math.sqrt(0.5) / math.sqrt(2.0))


@pytest.mark.parametrize(
    "argv", [["--tuning-seeds", "1"], ["--noise-particles", "0"], ["--noise-duration", "0"]]
)
def test_study_rejects_a_budget_that_cannot_measure_a_spread(argv, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["--setups", "--noise", *argv])
    assert exit_info.value.code == 2
    assert argv[0] in capsys.readouterr().err
