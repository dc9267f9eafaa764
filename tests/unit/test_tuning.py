"""PSO tuning by simulation: improvement over the start, determinism, the fuzzy search space."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from lfbullet.control.fuzzy import FuzzyConfig, FuzzyController, repair
from lfbullet.metrics.step_response import slot_responses
from lfbullet.studies.fuzzy import (
    FOLLOWER_STARTS,
    SYMMETRIC_LOWER,
    SYMMETRIC_UPPER,
    make_problem,
    step_world,
    symmetric_fractions,
    symmetric_vector,
    tuning_scenarios,
    with_waypoint,
)
from lfbullet.tuning.problem import RoleOverride, evaluate_vectors, tune


def short(world, seconds=1.5):
    return dataclasses.replace(world, sim=dataclasses.replace(world.sim, duration_s=seconds))


def test_tuning_improves_on_its_start_and_is_deterministic():
    """A tiny DPSO budget on a 1.5 s leader step beats the untuned gains; same seed, same run."""
    problem = make_problem("leader", "proportional", (short(step_world("leader")),))
    runs = [tune(problem, 4, 2, seed=3, backend="serial") for _ in range(2)]
    first, again = runs
    assert first.best_fitness > first.start_fitness
    assert np.all(np.diff(first.history) >= 0.0)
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


def test_follower_tuning_cases_start_at_their_slot_errors():
    """Each follower tuning world puts f1 at its stated (e_x, e_y, e_θ) in the leader's frame."""
    worlds = tuning_scenarios("follower")
    assert len(worlds) == len(FOLLOWER_STARTS)
    for world, error in zip(worlds, FOLLOWER_STARTS, strict=True):
        lead, f1 = (np.array([[r.pose.x, r.pose.y, r.pose.yaw]]) for r in world.robots)
        axes = slot_responses(np.zeros(1), lead, f1, world.formation.offsets["f1"])
        got = [axes[a][1][0] for a in ("x", "y", "theta")]
        np.testing.assert_allclose(got, error, atol=1e-12)


def test_waypoint_at_distance_and_bearing():
    world = with_waypoint(step_world("leader"), 0.2, -0.5)
    start = world.robots[0].pose
    wx, wy = world.agents["leader"].params.waypoint
    assert np.hypot(wx - start.x, wy - start.y) == pytest.approx(0.2)
    assert np.arctan2(wy - start.y, wx - start.x) - start.yaw == pytest.approx(-0.5)


def test_cost_is_the_mean_over_scenarios():
    """A vector scored on two copies of one world costs what it costs on one (mean, not sum)."""
    world = short(step_world("leader"), 1.0)
    one = make_problem("leader", "proportional", (world,))
    two = make_problem("leader", "proportional", (world, world))
    gains = np.array([[2.0, 3.0]])
    np.testing.assert_allclose(
        evaluate_vectors(two, gains, backend="serial"), evaluate_vectors(one, gains, "serial")
    )


def test_overshoot_hinge_per_axis_charges_each_axis_its_own_slope():
    """An (x, y, θ) hinge slope adds up axis by axis to the one-slope cost (hinge always on)."""
    from lfbullet.simulation.loop import Simulation
    from lfbullet.tuning.problem import StepCost

    with Simulation(short(step_world("leader"), 1.0)) as sim:
        result = sim.run()

    def cost(slope):
        return StepCost("leader", free_pct=-10.0, excess_s_per_pct=slope)(result)

    base = cost(0.0)
    per_axis = [cost(tuple(float(i == k) for i in range(3))) - base for k in range(3)]
    assert min(per_axis) >= 10.0 - 1e-9  # each axis' hinge is at least its 10 % offset
    assert sum(per_axis) == pytest.approx(cost(1.0) - base)
