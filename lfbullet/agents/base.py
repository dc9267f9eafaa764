"""The Agent interface: the on-board firmware of one robot (docs/architecture.md §1, §7).

An agent sees only its :class:`~lfbullet.core.types.Observation` and the static facts in its
:class:`AgentContext` (its own geometry, control period, mission parameters). It never sees
pybullet or ground truth.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any

import numpy as np

from lfbullet.core.layout import ArenaSpec, ObstacleSpec
from lfbullet.core.robot_model import EPUCK, DiffDriveGeometry, RingSpec
from lfbullet.core.types import AgentOutput, Observation, Pose2D, TeamView
from lfbullet.estimation import DEFAULT_ESTIMATOR, Estimator, make_estimator


@dataclass(frozen=True)
class KnownMap:
    """The world's static layout, for stacks whose world says the map is known."""

    arena: ArenaSpec
    obstacles: tuple[ObstacleSpec, ...]  # static ones only: moving obstacles are never known


@dataclass(frozen=True)
class AgentContext:
    """Static, on-board knowledge handed to an agent when it is built.

    ``start_pose`` is the pose the robot was placed at (robots are initialised with it, as a
    real robot is told where it starts); ``formation_offset`` is this robot's slot in the
    leader's frame, if any, and ``formation_rank`` its place (1, 2, …) in the order the formation
    lists its slots (the order followers queue in); ``known_map`` is only set when the world
    says the map is known.
    ``estimator`` / ``estimator_params`` are the pose source the world names for the role;
    stacks that need a pose get it from :meth:`new_estimator`, never from anywhere else.
    """

    name: str
    role: str
    control_dt: float
    start_pose: Pose2D
    rng: np.random.Generator
    geometry: DiffDriveGeometry = EPUCK
    goal: tuple[float, float] | None = None
    goal_tolerance: float = 0.05
    formation_offset: tuple[float, float] | None = None
    formation_rank: int | None = None
    leader_name: str | None = None
    ticks_per_rev: int = 1000
    estimator: str = DEFAULT_ESTIMATOR
    estimator_params: Any = None
    known_map: KnownMap | None = None
    ring: RingSpec | None = None
    """The ranging ring fitted to this robot (its firmware knows its own hardware)."""
    team: TeamView | None = None
    """This robot's swarm team (its leader, graph neighbours, friend, slot and goal), if any."""

    def new_estimator(self) -> Estimator:
        """A fresh instance of the role's estimator, reset at the start pose."""
        estimator = make_estimator(
            self.estimator, self.estimator_params, self.geometry, self.control_dt
        )
        estimator.reset(self.start_pose)
        return estimator


class Agent(ABC):
    """Base class of every on-board stack."""

    def __init__(self, context: AgentContext, params: Any) -> None:
        self.context = context
        self.params = params

    @abstractmethod
    def tick(self, obs: Observation) -> AgentOutput:
        """One control tick: read the observation, return the wheel command and telemetry."""
