"""Li & Chen polynomial path: boundary conditions, fitness terms, acceptance, world mapping."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate

from lfbullet.planning.polynomial import (
    LI_CHEN_OBSTACLES,
    PAPER_A3,
    PAPER_A5,
    LiChenProblem,
    PolynomialPath,
    path_energy,
    plan,
    to_path_frame,
    waypoints,
)

coef = st.floats(-50.0, 50.0, allow_nan=False, allow_subnormal=False)


@settings(max_examples=200, deadline=None)
@given(a5=coef, a3=coef, length=st.floats(0.2, 10.0))
def test_boundary_conditions(a5, a3, length):
    path = PolynomialPath(a5, a3, length)
    ends = np.array([0.0, length])
    assert np.all(np.abs(path.y(ends)) <= 1e-12)
    assert np.all(np.abs(path.slope(ends)) <= 1e-12)
    # The expanded coefficients describe the same curve (and satisfy the BCs up to rounding).
    c = path.coefficients()
    scale = np.abs(c) @ (np.maximum(length, 1.0) ** np.arange(5, -1, -1)) + 1e-280
    x = np.linspace(0.0, length, 7)
    assert np.allclose(np.polyval(c, x), path.y(x), atol=1e-12 * scale)
    assert abs(np.polyval(c, length)) <= 1e-12 * scale
    assert abs(np.polyval(np.polyder(c), length)) <= 1e-12 * scale


def test_reduction_matches_seed_for_l4():
    a4, a2 = PolynomialPath(0.0380, 1.2917, 4.0).coefficients()[[1, 3]]
    assert a4 == pytest.approx(-6 * 0.0380 - 1.2917 / 8)
    assert a2 == pytest.approx(32 * 0.0380 - 2 * 1.2917)


def test_path_energy_matches_quadrature():
    rng = np.random.default_rng(0)
    a5, a3, length = rng.normal(size=3) + np.array([0, 0, 4])
    x, w = np.polynomial.legendre.leggauss(8)  # exact for degree 10
    xs = 0.5 * length * (x + 1.0)
    quad = 0.5 * length * (w @ PolynomialPath(a5, a3, length).y(xs) ** 2)
    assert path_energy(a5, a3, length) == pytest.approx(quad, rel=1e-12)


def test_fitness_terms_at_paper_solution():
    problem = LiChenProblem(LI_CHEN_OBSTACLES)
    fp, fc, fo = problem.terms(problem.particle(PAPER_A5, PAPER_A3))
    # F_path = ∫₀ᴸ P(x)² dx of the paper's curve (docs/algorithms.md §6.3), by adaptive quadrature
    curve = PolynomialPath(PAPER_A5, PAPER_A3, problem.length)
    energy, _ = integrate.quad(lambda x: float(curve.y(np.array([x]))[0]) ** 2, 0, problem.length)
    assert fp[0] == pytest.approx(energy, rel=1e-9)
    assert fc[0] < 1e-9  # cross points on the normal feet
    assert 0.0 < fo[0] < 0.01  # obstacles 2 and 3 sit just inside rho_eff = 0.557


def test_obstacle_term_vanishes_beyond_rho_eff():
    problem = LiChenProblem(np.array([[2.0, 1.0]]), rho_eff=0.5)
    X = np.array([[0.0, 0.0, 2.0], [0.0, 0.0, 2.6]])  # straight path, rho = 1 and > 1
    assert np.all(problem.terms(X)[2] == 0.0)
    near = LiChenProblem(np.array([[2.0, 0.25]]), rho_eff=0.5).terms(X[:1])[2]
    assert near[0] == pytest.approx(1 / 0.25 - 1 / 0.5)


@settings(max_examples=50, deadline=None)
@given(a5=st.floats(-0.2, 0.2), a3=st.floats(-3.0, 3.0))
def test_feet_are_the_nearest_path_points(a5, a3):
    problem = LiChenProblem(LI_CHEN_OBSTACLES)
    c = problem.feet(np.array([a5]), np.array([a3]))[0]
    path = PolynomialPath(a5, a3, problem.length)
    rho = np.hypot(*(LI_CHEN_OBSTACLES - np.c_[c, path.y(c)]).T)
    assert np.all(rho <= path.clearance(LI_CHEN_OBSTACLES, samples=20001) + 1e-9)


def test_paper_layout_agrees_on_the_feet():
    """The paper's particle [a5, a3, c1, c2, c3] with c on the feet scores as the reduced one."""
    rng = np.random.default_rng(1)
    ab = np.c_[rng.uniform(-0.1, 0.1, 8), rng.uniform(-2.0, 2.0, 8)]
    foot = LiChenProblem(LI_CHEN_OBSTACLES, crosspoint_power=1.0)
    layout = LiChenProblem(LI_CHEN_OBSTACLES, crosspoints="particle")
    full = np.c_[ab, foot.feet(ab[:, 0], ab[:, 1])]
    assert layout.dims == 5 and foot.dims == 2
    assert np.allclose(layout(full), foot(ab), rtol=1e-9, atol=1e-12)


def test_li_chen_acceptance():
    """Li & Chen 2005's settings (N = 20, constriction ring, 1200 iterations): all of 5 seeds."""
    problem = LiChenProblem(LI_CHEN_OBSTACLES)
    paper = problem(problem.particle(PAPER_A5, PAPER_A3))[0]
    for seed in range(5):
        path, fit = plan(problem, np.random.default_rng(seed), 1200)
        assert fit <= paper, seed
        assert path.a5 == pytest.approx(PAPER_A5, rel=0.05), seed
        assert path.a3 == pytest.approx(PAPER_A3, rel=0.05), seed
        assert np.all(path.clearance(LI_CHEN_OBSTACLES) > 0.5), seed


def test_waypoints_in_world_frame():
    path = PolynomialPath(PAPER_A5, PAPER_A3, 4.0)
    start = np.array([1.0, -2.0])
    heading = 0.7
    goal = start + 4.0 * np.array([np.cos(heading), np.sin(heading)])
    wp = waypoints(path, start, goal, spacing_m=0.05)
    assert np.allclose(wp[0], start) and np.allclose(wp[-1], goal)
    steps = np.linalg.norm(np.diff(wp, axis=0), axis=1)
    assert np.allclose(steps, steps.mean(), rtol=0.02) and steps.mean() <= 0.05
    local = to_path_frame(wp, start, goal)
    assert np.allclose(local[:, 1], path.y(local[:, 0]), atol=1e-3)
    small_goal = start + 0.25 * (goal - start)  # the same path at a quarter scale
    small = waypoints(path, start, small_goal, spacing_m=0.01, scale=0.25)
    assert np.linalg.norm(np.diff(small, axis=0), axis=1).max() <= 0.01
    back = to_path_frame(small, start, small_goal) / 0.25
    assert np.allclose(back[:, 1], path.y(back[:, 0]), atol=1e-3)
    with pytest.raises(ValueError):
        waypoints(path, start, start + 1.0)
