"""Swarm core and variants: convergence, schedules, re-initialisation, ask/tell, bounds, memory."""

from __future__ import annotations

import tracemalloc

import numpy as np
import pytest

from lfbullet.pso.swarm import Swarm
from lfbullet.pso.variants import (
    DPSO,
    GPSO,
    OPSO,
    Constriction,
    GaussianInertia,
    Reinit,
    constriction_factor,
    inertia_weight,
)


def sphere(x: np.ndarray) -> np.ndarray:
    return (x * x).sum(axis=1)


def make(variant, d=10, n=40, seed=0, **kw) -> Swarm:
    lo = np.full(d, -5.12)
    return Swarm(variant, lo, -lo, n, np.random.default_rng(seed), **kw)


# Budgets (ask/tell rounds, 40 particles, 10-D Sphere on [-5.12, 5.12]^10): about twice the
# rounds seeds 0-9 needed to pass 1e-6 (GPSO-ring 250, DPSO 350, DPSO-ring 450, constriction 150,
# constriction-ring 300). GPSO with a global best collapses early (9 of 10 seeds stall between
# 1e-5 and 0.2, whatever the budget), so GPSO is tested on the ring.
CONVERGING = [
    ("gpso-ring", GPSO(), "ring", 500),
    ("gpso-inertia", GaussianInertia(), "global", 700),
    ("dpso", DPSO(), "global", 700),
    ("dpso-ring", DPSO(), "ring", 900),
    ("constriction", Constriction(), "global", 300),
    ("constriction-ring", Constriction(), "ring", 600),
]


@pytest.mark.parametrize("name,variant,topology,budget", CONVERGING, ids=[c[0] for c in CONVERGING])
@pytest.mark.parametrize("seed", [0, 1])
def test_variant_reaches_sphere_1e6(name, variant, topology, budget, seed):
    swarm = make(variant, seed=seed, budget=budget, topology=topology)
    assert swarm.step(budget, sphere).best_value < 1e-6


def test_opso_floor_is_set_by_velocity_clamp():
    """OPSO (w = 1) never contracts below the clamp: its best value scales with vmax²."""
    best = {}
    for frac in (0.01, 0.001):
        swarm = make(OPSO(vmax_frac=frac), budget=1500)
        best[frac] = swarm.step(1500, sphere).best_value
    assert best[0.001] < 1e-3 < best[0.01] < 1.0
    assert best[0.001] < best[0.01] / 20


def test_dpso_schedule_endpoints():
    dpso = DPSO()
    assert dpso.coefficients(0.0) == pytest.approx((0.9, 2.5, 0.5))
    assert dpso.coefficients(1.0) == pytest.approx((0.4, 0.5, 2.5))
    for schedule in ("linear", "nonlinear"):
        w = [inertia_weight(s, schedule=schedule) for s in np.linspace(0, 1, 11)]
        assert w[0] == pytest.approx(0.9) and w[-1] == pytest.approx(0.4)
        assert np.all(np.diff(w) < 0)
    # The nonlinear schedule stays higher early (exponent > 1 bends it below the line later).
    assert inertia_weight(0.5, schedule="nonlinear") < inertia_weight(0.5)


def test_dpso_swarm_reaches_end_of_schedule_at_budget():
    swarm = make(DPSO(reinit=None), d=2, n=10, budget=20)
    swarm.step(21, sphere)  # round 0 evaluates, rounds 1..20 move with s = 0/20 .. 19/20
    assert swarm.iteration == 20
    assert swarm.variant.coefficients(swarm.iteration / swarm.budget) == pytest.approx(
        (0.4, 0.5, 2.5)
    )


def test_constriction_factor():
    assert constriction_factor(2.05, 2.05) == pytest.approx(0.729844, abs=1e-6)
    a, b1, b2 = Constriction(k_on_old_velocity_only=True).coefficients(0.3)
    assert (round(a, 6), b1, b2) == (0.729844, 2.05, 2.05)
    with pytest.raises(ValueError):
        constriction_factor(2.0, 2.0)


def test_reinit_never_moves_best_particle():
    """Re-initialise everyone else every round: the best pbest survives and never worsens."""
    variant = DPSO(reinit=Reinit(fraction=1.0, stagnation_iters=1, tol=1e9, on_change=False))
    swarm = make(variant, d=4, n=12, budget=200)
    swarm.step(2, sphere)  # round 0 sets the stagnation reference, round 1 stagnates
    last = swarm.gbest_f
    for _ in range(60):
        i, p_i, f_i = swarm.gbest_index, swarm.pbest[swarm.gbest_index].copy(), swarm.gbest_f
        before = swarm.reinits
        rows = swarm.ask()
        assert swarm.reinits == before + 1
        others = np.arange(swarm.n) != i
        assert np.array_equal(swarm.pbest[i], p_i) and swarm.pbest_f[i] == f_i
        assert np.all(np.isinf(swarm.pbest_f[others]))
        assert np.array_equal(swarm.pbest[others], swarm.x[others])
        swarm.tell(sphere(rows))
        assert swarm.gbest_f <= last
        last = swarm.gbest_f


def test_landscape_change_is_detected_and_answered():
    swarm = make(DPSO(), d=2, n=20, budget=300)
    swarm.step(100, sphere)
    assert swarm.changes == 0
    shifted = lambda x: sphere(x - 2.0)  # noqa: E731
    stats = swarm.step(200, shifted)
    assert stats.changes >= 1 and stats.reinits >= 1
    assert np.allclose(stats.best_position, 2.0, atol=1e-3)


@pytest.mark.parametrize(
    "variant,kw",
    [
        (DPSO(), {}),
        (GPSO(), {"topology": "ring"}),
        (Constriction(), {"noise_resistant": True, "bounds": "reflect"}),
    ],
)
def test_ask_tell_equals_step(variant, kw):
    rng_noise = np.random.default_rng(5)
    noisy = lambda x: sphere(x) + 0.01 * rng_noise.standard_normal(len(x))  # noqa: E731
    a = make(variant, seed=3, budget=100, **kw)
    stats = a.step(80, noisy)
    rng_noise = np.random.default_rng(5)
    b = make(variant, seed=3, budget=100, **kw)
    for _ in range(80):
        rows = b.ask()
        b.tell(noisy(rows))
    assert np.array_equal(a.x, b.x) and np.array_equal(a.pbest, b.pbest)
    assert stats.best_value == b.gbest_f and stats.evaluations == b.evaluations


@pytest.mark.parametrize("policy", ["clip", "reflect"])
@pytest.mark.parametrize("variant", [OPSO(), GPSO(), DPSO()], ids=["opso", "gpso", "dpso"])
def test_positions_stay_in_bounds(policy, variant):
    lo, hi = np.array([-1.0, 0.0, 2.0]), np.array([1.0, 0.5, 9.0])
    swarm = Swarm(variant, lo, hi, 25, np.random.default_rng(2), bounds=policy, budget=200)
    outside = lambda x: ((x - 20.0) ** 2).sum(axis=1)  # noqa: E731  optimum far outside the box
    for _ in range(200):
        rows = swarm.ask()
        assert np.all(rows >= lo) and np.all(rows <= hi)
        swarm.tell(outside(rows))
    assert np.allclose(swarm.gbest, hi, atol=0.05)


def test_set_bounds_reuses_arrays_and_reevaluates():
    swarm = make(Constriction(), d=2, n=10, budget=100)
    swarm.step(30, sphere)
    ids = (id(swarm.x), id(swarm.pbest), id(swarm.lower))
    swarm.set_bounds(np.array([1.0, 1.0]), np.array([3.0, 3.0]))
    assert (id(swarm.x), id(swarm.pbest), id(swarm.lower)) == ids
    assert np.all(swarm.pbest >= 1.0) and np.all(swarm.x <= 3.0)
    assert len(swarm.ask()) == 2 * swarm.n  # stale pbests re-evaluated
    swarm.tell(sphere(swarm._eval[: 2 * swarm.n]))
    assert swarm.gbest_f == pytest.approx(sphere(swarm.gbest[None])[0])
    assert len(swarm.ask()) == swarm.n


def test_noise_resistant_pbest_is_running_mean():
    swarm = make(Constriction(), d=2, n=6, budget=50, noise_resistant=True)
    calls = iter(range(100))
    rising = lambda x: np.full(len(x), float(next(calls)))  # noqa: E731  never improves
    swarm.step(6, rising)
    assert np.allclose(swarm.pbest_f, np.mean(np.arange(6)))


def test_ring_neighbourhood_best_is_min_of_three():
    swarm = make(Constriction(), d=3, n=9, topology="ring", budget=50)
    swarm.step(7, sphere)
    for i in range(swarm.n):
        nb = [(i - 1) % swarm.n, i, (i + 1) % swarm.n]
        k = nb[int(np.argmin(swarm.pbest_f[nb]))]
        assert np.array_equal(swarm.nbest[i], swarm.pbest[k])


@pytest.mark.parametrize(
    "variant,kw",
    [
        (DPSO(reinit=Reinit(stagnation_iters=3)), {"topology": "ring", "bounds": "reflect"}),
        (GPSO(), {"noise_resistant": True}),
        (OPSO(), {}),
    ],
    ids=["dpso", "gpso", "opso"],
)
def test_memory_does_not_grow(variant, kw):
    swarm = make(variant, d=2, n=30, budget=5000, **kw)
    swarm.step(200, sphere)
    tracemalloc.start()
    swarm.step(10, sphere)
    start, _ = tracemalloc.get_traced_memory()
    swarm.step(5000, sphere)
    end, _ = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert end - start < 2048


def test_bad_tell_shape_rejected():
    swarm = make(OPSO(), d=2, n=5)
    swarm.ask()
    with pytest.raises(ValueError):
        swarm.tell(np.zeros(4))


def test_gaussian_inertia_keeps_moving_where_krohling_stalls():
    """With every particle on its personal and global best (p = g = x) Krohling's update is
    exactly zero; the inertia term of the Gaussian swarm with inertia carries the particles on."""
    moved = {}
    for name, variant in (("krohling", GPSO()), ("inertia", GaussianInertia())):
        swarm = make(variant, d=2, n=5, budget=100)
        swarm.step(1, lambda x: np.zeros(len(x)))  # a flat landscape: bests stay put
        swarm.pbest[:] = swarm.x
        swarm.gbest[:] = swarm.x[0]
        swarm._attractor[:] = swarm.x
        before = swarm.x.copy()
        swarm.ask()
        moved[name] = float(np.abs(swarm.x - before).max())
    assert moved["krohling"] == 0.0
    assert moved["inertia"] > 0.0


def test_gaussian_inertia_weight_falls_linearly():
    v = GaussianInertia()
    assert v.coefficients(0.0) == pytest.approx((0.9, 1.0, 1.0))
    assert v.coefficients(0.5) == pytest.approx((0.65, 1.0, 1.0))
    assert v.coefficients(1.0) == pytest.approx((0.4, 1.0, 1.0))
