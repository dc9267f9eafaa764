"""The tuning file: which world, which stack parameters within which bounds, which fitness.

A tuning file is YAML read by the same strict loader as worlds (unknown keys, wrong types and
out-of-range values are one-line errors naming the file and the field, exit 2)::

    name: avoidance
    world: ../pso_avoidance.yaml          # relative to this file
    parameters:
      - {path: wanderer.weights, lower: -100, upper: 100}   # a list parameter: every element
    fitness: floreano_mondada
    strategy: individual_heterogeneous
    particles: 8
    iterations: 20

``path`` is ``role.field[.field...]`` into the stack parameters of the world's ``agents`` block;
the parameter must be a number or a list of numbers. :func:`load_tuning` also checks the paths
against the world, the bounds against each other and against the parameter's own limits, and
the fitness against the strategy.
"""

from __future__ import annotations

import dataclasses
import os
import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

from lfbullet.core.schema import spec_field
from lfbullet.system.files import UnreadableFile, read_limited_text
from lfbullet.tuning.fitness import FITNESSES
from lfbullet.world import WorldError, WorldSpec, parse_world
from lfbullet.world.convert import did_you_mean, from_mapping, kind
from lfbullet.world.estimate import estimate
from lfbullet.world.safe_yaml import MAX_FILE_BYTES, parse_yaml, read_yaml_text

Strategy = Literal["individual_heterogeneous", "group_homogeneous"]

# Every size of a tuning has its bound, as every size of a world has (docs/world_format.md);
# their product is bounded by the estimate (:func:`check_tuning_estimate`).
MAX_PARTICLES = 1000
MAX_ITERATIONS = 10_000
MAX_RUNS = 1000  # runs_per_evaluation and final_runs
MAX_PARAMETERS = 10_000  # swarm dimensions (a list parameter counts each element)
MAX_TUNING_CORE_SECONDS = 7 * 86400.0  # a week of one core for the whole tuning, as for one run


@dataclass(frozen=True)
class ParameterSpec:
    path: str = spec_field(
        doc="role.field[.field...]: a number or list of numbers in the role's stack parameters "
        "(a list tunes every element), e.g. wanderer.weights"
    )
    lower: float = spec_field(doc="lower bound of the search box (every element of a list)")
    upper: float = spec_field(doc="upper bound of the search box (greater than lower)")


@dataclass(frozen=True)
class PsoSpec:
    """The EPFL DIS course PSO (Pugh, Zhang & Martinoli 2005), course defaults."""

    inertia: float = spec_field(0.6, doc="velocity damping w (course DAMPING)", ge=0.0)
    personal_weight: float = spec_field(
        2.0, doc="pull to the personal best, times U(0,1) (course LWEIGHT)", ge=0.0
    )
    neighbourhood_weight: float = spec_field(
        2.0, doc="pull to the ring neighbourhood's best, times U(0,1) (course NBWEIGHT)", ge=0.0
    )
    neighbours: int = spec_field(
        1, doc="ring neighbours on each side (course NB)", ge=1, le=MAX_PARTICLES
    )
    initial_velocity: float = spec_field(
        0.2,
        doc="initial velocities are uniform in ±this × (upper − lower) (course VMAX); later "
        "velocities are not clamped",
        gt=0.0,
    )


@dataclass(frozen=True)
class TuningSpec:
    name: str = spec_field(doc="tuning name (default output directory runs/tune/NAME)")
    world: str = spec_field(doc="the world to tune in, relative to the tuning file")
    parameters: tuple[ParameterSpec, ...] = spec_field(doc="the parameters and their bounds")
    fitness: str = spec_field(doc="what is maximised: " + ", ".join(sorted(FITNESSES)))
    description: str = spec_field("", doc="one line saying what is tuned")
    strategy: Strategy = spec_field(
        "group_homogeneous",
        doc="group_homogeneous: every robot of the tuned role runs one candidate, team fitness; "
        "individual_heterogeneous: each robot runs its own candidate, scored by its own fitness",
    )
    particles: int = spec_field(8, doc="swarm size", ge=2, le=MAX_PARTICLES)
    iterations: int = spec_field(
        10,
        doc="PSO iterations with noise resistance on; without it the swarm makes twice as many "
        "(course ITS_COEFF), so both spend the same number of evaluations",
        ge=1,
        le=MAX_ITERATIONS,
    )
    runs_per_evaluation: int = spec_field(
        1,
        doc="simulations (each with its own seed) averaged into one fitness value",
        ge=1,
        le=MAX_RUNS,
    )
    spawn: Literal["fixed", "random"] = spec_field(
        "fixed",
        doc="fixed: the world's start poses; random: the team moved and turned rigidly to a "
        "random free place for every simulation",
    )
    initial: Literal["random", "hand_tuned"] = spec_field(
        "random",
        doc="random: uniform in the box; hand_tuned: one particle at the world's values, the "
        "others uniform within ±initial_spread of them",
    )
    initial_spread: float = spec_field(
        0.1, doc="hand_tuned start: spread as a share of (upper − lower)", gt=0.0, le=1.0
    )
    noise_resistant: bool = spec_field(
        True, doc="re-evaluate every personal best each iteration and keep the running mean"
    )
    final_runs: int = spec_field(
        5,
        doc="the result is the personal best with the highest mean over this many fresh "
        "simulations (course SELECT); 0: the swarm's best as it stands",
        ge=0,
        le=MAX_RUNS,
    )
    seed: int = spec_field(0, doc="root seed of the swarm, the spawns and the run seeds", ge=0)
    pso: PsoSpec = spec_field(factory=PsoSpec, doc="PSO coefficients")


@dataclass(frozen=True)
class Dimension:
    """One parameter as the swarm sees it: where it lives, its box and its hand-tuned value."""

    path: str
    role: str
    fields: tuple[str, ...]
    size: int
    """1 for a number, the length for a list."""
    integer: bool
    lower: float
    upper: float
    hand: np.ndarray


@dataclass(frozen=True)
class Tuning:
    """A checked tuning file with its world loaded (data only: it travels to any worker)."""

    spec: TuningSpec
    world: WorldSpec
    dimensions: tuple[Dimension, ...]
    source: str
    world_text: str

    @property
    def size(self) -> int:
        return sum(d.size for d in self.dimensions)

    def box(self) -> tuple[np.ndarray, np.ndarray]:
        lower = np.concatenate([np.full(d.size, d.lower) for d in self.dimensions])
        upper = np.concatenate([np.full(d.size, d.upper) for d in self.dimensions])
        return lower, upper

    def hand_tuned(self) -> np.ndarray:
        return np.concatenate([d.hand for d in self.dimensions])

    @property
    def tuned_roles(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(d.role for d in self.dimensions))


def load_tuning(
    path: str | os.PathLike[str], world_text: str | None = None, world_source: str | None = None
) -> Tuning:
    """Read and check the tuning file at ``path`` and its world (``world_text``, if given,
    replaces the world file: a resumed run uses the copy it saved)."""
    source = os.fspath(path)
    text = read_yaml_text(source, source)  # a regular file within the size limit, or one line
    try:
        spec = _spec(parse_yaml(text))
    except WorldError as exc:
        raise exc.in_source(source) from None
    world_path = Path(source).parent / spec.world
    if world_text is None:
        try:
            world_text = read_limited_text(world_path, MAX_FILE_BYTES)
        except UnreadableFile as exc:
            raise WorldError("world", f"{spec.world!r}: {exc}", source) from None
    world = parse_world(world_text, world_source or os.fspath(world_path))
    try:
        dimensions = check_tuning(spec, world)
        tuning = Tuning(spec, world, dimensions, source, world_text)
        check_tuning_estimate(tuning)
    except WorldError as exc:
        raise exc.in_source(source) from None
    return tuning


def tuning_estimate(tuning: Tuning) -> tuple[int, float]:
    """(simulations, seconds of one core) the whole tuning takes, by the load-time estimate of
    its world's runs (lfbullet.world.estimate): every evaluation of every round, each
    runs_per_evaluation times, and the final selection."""
    spec = tuning.spec
    rounds = spec.iterations * (1 if spec.noise_resistant else 2)
    evaluations = spec.particles + rounds * spec.particles * (2 if spec.noise_resistant else 1)
    simulations = evaluations * spec.runs_per_evaluation + spec.particles * spec.final_runs
    world = tuning.world
    per_tick = sum(c.seconds for c in estimate(world))
    run_s = per_tick * world.sim.duration_s * world.sim.control_hz
    return simulations, simulations * run_s


def check_tuning_estimate(tuning: Tuning) -> None:
    """Refuse a tuning whose sizes multiply into more than :data:`MAX_TUNING_CORE_SECONDS`."""
    spec = tuning.spec
    if tuning.size > MAX_PARAMETERS:
        raise WorldError(
            "parameters", f"{tuning.size} tuned numbers in all: at most {MAX_PARAMETERS}"
        )
    simulations, seconds = tuning_estimate(tuning)
    if seconds > MAX_TUNING_CORE_SECONDS:
        sizes = {
            "particles": spec.particles,
            "iterations": spec.iterations,
            "runs_per_evaluation": spec.runs_per_evaluation,
        }
        worst = max(sizes, key=lambda k: sizes[k])
        raise WorldError(
            worst,
            f"the tuning would run about {simulations:.3g} simulations ({spec.particles} "
            f"particles, {spec.iterations} iterations, {spec.runs_per_evaluation} runs per "
            f"evaluation, {spec.final_runs} final runs), about {seconds / 86400:.3g} days of one "
            f"core; at most {MAX_TUNING_CORE_SECONDS / 86400:g} days",
        )


def _spec(data: Any) -> TuningSpec:
    if not isinstance(data, dict):
        raise WorldError(
            "", f"the top level must be a mapping (name:, world:, ...), got {kind(data)}"
        )
    spec = from_mapping(TuningSpec, data)
    if spec.fitness not in FITNESSES:
        raise WorldError(
            "fitness", f"unknown fitness '{spec.fitness}'{did_you_mean(spec.fitness, FITNESSES)}"
        )
    if not spec.parameters:
        raise WorldError("parameters", "name at least one parameter to tune")
    return spec


def check_tuning(spec: TuningSpec, world: WorldSpec) -> tuple[Dimension, ...]:
    """The parameters as swarm dimensions; WorldError (field path) for the first problem."""
    dims: list[Dimension] = []
    seen: dict[str, int] = {}  # parameter path -> index of the entry that tunes it
    for i, p in enumerate(spec.parameters):
        where = f"parameters[{i}]"
        if p.path in seen:
            raise WorldError(
                f"{where}.path", f"'{p.path}' is already tuned by parameters[{seen[p.path]}]"
            )
        seen[p.path] = i
        dims.append(_dimension(p, world, where))
    roles = {d.role for d in dims}
    info = FITNESSES[spec.fitness]
    if spec.strategy == "individual_heterogeneous":
        if info.per_robot is None:
            raise WorldError(
                "strategy",
                f"fitness {spec.fitness} scores the team, not each robot: use group_homogeneous",
            )
        if len(roles) != 1:
            raise WorldError(
                "strategy",
                "individual_heterogeneous tunes one role; the parameters name "
                + ", ".join(sorted(roles)),
            )
    if spec.initial == "hand_tuned":
        for i, d in enumerate(dims):
            if np.any(d.hand < d.lower) or np.any(d.hand > d.upper):
                raise WorldError(
                    f"parameters[{i}]",
                    f"the world's (hand-tuned) value {_show(d.hand)} of {d.path} lies outside "
                    f"[{d.lower:g}, {d.upper:g}]; widen the bounds or use initial: random",
                )
    return tuple(dims)


def _dimension(p: ParameterSpec, world: WorldSpec, where: str) -> Dimension:
    role, _, rest = p.path.partition(".")
    if role not in world.agents or not rest:
        if role not in world.agents:
            raise WorldError(
                f"{where}.path",
                f"no role '{role}' in the world's agents{did_you_mean(role, world.agents)}",
            )
        raise WorldError(f"{where}.path", f"'{p.path}' names a role, not one of its parameters")
    agent = world.agents[role]
    value: Any = agent.params
    field: dataclasses.Field[Any] | None = None
    tp: Any = None
    names = tuple(rest.split("."))
    for k, name in enumerate(names):
        if not dataclasses.is_dataclass(value):
            raise WorldError(
                f"{where}.path",
                f"'{'.'.join(names[:k])}' of {role} is {kind(value)}, it has no field '{name}'",
            )
        fields = {f.name: f for f in dataclasses.fields(value)}
        if name not in fields:
            raise WorldError(
                f"{where}.path",
                f"unknown parameter '{name}' of stack {agent.stack}{did_you_mean(name, fields)}",
            )
        field = fields[name]
        tp = typing.get_type_hints(type(value))[name]
        value = getattr(value, name)
    hand, integer = _numeric(value, tp)
    if hand is None:
        raise WorldError(
            f"{where}.path",
            f"{p.path} is not numeric (it is {kind(value)}): only numbers and lists of "
            "numbers can be tuned",
        )
    if not p.lower < p.upper:
        raise WorldError(
            where, f"bounds reversed or empty: lower {p.lower:g} must be below upper {p.upper:g}"
        )
    assert field is not None
    gt, ge, le = (field.metadata.get(k) for k in ("gt", "ge", "le"))
    if (gt is not None and not p.lower > gt) or (ge is not None and p.lower < ge):
        limit = f"> {gt:g}" if gt is not None else f">= {ge:g}"
        raise WorldError(
            f"{where}.lower", f"{p.lower:g} is outside what {p.path} accepts ({limit})"
        )
    if le is not None and p.upper > le:
        raise WorldError(
            f"{where}.upper", f"{p.upper:g} is outside what {p.path} accepts (<= {le:g})"
        )
    return Dimension(p.path, role, names, hand.size, integer, p.lower, p.upper, hand)


def _numeric(value: Any, tp: Any) -> tuple[np.ndarray | None, bool]:
    """The value as a float vector (and whether it holds integers), or None if not numeric."""
    items = value if isinstance(value, tuple) else (value,)
    if not items or not all(isinstance(v, int | float) and not isinstance(v, bool) for v in items):
        return None, False
    args = typing.get_args(tp) if isinstance(value, tuple) else (tp,)
    integer = bool(args) and all(a is int for a in args if a is not Ellipsis)
    return np.array(items, dtype=float), integer


def _show(values: np.ndarray) -> str:
    return f"{values[0]:g}" if values.size == 1 else "[" + ", ".join(f"{v:g}" for v in values) + "]"


def short_world(world: WorldSpec, seconds: float = 3.0) -> WorldSpec:
    """``world`` cut to ``seconds`` of sim time (smoke runs)."""
    return dataclasses.replace(world, sim=dataclasses.replace(world.sim, duration_s=seconds))


def smoke_tuning(tuning: Tuning) -> Tuning:
    """A smoke-run version of ``tuning``: 4 particles, 1 iteration, 1 final run, a 3 s world."""
    spec = dataclasses.replace(tuning.spec, particles=4, iterations=1, final_runs=1)
    return dataclasses.replace(tuning, spec=spec, world=short_world(tuning.world))
