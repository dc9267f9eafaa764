"""PSO tuning by simulation: improvement over the start, determinism, the fuzzy search space."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from lfbullet.control.fuzzy import FuzzyConfig, FuzzyController, repair
from lfbullet.studies.fuzzy import (
    SYMMETRIC_LOWER,
    SYMMETRIC_UPPER,
    make_problem,
    step_world,
    symmetric_fractions,
    symmetric_vector,
)
from lfbullet.tuning import RoleOverride, tune


def short(world, seconds=1.5):
    return dataclasses.replace(world, sim=dataclasses.replace(world.sim, duration_s=seconds))


def test_tuning_improves_on_its_start_and_is_deterministic():
    """A tiny DPSO budget on a 1.5 s leader step beats the untuned gains; same seed, same run."""
    problem = make_problem("leader", "proportional", (short(step_world("leader")),))
    runs = [tune(problem, 4, 2, seed=3, backend="serial") for _ in range(2)]
    first, again = runs
    assert first.best_cost < first.start_cost
    assert np.all(np.diff(first.history) <= 0.0)
    np.testing.assert_array_equal(first.best_vector, again.best_vector)
    np.testing.assert_array_equal(first.history, again.history)
    assert first.simulations == 4 * 3


def test_role_override_puts_the_vector_into_the_world():
    world = step_world("follower")
    vector = FuzzyConfig().vector() * 0.9
    params = RoleOverride("follower", "fuzzy")(world, vector).agents["follower"].params
    assert params.controller == "fuzzy" and params.tuned_file is None
    np.testing.assert_array_equal(params.fuzzy.params, vector)
    gains = RoleOverride("follower", "proportional")(world, np.array([3.0, 4.0]))
    assert gains.agents["follower"].params.gains.k_theta == 4.0


def test_symmetric_space_is_valid_and_odd():
    """Every point of the box is a repaired set (repair changes nothing), zero error gives zero
    rates, mirrored errors mirrored rates; the untuned layout round-trips."""
    config = FuzzyConfig()
    rng = np.random.default_rng(0)
    u = SYMMETRIC_LOWER + rng.random((20, 12)) * (SYMMETRIC_UPPER - SYMMETRIC_LOWER)
    vectors = symmetric_vector(u, config.halves)
    np.testing.assert_allclose(vectors, repair(vectors, config.halves))
    e_d, e_theta = np.array([0.0, 0.03, -0.03]), np.array([0.0, 0.4, -0.4])
    for v in vectors[:5]:
        rate_d, rate_theta = FuzzyController(config, vector=v)(e_d, e_theta)
        assert rate_d[0] == pytest.approx(0.0, abs=1e-9)
        assert rate_theta[0] == pytest.approx(0.0, abs=1e-9)
        assert rate_theta[1] == pytest.approx(-rate_theta[2], abs=1e-9)
    start = symmetric_fractions(config.vector(), config.halves)
    np.testing.assert_allclose(symmetric_vector(start, config.halves), config.vector())
