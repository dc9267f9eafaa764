"""The engine interface the loop, the sensors and the recorder use, and the values it returns.

Two engines implement :class:`Engine`: ``dynamic`` (:class:`lfbullet.sim.dynamic.PhysicsEngine`,
pybullet: wheels, contacts, friction) and ``kinematic``
(:class:`lfbullet.sim.kinematic.KinematicEngine`, numpy: unicycle motion, exact plan-view
collisions). A world picks one with ``sim: {engine: ...}``; :func:`lfbullet.sim.factory.make_engine`
builds it. Nothing in this module imports pybullet.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from lfbullet.core.types import DriveCommand

# What a contact is with; ``ContactEvent.kind`` and the metrics' collision counts use these.
KIND_WALL = "wall"
KIND_OBSTACLE = "obstacle"
KIND_MOVING = "moving_obstacle"
KIND_ROBOT = "robot"
KIND_FLOOR = "floor"


@dataclass(frozen=True)
class TruthState:
    """Ground truth of every robot at one instant; for sensors and the recorder only."""

    xy: np.ndarray  # (N, 2) m
    yaw: np.ndarray  # (N,) rad
    velocity: np.ndarray  # (N, 2) m/s, world frame
    yaw_rate: np.ndarray  # (N,) rad/s
    wheel_angles: np.ndarray  # (N, 2) rad, [left, right]


@dataclass(frozen=True)
class ContactEvent:
    """A new contact episode between robot ``robot`` and something of ``kind``.

    ``other`` is the other robot's index for robot-robot contacts (an episode is reported once,
    by the lower index), the obstacle's index in ``world.obstacles`` otherwise (-1 for walls).
    """

    robot: int
    kind: str
    other: int


class Engine(Protocol):
    """What the control loop, the sensors and the benchmarks need from a physics engine."""

    @property
    def n_robots(self) -> int: ...

    def truth(self) -> TruthState:
        """Every robot's state now (read once per control tick)."""
        ...

    def remove_robot(self, index: int) -> None:
        """Take a robot out of the world (a failed robot lifted off the floor): nothing collides
        with it or sees it, and :meth:`truth` keeps reporting the pose it had, at rest."""
        ...

    def cast_rays(
        self,
        origins: np.ndarray,
        directions: np.ndarray,
        lengths: np.ndarray,
        owners: np.ndarray,
        robot_xy: np.ndarray,
        headings: np.ndarray | None = None,
    ) -> np.ndarray:
        """Hit fraction (1: no hit) of horizontal rays at sensor height; see
        :meth:`lfbullet.sim.plan.PlanScene.cast_rays` for the arguments."""
        ...

    def apply_commands(self, commands: list[DriveCommand]) -> None:
        """Hand every robot its tick's command (wheel speeds, or torques for ``drive: torque``
        robots, which only the dynamic engine has); speeds are clipped to the motor limit."""
        ...

    def step_control_period(self) -> None:
        """Advance the world by one control period."""
        ...

    def new_contacts(self) -> list[ContactEvent]:
        """Contact episodes that began since the last call; each episode is reported once."""
        ...

    def moving_obstacle_positions(self) -> np.ndarray:
        """(M, 2) centres of the moving obstacles now, in world-file order."""
        ...

    def close(self) -> None:
        """Release the engine's resources (a pybullet client, say)."""
        ...
