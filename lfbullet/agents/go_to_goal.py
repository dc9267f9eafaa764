"""``go_to_goal``: steer to the goal along the potential field of the ranging ring.

Pose comes from the on-board estimator the world names for the role (via the context); the
heading follows the sum of the goal's attraction and the sensed obstacles' repulsion
(docs/algorithms.md §8.1), forward speed drops with the heading error, and the robot stops inside
the
goal tolerance.

The firmware is written over rows of robots (:class:`GoToGoalBatch`, the batched path of
:mod:`lfbullet.agents.batched`); one robot's agent is that code with one row.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from lfbullet.agents.base import Agent, AgentContext
from lfbullet.agents.batched import (
    BatchEstimator,
    BatchObservation,
    BatchOutput,
    BatchStack,
    ModeRows,
    register_batch,
)
from lfbullet.control.wheels import twists_to_wheels
from lfbullet.core.registry import register_stack
from lfbullet.core.schema import spec_field
from lfbullet.core.types import AgentOutput, Observation, wrap_angles
from lfbullet.planning.potential import (
    PotentialParams,
    attraction_rows,
    repulsion_rows,
    with_vortex,
)


@dataclass(frozen=True)
class GoToGoalParams:
    speed_mps: float = spec_field(0.1, doc="cruise speed", unit="m/s", gt=0.0)
    heading_gain: float = spec_field(2.0, doc="turn rate per radian of heading error", unit="1/s")
    smoothing: float = spec_field(
        0.3,
        doc="share of a new scan's repulsion taken each tick (1 = no filtering)",
        gt=0.0,
        le=1.0,
    )
    vortex_share: float = spec_field(
        0.7,
        doc="share of the repulsion turned sideways so the robot slides along obstacles",
        ge=0.0,
        le=1.0,
    )
    potential: PotentialParams = spec_field(
        factory=PotentialParams, doc="potential field used to avoid sensed obstacles"
    )


_MODES = np.array(["goal", "avoid", "at_goal"], dtype=object)


@register_batch("go_to_goal")
class GoToGoalBatch(BatchStack):
    """Every row: estimate the pose, add the goal's pull to the low-passed ring repulsion."""

    def __init__(self, contexts: Sequence[AgentContext], params: GoToGoalParams) -> None:
        super().__init__(contexts, params)
        self.estimator = BatchEstimator(contexts)
        self.geometry = contexts[0].geometry
        self.tolerance = np.array([c.goal_tolerance for c in contexts])
        self._avoid = np.zeros((len(contexts), 2))

    def tick(self, obs: BatchObservation) -> BatchOutput:
        p = self.params
        pose = self.estimator.update(obs)
        n = len(pose)
        if obs.goal is None:
            return BatchOutput(np.zeros((n, 2)), ["idle"] * n, pose)
        dx, dy = obs.goal[0] - pose[:, 0], obs.goal[1] - pose[:, 1]
        at_goal = np.hypot(dx, dy) <= 0.5 * self.tolerance
        c, s = np.cos(pose[:, 2]), np.sin(pose[:, 2])
        goal_body = np.empty((n, 2))  # the goal in each robot's frame
        goal_body[:, 0], goal_body[:, 1] = c * dx + s * dy, -s * dx + c * dy
        force = attraction_rows(goal_body, p.potential)
        # A ring scan arrives at the ring's rate; hold the low-passed repulsion in between
        # (ray-by-ray changes would otherwise make the heading chatter).
        scanned = obs.ring_due & ~at_goal
        if scanned.all():  # every row (the common case): no copies of the scans
            fresh = repulsion_rows(obs.ring_ranges, obs.ring_hits, obs.ring_angles, p.potential)
            self._avoid += p.smoothing * (fresh - self._avoid)
        elif scanned.any():
            fresh = repulsion_rows(
                obs.ring_ranges[scanned], obs.ring_hits[scanned], obs.ring_angles, p.potential
            )
            self._avoid[scanned] += p.smoothing * (fresh - self._avoid[scanned])
        force = force + with_vortex(self._avoid, force, p.vortex_share)
        heading_error = wrap_angles(np.arctan2(force[:, 1], force[:, 0]))
        speed = p.speed_mps * np.maximum(0.0, np.cos(heading_error))
        wheels = twists_to_wheels(speed, p.heading_gain * heading_error, self.geometry)
        if at_goal.any():
            wheels[at_goal] = 0.0
        avoiding = np.hypot(self._avoid[:, 0], self._avoid[:, 1]) > 0.05
        modes = ModeRows(_MODES, np.where(at_goal, 2, avoiding.astype(np.intp)))
        return BatchOutput(wheels, modes, pose)


@register_stack("go_to_goal", GoToGoalParams, doc="drive to the goal, avoiding by potential field")
class GoToGoal(Agent):
    """One robot's go_to_goal: the batch firmware with one row."""

    def __init__(self, context: AgentContext, params: GoToGoalParams) -> None:
        super().__init__(context, params)
        self._team = GoToGoalBatch([context], params)

    @property
    def estimator(self) -> BatchEstimator:
        """The robot's pose source (the estimator its world names for the role)."""
        return self._team.estimator

    def tick(self, obs: Observation) -> AgentOutput:
        rays = len(obs.ring.angles) if obs.ring is not None else 0
        return self._team.tick(BatchObservation.of([obs], rays)).rows()[0]
