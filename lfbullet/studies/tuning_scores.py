"""What the PSO tuning studies share: scoring parameter sets on held-back seeds, budgets.

A held-back seed is at or above ``SEED_LIMIT``, which no tuning run ever draws, so a score on
it is out of sample. With ``spawn: random`` the seed also draws the team's start, the same
start for every parameter set scored on that seed (paired comparisons).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from lfbullet.system.parallel import Backend, evaluate
from lfbullet.tuning.encode import Evaluation, random_spawn, run_evaluation
from lfbullet.tuning.run import SEED_LIMIT
from lfbullet.tuning.spec import Tuning, check_tuning, short_world
from lfbullet.world import WorldSpec


def held_back_seeds(n: int) -> list[int]:
    """Seeds no tuning run ever draws (tuning seeds are below ``SEED_LIMIT``)."""
    return [SEED_LIMIT + k for k in range(n)]


def score(
    tuning: Tuning,
    vector: np.ndarray,
    seeds: list[int],
    world: WorldSpec | None = None,
    backend: Backend = "process",
    workers: int | None = None,
    progress: str | None = None,
) -> np.ndarray:
    """Team fitness of ``vector`` (all tuned robots run it) in ``world`` (default: the tuning's
    world) on each seed; with ``spawn: random`` the seed also draws the start."""
    world = world or tuning.world
    dims = check_tuning(tuning.spec, world)
    tuned = tuple(i for i, r in enumerate(world.robots) if r.role in tuning.tuned_roles)
    tasks = []
    for seed in seeds:
        w = dataclasses.replace(world, seed=seed)
        if tuning.spec.spawn == "random":
            w = random_spawn(w, np.random.default_rng(seed))
        tasks.append(
            Evaluation(
                w,
                dims,
                np.asarray(vector, float)[None, :],
                (None,),
                (tuned,),
                tuning.spec.fitness,
                False,
                f"seed {seed}",
            )
        )
    runs = evaluate(
        run_evaluation,
        tasks,
        backend=backend,
        workers=workers,
        progress=progress,
        describe=lambda t: t.label,
    )
    return np.array([float(r[0]) for r in runs])


def hand_vector(tuning: Tuning, world: WorldSpec | None = None) -> np.ndarray:
    """The tuned parameters' hand-tuned values in ``world`` (default: the tuning's)."""
    return np.concatenate([d.hand for d in check_tuning(tuning.spec, world or tuning.world)])


def adjusted_tuning(
    tuning: Tuning,
    *,
    particles: int | None = None,
    iterations: int | None = None,
    spawn: str | None = None,
    duration_s: float | None = None,
) -> Tuning:
    """``tuning`` with another swarm size, iteration count, spawn mode or world length (None
    keeps the file's)."""
    changes = {"particles": particles, "iterations": iterations, "spawn": spawn}
    spec = dataclasses.replace(tuning.spec, **{k: v for k, v in changes.items() if v is not None})
    world = tuning.world if duration_s is None else short_world(tuning.world, duration_s)
    return dataclasses.replace(tuning, spec=spec, world=world)
