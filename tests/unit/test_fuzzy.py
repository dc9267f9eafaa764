"""Mamdani fuzzy controller: membership layout, rule signs, repair, and scikit-fuzzy agreement."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from lfbullet.bench.fuzzy import input_grid, skfuzzy_equivalent, skfuzzy_outputs
from lfbullet.control.fuzzy import (
    VECTOR_SIZE,
    FuzzyConfig,
    FuzzyController,
    default_parameters,
    memberships,
    repair,
)

CONFIG = FuzzyConfig()
HALVES = CONFIG.halves


def test_default_memberships_sum_to_one_over_each_universe():
    points = default_parameters(CONFIG.v_max, CONFIG.omega_max, CONFIG.d_scale_m).reshape(4, 7)
    for variable, half in enumerate(HALVES):
        x = np.linspace(-1.2 * half, 1.2 * half, 1001)
        mu = memberships(points[variable], x)
        np.testing.assert_allclose(mu.sum(axis=-1), 1.0, atol=1e-12)
        assert mu[0, 0] == 1.0 and mu[-1, 2] == 1.0  # shoulders hold beyond the universe


def test_omega_follows_the_sign_of_the_orientation_error():
    controller = FuzzyController()
    e_d, e_theta = np.meshgrid(np.linspace(-0.3, 0.3, 41), np.linspace(-3.1, 3.1, 41))
    _, omega = controller(e_d, e_theta)
    assert np.all(
        np.sign(omega[np.abs(e_theta) > 1e-9]) == np.sign(e_theta[np.abs(e_theta) > 1e-9])
    )
    _, omega_aligned = controller(np.linspace(-0.3, 0.3, 11), 0.0)
    np.testing.assert_allclose(omega_aligned, 0.0, atol=1e-12)


def test_speed_is_large_only_when_far_and_aligned_and_negative_on_overshoot():
    controller = FuzzyController()
    v, _ = controller([0.2, 0.2, 0.2, -0.2, 0.0], [0.0, 1.5, -1.5, 0.0, 0.0])
    far_aligned, far_turned, far_turned_other, overshoot, at_target = v
    assert far_aligned == pytest.approx(CONFIG.v_max)  # the untuned layout reaches the limit
    assert far_aligned > 5 * max(abs(far_turned), abs(far_turned_other))
    assert overshoot == pytest.approx(-CONFIG.v_max)
    assert abs(at_target) < 1e-12


def test_batch_evaluation_matches_one_by_one():
    controller = FuzzyController()
    rng = np.random.default_rng(3)
    e_d, e_theta = rng.uniform(-0.4, 0.4, 25), rng.uniform(-3.5, 3.5, 25)
    v, omega = controller(e_d, e_theta)
    singles = np.array([controller(a, b) for a, b in zip(e_d, e_theta, strict=True)])
    np.testing.assert_allclose(np.stack([v, omega], -1), singles, rtol=0, atol=1e-12)


def test_rejects_a_vector_of_the_wrong_size():
    with pytest.raises(ValueError, match="28"):
        FuzzyController(vector=np.zeros(21))


unbounded = arrays(float, VECTOR_SIZE, elements=st.floats(-10.0, 10.0, allow_nan=False))


@settings(max_examples=200, deadline=None)
@given(unbounded)
def test_repair_gives_ordered_overlapping_terms_inside_the_universe(raw):
    scaled = raw * np.repeat(HALVES, 7) / 3.0
    fixed = repair(scaled, HALVES)
    np.testing.assert_array_equal(repair(fixed, HALVES), fixed)  # a valid vector is kept
    for variable, half in enumerate(HALVES):
        a, b, c, d, e, f, g = fixed[7 * variable : 7 * variable + 7]
        gap = 0.02 * 2.0 * half
        assert -half <= min(a, b, c, d, e, f, g) and max(a, b, c, d, e, f, g) <= half
        assert a <= b and c <= d <= e and f <= g and a <= d <= g and b <= e and c <= f
        assert b - c >= gap * (1 - 1e-9) and e - f >= gap * (1 - 1e-9)
        x = np.linspace(-half, half, 2001)
        assert memberships(fixed[7 * variable : 7 * variable + 7], x).sum(axis=-1).min() > 0.0


def test_repair_works_on_a_swarm_at_once():
    rng = np.random.default_rng(0)
    swarm = rng.normal(size=(6, VECTOR_SIZE))
    fixed = repair(swarm, HALVES)
    np.testing.assert_array_equal(fixed, np.stack([repair(p, HALVES) for p in swarm]))


@pytest.mark.parametrize("case", ["default", "slow_forward", "decoupled", "tuned"])
def test_agrees_with_scikit_fuzzy_on_a_50_by_50_grid(case):
    pytest.importorskip("networkx")  # scikit-fuzzy's control module needs it
    pytest.importorskip("skfuzzy")
    config = FuzzyConfig(rules=case) if case in ("slow_forward", "decoupled") else CONFIG
    vector = None
    if case == "tuned":
        rng = np.random.default_rng(5)
        noise = rng.normal(0.0, 0.3, VECTOR_SIZE) * np.repeat(HALVES, 7)
        vector = repair(config.vector() + noise, HALVES)
    controller = FuzzyController(config, vector)
    e_d, e_theta = input_grid(controller)
    v_ref, omega_ref = skfuzzy_outputs(skfuzzy_equivalent(controller), e_d, e_theta)
    v, omega = controller(e_d, e_theta)
    assert np.abs(v).max() > 0.1 * CONFIG.v_max and np.abs(omega).max() > 0.1 * CONFIG.omega_max
    np.testing.assert_allclose(v, v_ref, rtol=0, atol=1e-6)
    np.testing.assert_allclose(omega, omega_ref, rtol=0, atol=1e-6)
    # One input at a time takes the scalar path: it must match the reference just as well.
    singles = np.array([controller(a, b) for a, b in zip(e_d, e_theta, strict=True)])
    np.testing.assert_allclose(singles, np.stack([v_ref, omega_ref], -1), rtol=0, atol=1e-6)


def test_decoupled_rules_close_the_position_error_while_turning():
    standard, decoupled = FuzzyController(), FuzzyController(FuzzyConfig(rules="decoupled"))
    e_d, e_theta = np.array([0.2, 0.2, -0.2, -0.2]), np.array([1.5, -1.5, 1.5, -1.5])
    v, omega = decoupled(e_d, e_theta)
    np.testing.assert_allclose(v, np.sign(e_d) * CONFIG.v_max, rtol=0.02)  # misaligned: ~full speed
    assert np.all(np.abs(standard(e_d, e_theta)[0]) < 0.2 * np.abs(v))
    np.testing.assert_allclose(omega, standard(e_d, e_theta)[1])  # ω rules are the same
