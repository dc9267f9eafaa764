"""Fitness functions a tuning file can name (maximised; computed off-board, by the supervisor).

Each entry scores a finished run for the team, and, where it has one, for each robot (the
``individual_heterogeneous`` strategy needs that). ``floreano_mondada`` is the obstacle-avoidance
fitness of Floreano & Mondada 1994 ("Automatic creation of an autonomous agent: genetic
evolution of a neural-network driven robot", SAB'94) as the EPFL DIS course computes it:

    Φ = V · (1 − √ΔV) · (1 − i),   V = mean (|ω_l| + |ω_r|) / (2 ω_max),
    ΔV = mean |ω_l − ω_r| / (2 ω_max),   i = mean IR activation of the most active sensor

with the commanded wheel speeds ω (rad/s) and ω_max the e-puck's 6.28 rad/s. The supervisor
reads i from the true gap g between the robot's shell and the nearest body through the
e-puck's exponential IR response, i = exp(−g / 0.012 m) within the IR range (0 beyond): the
activation of the sensor facing that body.

``formation`` and ``flocking`` are the course's performance metrics
(:mod:`lfbullet.metrics.swarm`) averaged over the run and over the world's teams of that kind;
``flocking_avoidance`` multiplies the flocking metric by the Floreano–Mondada fitness (the
report's fourth setup, tuning both behaviours at once).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from lfbullet.core.robot_model import EPUCK
from lfbullet.metrics.mission import clearance
from lfbullet.metrics.swarm import team_series
from lfbullet.simulation.outcome import RunResult

IR_FALLOFF_M = 0.012  # e-folding distance of the e-puck IR response (control/braitenberg.py)


@dataclass(frozen=True)
class FitnessInfo:
    doc: str
    team: Callable[[RunResult, tuple[int, ...]], float]
    """Team fitness of the robots with these indices (the tuned ones)."""
    per_robot: Callable[[RunResult, tuple[int, ...]], np.ndarray] | None = None
    """Each listed robot's own fitness, shape (len(robots),); None: team fitness only."""


def floreano_mondada(result: RunResult, robots: tuple[int, ...]) -> np.ndarray:
    """Φ = V (1 − √ΔV)(1 − i) of each robot in ``robots`` (module docstring), in [0, 1]."""
    traj, world = result.trajectory, result.world
    wheels = traj.wheels[:, list(robots)] / EPUCK.max_wheel_speed  # (T, k, 2)
    speed = np.mean(np.abs(wheels).sum(axis=2), axis=0) / 2.0
    turn = np.mean(np.abs(wheels[..., 0] - wheels[..., 1]), axis=0) / 2.0
    activation = np.empty(len(robots))
    for k, robot in enumerate(robots):
        ir = world.sensors_for(world.robots[robot].role).ir
        reach = ir.range_m if ir is not None else 0.0
        gap = np.maximum(clearance(world, traj, robot), 0.0)
        activation[k] = np.mean(np.where(gap <= reach, np.exp(-gap / IR_FALLOFF_M), 0.0))
    return np.clip(speed, 0, 1) * (1.0 - np.sqrt(np.clip(turn, 0, 1))) * (1.0 - activation)


def _team_mean(result: RunResult, kind: str) -> float:
    """Mean over the run of the course's formation or flocking metric, averaged over the
    world's teams of that kind (formation: teams with a leader; flocking: flocks)."""
    world, traj = result.world, result.trajectory
    teams = [
        t
        for t in (world.formation.teams if world.formation else ())
        if (t.leader is None) == (kind == "flocking")
    ]
    if not teams or len(traj.t) < 2:
        return 0.0
    return float(np.mean([np.mean(team_series(world, traj, t).value) for t in teams]))


def formation(result: RunResult, robots: tuple[int, ...]) -> float:
    return _team_mean(result, "formation")


def flocking(result: RunResult, robots: tuple[int, ...]) -> float:
    return _team_mean(result, "flocking")


def flocking_avoidance(result: RunResult, robots: tuple[int, ...]) -> float:
    """The flocking metric times the tuned robots' mean Floreano–Mondada fitness."""
    return flocking(result, robots) * float(np.mean(floreano_mondada(result, robots)))


def _mean_of(per_robot: Callable[[RunResult, tuple[int, ...]], np.ndarray]):
    def team(result: RunResult, robots: tuple[int, ...]) -> float:
        return float(np.mean(per_robot(result, robots)))

    return team


FITNESSES: dict[str, FitnessInfo] = {
    "floreano_mondada": FitnessInfo(
        doc="obstacle avoidance (Floreano & Mondada 1994): V (1 − √ΔV)(1 − i); team: the mean",
        team=_mean_of(floreano_mondada),
        per_robot=floreano_mondada,
    ),
    "formation": FitnessInfo(
        doc="the course's formation metric, time average, mean over the world's formation teams",
        team=formation,
    ),
    "flocking": FitnessInfo(
        doc="the course's flocking metric, time average, mean over the world's flocks",
        team=flocking,
    ),
    "flocking_avoidance": FitnessInfo(
        doc="flocking metric × the tuned robots' mean Floreano–Mondada fitness",
        team=flocking_avoidance,
    ),
}
"""The fitnesses by the names tuning files use."""
