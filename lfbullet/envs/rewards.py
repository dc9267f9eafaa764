"""The default reward: progress to the goal, a goal bonus, a time penalty, a collision penalty
and, for followers, the formation error; weights from the world's ``rl.reward`` block
(docs/world_format.md) or make() keywords (docs/envs.md lists the terms).

Per control tick of length dt, for a robot with a goal and no formation slot (a leader, a
solo robot)::

    r = progress · (d_before − d_after) + goal · [reached this tick] − time · dt
        − collision · (contacts begun this tick)

and for a follower with a slot::

    r = −formation · e · dt − time · dt − collision · (contacts begun this tick)

with d the robot's true distance to the goal and e its true distance to its slot
(:func:`slot_distance`). Rewards read ground truth: they are the experimenter's score, never
the robot's knowledge.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from lfbullet.core.se2 import slot_in_world
from lfbullet.world import WorldSpec
from lfbullet.world.spec import RewardSpec


def slot_distance_at(world: WorldSpec, xy: np.ndarray, yaw: np.ndarray, name: str) -> float | None:
    """How far (m) robot ``name`` is from its formation slot at true poses ``xy``/``yaw`` (world
    order), None if it has no slot or the world no leader."""
    offsets = world.formation.offsets if world.formation else {}
    leader = next((i for i, r in enumerate(world.robots) if r.role == "leader"), None)
    if name not in offsets or leader is None:
        return None
    i = [r.name for r in world.robots].index(name)
    x, y = slot_in_world(
        (float(xy[leader][0]), float(xy[leader][1]), float(yaw[leader])), offsets[name]
    )
    return float(np.hypot(xy[i][0] - x, xy[i][1] - y))


@dataclass
class Outcome:
    """One robot's tick: its reward, the terms that made it, and what happened."""

    reward: float
    terms: dict[str, float]
    at_goal: bool
    collided: bool


class MissionReward:
    """The default reward of one robot, with the state it keeps between ticks (the last goal
    distance)."""

    def __init__(self, world: WorldSpec, name: str, weights: RewardSpec) -> None:
        self.world, self.name, self.weights = world, name, weights
        offsets = world.formation.offsets if world.formation else {}
        self.has_slot = name in offsets and any(r.role == "leader" for r in world.robots)
        self.has_goal = world.goal is not None and not self.has_slot
        self.index = [r.name for r in world.robots].index(name)
        self.dt = world.sim.control_dt
        self.goal = None if world.goal is None else np.asarray(world.goal.position, float)
        self._distance: float | None = None

    def goal_distance(self, xy: np.ndarray) -> float:
        assert self.goal is not None
        return float(np.hypot(*(xy[self.index] - self.goal)))

    def reset(self, xy: np.ndarray, goal: tuple[float, float] | None = None) -> None:
        """A new episode from true positions ``xy``, toward ``goal`` when given (an episode's
        drawn goal, :mod:`lfbullet.envs.episodes`), else the world's."""
        if goal is not None:
            self.goal = np.asarray(goal, float)
        self._distance = self.goal_distance(xy) if self.has_goal else None

    def tick(self, xy: np.ndarray, yaw: np.ndarray, contacts: int) -> Outcome:
        """The reward for the tick that ended at true poses ``xy``/``yaw`` with ``contacts``
        new contact episodes of this robot."""
        w, dt = self.weights, self.dt
        terms = {"time": -w.time * dt, "collision": -w.collision * contacts}
        at_goal = False
        if self.has_goal:
            assert self.world.goal is not None and self._distance is not None
            d = self.goal_distance(xy)
            terms["progress"] = w.progress * (self._distance - d)
            at_goal = d <= self.world.goal.tolerance
            terms["goal"] = w.goal if at_goal else 0.0
            self._distance = d
        if self.has_slot:
            error = slot_distance_at(self.world, xy, yaw, self.name)
            terms["formation"] = -w.formation * (error or 0.0) * dt
        reward = float(sum(terms.values()))
        return Outcome(reward, terms, at_goal, contacts > 0)


def contacts_by_robot(contacts: Sequence, n: int) -> np.ndarray:
    """How many contact episodes began for each of ``n`` robots (a robot-robot contact counts
    for both)."""
    counts = np.zeros(n, int)
    for c in contacts:
        counts[c.robot] += 1
        if c.kind == "robot" and 0 <= c.other < n:
            counts[c.other] += 1
    return counts
