"""The tuning loop: the EPFL DIS course PSO, noise-resistant, checkpointed every iteration.

The swarm is :class:`lfbullet.pso.swarm.Swarm` with the course's update (Pugh, Zhang &
Martinoli 2005, "Particle swarm optimization for unsupervised robotic learning", IEEE SIS):

    v ← w·v + c_p·r1·(p − x) + c_n·r2·(n − x),   x ← x + v   (w = 0.6, c_p = c_n = 2)

over a ring neighbourhood, positions clipped to the box, initial velocities uniform in
±VMAX·(upper − lower) and never clamped afterwards; fitness is maximised (the swarm minimises
−fitness). With noise resistance every personal best is re-evaluated each iteration and its
value is the running mean of all its evaluations, f̄ ← (n f̄ + f)/(n + 1); the order within an
iteration is move, re-evaluate the personal bests, evaluate the new positions, update. Plain
PSO runs twice the iterations (course ITS_COEFF), so both spend n + 2·n·iterations evaluations.

Each round ends with an atomic checkpoint (``checkpoint.json``: the swarm's arrays, personal
best counts, RNG state, history), so a resumed run continues to the very result an
uninterrupted one reaches. Every simulation gets a fresh seed (and, with ``spawn: random``, a
fresh start) from the tuner's one RNG, so the whole run depends only on the tuning seed.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np

from lfbullet.pso.swarm import Swarm
from lfbullet.system.parallel import Backend, TaskFailure, evaluate
from lfbullet.system.progress import ProgressLine, clock
from lfbullet.tuning.checkpoint import TuningState, load_checkpoint, save_checkpoint, total_rounds
from lfbullet.tuning.encode import Evaluation, random_spawn, run_evaluation, split_role
from lfbullet.tuning.spec import Tuning
from lfbullet.world import WorldSpec

SEED_LIMIT = 2**30
"""Tuning draws its simulation seeds below this; held-back test seeds are at or above it."""


@dataclass(frozen=True, slots=True)
class CourseVariant:
    """The DIS course update as a swarm variant: constant (w, c_p, c_n), no velocity clamp."""

    inertia: float
    personal: float
    neighbourhood: float
    vmax_frac: float | None = None
    gaussian: bool = False
    reinit: None = None
    time_varying: ClassVar[bool] = False

    def coefficients(self, s: float) -> tuple[float, float, float]:
        return self.inertia, self.personal, self.neighbourhood


def make_swarm(tuning: Tuning) -> Swarm:
    """The swarm at its start: positions random in the box or around the hand-tuned values."""
    spec, pso = tuning.spec, tuning.spec.pso
    lower, upper = tuning.box()
    rng = np.random.default_rng(spec.seed)
    swarm = Swarm(
        CourseVariant(pso.inertia, pso.personal_weight, pso.neighbourhood_weight),
        lower,
        upper,
        spec.particles,
        rng,
        budget=total_rounds(tuning),
        topology="ring",
        neighbours=min(pso.neighbours, (spec.particles - 1) // 2) or 1,
        noise_resistant=spec.noise_resistant,
    )
    width = upper - lower
    if spec.initial == "hand_tuned":
        hand = tuning.hand_tuned()
        spread = spec.initial_spread * width
        swarm.x[:] = np.clip(hand + rng.uniform(-1.0, 1.0, swarm.x.shape) * spread, lower, upper)
        swarm.x[0] = hand
    swarm.v[:] = rng.uniform(-1.0, 1.0, swarm.v.shape) * pso.initial_velocity * width
    return swarm


def pbest_spread(swarm: Swarm) -> float:
    """Mean distance of the personal bests to their centroid over the box diagonal.

    The convergence measure of the course PSO: with w = 0.6 and c_p + c_n = 4 the particles
    themselves never settle (the update is just outside its second-moment stable region,
    c_p + c_n < 24(1 − w²)/(7 − 5w) = 3.84; Poli 2009, "Mean and variance of the sampling
    distribution of particle swarm optimizers during stagnation", IEEE TEC), but the personal
    bests they leave behind close in on one point."""
    centred = swarm.pbest - swarm.pbest.mean(axis=0)
    diagonal = float(np.linalg.norm(swarm.upper - swarm.lower))
    return float(np.linalg.norm(centred, axis=1).mean()) / diagonal


@dataclass(frozen=True)
class Plan:
    """How a tuning's candidates become simulations (fixed for the whole run)."""

    world: WorldSpec
    roles: tuple[str | None, ...]
    """Heterogeneous: one role per robot slot; homogeneous: (None,)."""
    robots: tuple[tuple[int, ...], ...]
    per_robot: bool


def make_plan(tuning: Tuning) -> Plan:
    spec, world = tuning.spec, tuning.world
    if spec.strategy == "individual_heterogeneous":
        (role,) = tuning.tuned_roles
        split, roles, indices = split_role(world, role)
        return Plan(split, roles, tuple((i,) for i in indices), True)
    tuned = tuple(i for i, r in enumerate(world.robots) if r.role in tuning.tuned_roles)
    return Plan(world, (None,), (tuned,), False)


def evaluate_positions(
    tuning: Tuning,
    plan: Plan,
    positions: np.ndarray,
    runs: int,
    rng: np.random.Generator,
    backend: Backend,
    workers: int | None,
    progress: str | None = None,
    failures: list[TaskFailure] | None = None,
) -> tuple[np.ndarray, int]:
    """Mean fitness of each row of ``positions`` over ``runs`` simulations each, and the number
    of simulations. Heterogeneous: each simulation carries as many rows as the role has robots
    (the last one padded with repeats whose values are dropped). A failed simulation scores
    −inf for its rows and is appended to ``failures``."""
    m, slots = len(positions), len(plan.roles)
    groups = math.ceil(m / slots)
    rows = np.resize(np.arange(m), groups * slots).reshape(groups, slots)
    tasks = []
    for _ in range(runs):
        for group in rows:
            world = plan.world
            if tuning.spec.spawn == "random":
                world = random_spawn(world, rng)
            seed = int(rng.integers(SEED_LIMIT))
            world = dataclasses.replace(world, seed=seed)
            label = f"seed {seed}, " + "; ".join(_show(positions[i]) for i in group)
            tasks.append(
                Evaluation(
                    world,
                    tuning.dimensions,
                    positions[group].copy(),
                    plan.roles,
                    plan.robots,
                    tuning.spec.fitness,
                    plan.per_robot,
                    label,
                )
            )
    results = evaluate(
        run_evaluation,
        tasks,
        backend=backend,
        workers=workers,
        progress=progress,
        errors="return",
        describe=lambda t: t.label,
    )
    total = np.zeros(m)
    for k, result in enumerate(results):
        group = rows[k % groups]
        if isinstance(result, TaskFailure):
            if failures is not None:
                failures.append(result)
            values = np.full(slots, -np.inf)
        else:
            values = np.resize(np.asarray(result, dtype=float), slots)
        first = {int(i): j for j, i in reversed(list(enumerate(group)))}
        for i, j in first.items():
            total[i] += values[j]
    return total / runs, len(tasks)


def _show(vector: np.ndarray) -> str:
    return "[" + ", ".join(f"{v:.4g}" for v in vector) + "]"


class TuningFailed(RuntimeError):
    """Every simulation of a round failed (or the result is not a number): nothing was learnt,
    no tuned file is written; ``str()`` is one line."""


@dataclass(frozen=True)
class TuningOutcome:
    vector: np.ndarray
    fitness: float
    """Mean fitness of ``vector`` over the final selection runs (or its swarm value)."""
    state: TuningState
    finished: bool


def run_tuning(
    tuning: Tuning,
    out: Path,
    backend: Backend = "process",
    workers: int | None = None,
    resume: bool = False,
    stop: Callable[[], bool] = lambda: False,
    line: ProgressLine | None = None,
) -> TuningOutcome:
    """Run (or resume) the tuning, checkpointing into ``out`` after every round; ``stop()`` is
    asked after each checkpoint (Ctrl-C: stop cleanly, resumable)."""
    spec = tuning.spec
    swarm = make_swarm(tuning)
    plan = make_plan(tuning)
    state = load_checkpoint(out, tuning, swarm) if resume else TuningState()
    rounds = total_rounds(tuning)
    failures: list[TaskFailure] = []
    status = _Status(tuning, state, line or ProgressLine())
    while state.round < rounds:
        positions = swarm.ask()
        status.begin(len(positions))
        fitness, sims = evaluate_positions(
            tuning,
            plan,
            positions,
            spec.runs_per_evaluation,
            swarm.rng,
            backend,
            workers,
            progress=status.runs if status.line.enabled else None,
            failures=failures,
        )
        if sims and len(failures) >= sims:  # nothing was learnt: stop before the checkpoint
            _log_failures(out, failures)
            status.line.close()
            raise TuningFailed(
                f"every one of the {sims} simulations of iteration {state.round} failed "
                f"({failures[0].error}); see {out / 'failures.txt'}; no tuned file written"
            )
        swarm.tell(-fitness)
        state.round += 1
        state.evaluations += len(positions)
        state.simulations += sims
        state.history.append(float(-swarm.gbest_f))
        state.round_best.append(float(np.max(fitness[: swarm.n])))
        state.pbest_spread.append(pbest_spread(swarm))
        state.failures += len(failures)
        _log_failures(out, failures)
        failures.clear()
        save_checkpoint(out, tuning, swarm, state)
        status.end()
        if state.round < rounds and stop():
            status.line.close()
            return TuningOutcome(swarm.gbest.copy(), state.history[-1], state, False)
    status.line.close()
    if state.final is None:
        vector, value = _select(tuning, plan, swarm, backend, workers, failures)
        _log_failures(out, failures)
        if not math.isfinite(value):
            raise TuningFailed(
                f"the result's fitness is {value} (its simulations failed; see "
                f"{out / 'failures.txt'}); no tuned file written"
            )
        state.final = {"vector": vector.tolist(), "fitness": value}
        save_checkpoint(out, tuning, swarm, state)
    return TuningOutcome(np.array(state.final["vector"]), state.final["fitness"], state, True)


class _Status:
    """``avoidance: iteration 3/20, runs 12/40, best 0.4123, 5.20 evaluations/s, ETA 4:10``
    (iteration 0 is the initial swarm)."""

    def __init__(self, tuning: Tuning, state: TuningState, line: ProgressLine) -> None:
        self.tuning, self.state, self.line = tuning, state, line
        self.rounds, self.budget = total_rounds(tuning), _budget(tuning)
        self.started, self.done_at_start, self.asked = time.perf_counter(), state.evaluations, 0

    def begin(self, asked: int) -> None:
        self.asked = asked

    def runs(self, done: int, total: int) -> None:
        """During an iteration: ``done`` of its ``total`` simulations have finished."""
        self._show(
            self.state.round, self.state.evaluations + self.asked * done / total, done, total
        )

    def end(self) -> None:
        """After an iteration's checkpoint."""
        self._show(self.state.round - 1, self.state.evaluations, 1, 1)

    def _show(self, iteration: int, evaluations: float, done: int, total: int) -> None:
        state = self.state
        rate = (evaluations - self.done_at_start) / max(time.perf_counter() - self.started, 1e-9)
        eta = (self.budget - evaluations) / rate if rate > 0 else float("inf")
        best = f"{state.history[-1]:.4f}" if state.history else "-"
        self.line.show(
            f"{self.tuning.spec.name}: iteration {iteration}/{self.rounds - 1}, runs {done}/"
            f"{total}, best {best}, {rate:.2f} evaluations/s, ETA {clock(eta)}",
            force=done == total,
        )


def _budget(tuning: Tuning) -> int:
    n = tuning.spec.particles
    extra = (total_rounds(tuning) - 1) * n * (2 if tuning.spec.noise_resistant else 1)
    return n + extra


def _select(tuning, plan, swarm, backend, workers, failures) -> tuple[np.ndarray, float]:
    """Course SELECT: the personal best with the best mean over ``final_runs`` new runs."""
    runs = tuning.spec.final_runs
    if runs == 0:
        return swarm.gbest.copy(), float(-swarm.gbest_f)
    fitness, _ = evaluate_positions(
        tuning, plan, swarm.pbest, runs, swarm.rng, backend, workers, failures=failures
    )
    best = int(np.argmax(fitness))
    return swarm.pbest[best].copy(), float(fitness[best])


def _log_failures(out: Path, failures: list[TaskFailure]) -> None:
    if not failures:
        return
    with open(out / "failures.txt", "a", encoding="utf-8") as f:
        for failure in failures:
            f.write(f"{failure}\n{failure.traceback}\n")
