"""PSO tuning of controller parameters by simulation (Tutuko et al. 2019 §IV-D, Fuzzy-DPSO;
docs/architecture.md §9).

A :class:`TuningProblem` says how a parameter vector becomes a world (``encode``, e.g.
:class:`RoleOverride`: the vector replaces one role's fuzzy membership vector or proportional
gains), which scenario worlds each candidate is simulated in, and how a run is scored
(``fitness``, e.g. :meth:`StepCost.fitness`). :func:`tune` runs a swarm (DPSO by default) with
ask/tell: each iteration the candidates are repaired (the membership vector kept ordered and
overlapping), encoded, simulated through :func:`lfbullet.system.parallel.evaluate` — one task per
candidate and scenario — and the swarm is told each candidate's mean fitness over the scenarios
(several start errors at once, so a controller cannot win by fitting one case). As everywhere in
:mod:`lfbullet.tuning` the fitness is maximised: here it is minus the step cost. Every piece is a
picklable module-level object, so the process pool can run it, and the result depends only on
the seed.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from lfbullet.control.formation import ProportionalController
from lfbullet.metrics.step_response import (
    Response,
    itae,
    slot_responses,
    step_metrics,
    waypoint_responses,
)
from lfbullet.pso.swarm import Swarm
from lfbullet.pso.variants import DPSO, Reinit, Variant
from lfbullet.simulation.loop import Simulation
from lfbullet.simulation.outcome import RunResult
from lfbullet.system.parallel import Backend, evaluate
from lfbullet.world.spec import WorldSpec

# DPSO as the tuner uses it: no change detection (a simulated cost is deterministic, so
# re-evaluating the best position each iteration would only cost simulations).
TUNING_DPSO = DPSO(reinit=Reinit(on_change=False, stagnation_iters=6))


@dataclass(frozen=True)
class RoleOverride:
    """Vector -> world: one role's controller becomes ``kind`` with the vector's parameters.

    The role's stack params must have ``controller``, ``gains``, ``fuzzy`` and ``tuned_file``
    fields (formation_follower, step_probe, route_planner): ``fuzzy`` gets the vector as its
    membership vector, or ``gains`` becomes ProportionalController(*vector).
    """

    role: str
    kind: str  # "fuzzy" | "proportional"

    def __call__(self, world: WorldSpec, vector: np.ndarray) -> WorldSpec:
        spec = world.agents[self.role]
        values = [float(v) for v in vector]
        if self.kind == "fuzzy":
            change = {"fuzzy": dataclasses.replace(spec.params.fuzzy, params=tuple(values))}
        else:
            change = {"gains": ProportionalController(*values)}
        params = dataclasses.replace(spec.params, controller=self.kind, tuned_file=None, **change)
        agents = {**world.agents, self.role: dataclasses.replace(spec, params=params)}
        return dataclasses.replace(world, agents=agents)


def step_responses(result: RunResult, robot: str) -> dict[str, Response]:
    """The x, y, θ step responses of ``robot`` in a step world: slot errors for a robot with a
    formation offset, else the way to its stack's ``waypoint``."""
    world, traj = result.world, result.trajectory
    names = [r.name for r in world.robots]
    i = names.index(robot)
    offsets = world.formation.offsets if world.formation else {}
    if robot in offsets:
        lead = next(k for k, r in enumerate(world.robots) if r.role == "leader")
        return slot_responses(traj.t, traj.pose[:, lead], traj.pose[:, i], offsets[robot])
    waypoint = world.agents[world.robots[i].role].params.waypoint
    return waypoint_responses(traj.t, traj.pose[:, i], waypoint)


@dataclass(frozen=True)
class StepCost:
    """Cost of a step-response run, in seconds: Σ over x, y, θ of

    rise + settling time + ``overshoot_s_per_pct`` · overshoot + ``excess_s_per_pct`` · the
    overshoot above ``free_pct`` + ``itae_per_s`` · ITAE, plus ``collision_s`` per collision.

    The hinge makes an overshoot beyond a few per cent cost as much as seconds of settling, so
    the tuner cannot buy speed with it; ``excess_s_per_pct`` is one slope for all axes or an
    (x, y, θ) triple (an overshoot the geometry forces, as a follower's θ, gets a soft one). The
    ITAE term counts an overshoot or a slow tail for as long as it lasts. An undefined rise time
    costs the run's duration, an undefined settling time (still outside the band at the end)
    twice the duration.
    """

    robot: str
    band: float = 0.05
    overshoot_s_per_pct: float = 0.05
    free_pct: float = 2.0
    excess_s_per_pct: float | tuple[float, float, float] = 0.0
    itae_per_s: float = 0.0
    collision_s: float = 20.0

    def fitness(self, result: RunResult) -> float:
        """Minus the cost: what the tuner maximises."""
        return -self(result)

    def __call__(self, result: RunResult) -> float:
        duration = float(result.trajectory.t[-1])
        total = self.collision_s * len(result.trajectory.contacts)
        slopes = np.broadcast_to(np.asarray(self.excess_s_per_pct, dtype=float), (3,))
        responses = step_responses(result, self.robot).values()
        for slope, (t, y, target) in zip(slopes, responses, strict=True):
            m = step_metrics(t, y, target, self.band)
            total += duration if math.isnan(m.rise_time_s) else m.rise_time_s
            total += 2.0 * duration if math.isnan(m.settling_time_s) else m.settling_time_s
            total += self.overshoot_s_per_pct * m.overshoot_pct
            total += slope * max(0.0, m.overshoot_pct - self.free_pct)
            if self.itae_per_s:
                total += self.itae_per_s * itae(t, y, target)
        return total


@dataclass(frozen=True)
class TuningProblem:
    """What to tune: box, repair, vector -> world, scenarios, fitness to maximise (all
    picklable)."""

    lower: np.ndarray
    upper: np.ndarray
    encode: Callable[[WorldSpec, np.ndarray], WorldSpec]
    scenarios: tuple[WorldSpec, ...]
    fitness: Callable[[RunResult], float]
    repair: Callable[[np.ndarray], np.ndarray] | None = None
    start: np.ndarray | None = None
    """A vector placed in the initial swarm (e.g. the untuned controller)."""

    def candidates(self, x: np.ndarray) -> np.ndarray:
        return self.repair(x) if self.repair is not None else np.array(x)


@dataclass(frozen=True)
class TuningResult:
    best_vector: np.ndarray
    best_fitness: float
    history: np.ndarray
    """Best fitness after round 0 (the initial swarm) and after each iteration."""
    start_fitness: float | None
    evaluations: int
    simulations: int
    extras: dict[str, float] = field(default_factory=dict)


def simulate_fitness(task: tuple[WorldSpec, Callable[[RunResult], float]]) -> float:
    """One task of the pool: run the world, score the run."""
    world, fitness = task
    with Simulation(world) as sim:
        return float(fitness(sim.run()))


def evaluate_vectors(
    problem: TuningProblem,
    vectors: np.ndarray,
    backend: Backend = "process",
    workers: int | None = None,
    label: str | None = None,
) -> np.ndarray:
    """Mean fitness over the scenarios of each (already repaired) vector, shape (n,);
    ``label`` names the progress line of the batch."""
    tasks = [(problem.encode(w, v), problem.fitness) for v in vectors for w in problem.scenarios]
    scores = np.array(
        evaluate(simulate_fitness, tasks, backend=backend, workers=workers, progress=label)
    )
    return scores.reshape(len(vectors), len(problem.scenarios)).mean(axis=1)


def tune(
    problem: TuningProblem,
    n_particles: int,
    iterations: int,
    seed: int,
    variant: Variant = TUNING_DPSO,
    backend: Backend = "process",
    workers: int | None = None,
    progress: Callable[[int, float], None] | None = None,
    label: str | None = None,
) -> TuningResult:
    """Maximise the problem's fitness with a swarm of ``n_particles`` for ``iterations`` moves
    (the swarm minimises, so it is told minus the fitness); ``label`` names a progress line
    (iteration, runs done / total, ETA) on a terminal; ``progress`` gets the best fitness."""
    rng = np.random.default_rng(seed)
    swarm = Swarm(variant, problem.lower, problem.upper, n_particles, rng, budget=iterations)
    if problem.start is not None:
        swarm.x[0] = np.clip(problem.start, problem.lower, problem.upper)
    history, start_fitness, evaluations = [], None, 0
    for round_ in range(iterations + 1):
        asked = swarm.ask()
        where = None if label is None else f"{label}, iteration {round_}/{iterations}"
        scores = evaluate_vectors(problem, problem.candidates(asked), backend, workers, where)
        evaluations += len(asked)
        if round_ == 0 and problem.start is not None:
            start_fitness = float(scores[0])
        swarm.tell(-scores)
        history.append(-swarm.gbest_f)
        if progress is not None:
            progress(round_, -swarm.gbest_f)
    best = problem.candidates(swarm.gbest[None, :])[0]
    return TuningResult(
        best_vector=best,
        best_fitness=float(-swarm.gbest_f),
        history=np.array(history),
        start_fitness=start_fitness,
        evaluations=evaluations,
        simulations=evaluations * len(problem.scenarios),
    )


def scenario_seeds(world: WorldSpec, seeds: Sequence[int]) -> tuple[WorldSpec, ...]:
    """The same world under several root seeds (noise draws), as tuning scenarios."""
    return tuple(dataclasses.replace(world, seed=int(s)) for s in seeds)
