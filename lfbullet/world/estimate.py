"""Load-time estimate of a run's memory and time per control tick; absurd runs are refused.

Every parameter that sizes memory or work has its own upper bound (``spec_field(le=...)``), but
bounded parameters still multiply: 1000 robots × 10^5 s, or a 1000 m obstacle memory with 1 mm
cells. This adds up what each part of a run costs — the recorded trajectory, the physics, the
ray casts, each stack's planner, obstacle memory and fuzzy grid — from rough per-item figures
measured on the reference machine (a laptop core; they are order-of-magnitude figures, not a
benchmark), and refuses a run whose total memory or time per tick is beyond any sensible use,
naming the field that contributes most. The limits sit far above every bundled world (by this
estimate the largest, swarm_crossing, needs about 3 MB and 2.4 ms per tick), so only a mistake
reaches them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from lfbullet.core.registry import DEFAULT_STACK_FOR_ROLE, stacks
from lfbullet.world.errors import WorldError
from lfbullet.world.spec import WorldSpec
from lfbullet.world.teams import team_members

MAX_MEMORY_BYTES = 8e9  # a third of the 24 GB machine the project is built for
MAX_SECONDS_PER_TICK = 10.0  # wall time of one control tick, all robots (firmware: milliseconds)
MAX_RUN_SECONDS = 7 * 86400.0  # a week of wall time for the whole run

# Rough costs on the reference machine.
TRAJECTORY_BYTES = 200.0  # per robot and tick: poses, estimates, commands, modes (and CSV text)
PHYSICS_S = 2e-5  # per robot and physics step
RAY_S = 1e-6  # per ray cast
EVALUATION_S = 2e-6  # per swarm fitness evaluation (one particle, one iteration)
CELL_SWEEP_S = 2e-9  # per grid cell and relaxation sweep
CELL_BYTES = 40.0  # per obstacle-memory cell (evidence, clearance, cost, distance, scratch)
FUZZY_POINT_S = 5e-8  # per output-grid sample of one fuzzy evaluation
POINT_BYTES = 64.0  # per point of a stored path or trail
# Structures that grow with N² (every pair of robots), counted so that thousands of robots that
# all hear each other are refused here instead of meeting a MemoryError a minute into the run.
PAIR_BYTES = 120.0  # per (receiver, sender) pair of a tick's range-and-bearing arrays
PAIR_S = 2e-7  # per such pair: three noise draws, a distance, a bearing, the masks
PING_S = 1e-6  # per ping heard (one Python value per receiver and sender in range)
MESSAGE_BYTES = 150.0  # per radio message in flight (one entry per receiver)
MESSAGE_S = 1e-6  # per radio message delivered
FLOCK_PAIR_BYTES = 40.0  # per robot pair and tick of a flocking team's metric (results time)


@dataclass(frozen=True)
class Cost:
    """What one part of the run costs: memory (bytes) and wall time per control tick (s)."""

    field: str
    what: str
    bytes: float = 0.0
    seconds: float = 0.0


def estimate(world: WorldSpec) -> list[Cost]:
    """Every part's cost; the total is what :func:`check_estimate` bounds."""
    sim = world.sim
    n = len(world.robots)
    ticks = sim.duration_s * sim.control_hz
    steps = sim.physics_hz / sim.control_hz
    costs = [
        Cost(
            "sim.duration_s",
            f"trajectory of {n} robots × {ticks:.3g} ticks",
            ticks * n * TRAJECTORY_BYTES,
        ),
        Cost(
            "sim.physics_hz",
            f"{steps:g} physics steps per tick × {n} robots",
            0.0,
            steps * n * PHYSICS_S,
        ),
    ]
    costs += _pair_costs(world, n, ticks)
    span = math.hypot(*world.arena.size)
    for role in sorted({r.role for r in world.robots}):
        count = sum(r.role == role for r in world.robots)
        suite = world.sensors_for(role)
        if suite.ring is not None:
            rays = len(suite.ring.angles) if suite.ring.angles is not None else suite.ring.rays
            costs.append(
                Cost(
                    f"sensors.{role}.ring.rays",
                    f"{rays} rays × {count} robots",
                    0.0,
                    rays * count * RAY_S,
                )
            )
        agent = world.agents.get(role)
        if agent is not None:
            costs += _stack_costs(agent.params, f"agents.{role}", count, span)
    return costs


def _reach(range_m: float, world: WorldSpec) -> float:
    """Share of the arena within ``range_m`` of a robot: the share of robots it reaches."""
    area = world.arena.size[0] * world.arena.size[1]
    return min(1.0, math.pi * range_m**2 / area)


def _pair_costs(world: WorldSpec, n: int, ticks: float) -> list[Cost]:
    """What grows with N²: range-and-bearing (each receiver against every robot each tick),
    radio messages in flight (each broadcast copied to every robot in range) and a flocking
    team's all-pairs metric."""
    costs = []
    suites = {r.role: world.sensors_for(r.role).range_bearing for r in world.robots}
    receivers = [r.role for r in world.robots if suites[r.role] is not None]
    if receivers:
        pairs = len(receivers) * n
        heard = sum(_reach(spec.range_m, world) for spec in suites.values() if spec) / len(
            [s for s in suites.values() if s]
        )
        role = receivers[0]
        costs.append(
            Cost(
                f"sensors.{role}.range_bearing",
                f"range-and-bearing of {len(receivers)} receivers × {n} robots each tick",
                pairs * PAIR_BYTES,
                pairs * (PAIR_S + heard * PING_S),
            )
        )
    registry = stacks()
    senders = 0
    for robot in world.robots:
        agent = world.agents.get(robot.role)
        name = agent.stack if agent else DEFAULT_STACK_FOR_ROLE.get(robot.role)
        info = registry.get(name) if name else None
        senders += bool(info is not None and info.broadcasts)
    if senders:
        radio = world.radio
        delay = max(1, math.ceil(radio.latency_s / world.sim.control_dt - 1e-9))
        delivered = senders * n * _reach(radio.range_m, world) * (1.0 - radio.drop_prob)
        costs.append(
            Cost(
                "radio.range_m",
                f"radio messages of {senders} senders to every robot within "
                f"{radio.range_m:g} m, {delay} ticks in flight",
                delivered * (delay + 1) * MESSAGE_BYTES,
                delivered * MESSAGE_S,
            )
        )
    teams = world.formation.teams if world.formation else ()
    for k, team in enumerate(teams):
        if team.leader is None:
            members = len(team_members(team))
            team_pairs = members * (members - 1) / 2
            costs.append(
                Cost(
                    f"formation.teams[{k}]",
                    f"flocking metric of {members} robots' {team_pairs:.3g} pairs × "
                    f"{ticks:.3g} ticks",
                    team_pairs * ticks * FLOCK_PAIR_BYTES,
                )
            )
    return costs


def _stack_costs(params: Any, path: str, count: int, span: float) -> list[Cost]:
    """A stack's planner, obstacle memory, fuzzy grid and stored paths, found by field name."""
    costs = []
    particles = getattr(params, "particles", None)
    per_tick = getattr(params, "iterations_per_tick", None)
    if particles and per_tick:
        evaluations = particles * per_tick * count
        costs.append(
            Cost(
                f"{path}.iterations_per_tick",
                f"{particles} particles × {per_tick} iterations per tick × {count} robots",
                0.0,
                evaluations * EVALUATION_S,
            )
        )
    grid = getattr(params, "grid", None)
    if grid is not None:
        cells = (grid.size_m / grid.cell_m) ** 2
        costs.append(
            Cost(
                f"{path}.grid.cell_m",
                f"obstacle memory of {cells:.3g} cells × {count} robots",
                cells * count * CELL_BYTES,
                cells * grid.relax_iters * count * CELL_SWEEP_S,
            )
        )
    fuzzy = getattr(params, "fuzzy", None)
    if fuzzy is not None and getattr(params, "controller", "fuzzy") == "fuzzy":
        costs.append(
            Cost(
                f"{path}.fuzzy.grid_points",
                f"fuzzy centroid over {fuzzy.grid_points} points × {count} robots",
                0.0,
                2 * fuzzy.grid_points * count * FUZZY_POINT_S,
            )
        )
    for name, length in (
        ("spacing_m", 4.0 * span),
        ("trail_spacing_m", 0.2 * getattr(params, "trail_hold_s", 0.0)),
    ):
        spacing = getattr(params, name, None)
        if spacing:
            points = length / spacing
            costs.append(
                Cost(
                    f"{path}.{name}",
                    f"{points:.3g} path points × {count} robots",
                    points * count * POINT_BYTES,
                )
            )
    return costs


def check_estimate(world: WorldSpec) -> None:
    """Refuse a run whose estimated memory or time is absurd, naming the costliest field."""
    costs = estimate(world)
    memory = sum(c.bytes for c in costs)
    if memory > MAX_MEMORY_BYTES:
        worst = max(costs, key=lambda c: c.bytes)
        raise WorldError(
            worst.field,
            f"the run would need about {_size(memory)} of memory, mostly for the {worst.what}; "
            f"at most {_size(MAX_MEMORY_BYTES)}",
        )
    per_tick = sum(c.seconds for c in costs)
    run = per_tick * world.sim.duration_s * world.sim.control_hz
    if per_tick > MAX_SECONDS_PER_TICK or run > MAX_RUN_SECONDS:
        worst = max(costs, key=lambda c: c.seconds)
        raise WorldError(
            worst.field,
            f"the run would take about {per_tick:.3g} s of wall time per control tick "
            f"({run / 3600:.3g} h in all), mostly for the {worst.what}; at most "
            f"{MAX_SECONDS_PER_TICK:g} s per tick and {MAX_RUN_SECONDS / 86400:g} days per run",
        )


def _size(n: float) -> str:
    return f"{n / 1e9:.3g} GB" if n >= 1e8 else f"{n / 1e6:.3g} MB"
