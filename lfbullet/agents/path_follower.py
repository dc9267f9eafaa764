"""``path_follower``: the leader of Li & Chen 2005, planning and tracking its own
path.

``path_follower`` plans once, on board, at its first tick: a Li–Chen quintic (docs/algorithms.md
§6) from
its start pose to the goal past the obstacle centres it is told (the paper assumes known
obstacles; they are a stack parameter, the robot's map), optimised by the seed's PSO (N = 20,
constriction with ring topology). It then tracks a reference point moving along that path with
the Kanayama law (:mod:`lfbullet.control.tracking`, the kinematic stand-in for the paper's
adaptive-NN torque controller, which ``path_follower_nn`` runs on torque-driven wheels) and
broadcasts a ``StateMessage`` (its estimate and its saturated command)
every tick; ``stats`` carry the reference point and the estimated distance to it.

Planning happens in the paper's units: world metres are divided by ``scale`` so that ρ_eff and
the coefficients (a5, a3) mean what they mean in the paper (a 1 m run with ``scale: 0.25``
is the paper's 4 m problem). A ``formation_follower`` keeps its slot behind it from the
broadcasts (worlds/li_chen_2005.yaml).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from lfbullet.agents.base import Agent, AgentContext
from lfbullet.agents.messages import StateMessage
from lfbullet.control.tracking import KanayamaGains, PathTracker
from lfbullet.control.wheels import twist_to_wheels, wheels_to_twist
from lfbullet.core.registry import register_stack
from lfbullet.core.schema import spec_field
from lfbullet.core.types import AgentOutput, Observation, WheelCommand
from lfbullet.planning.polynomial import LiChenProblem, PolynomialPath, plan, to_path_frame
from lfbullet.planning.polynomial import waypoints as path_waypoints

STOP = WheelCommand(0.0, 0.0)


@dataclass(frozen=True)
class PathPlanParams:
    """The on-board Li–Chen plan and the reference speed: shared by every path-tracking stack."""

    obstacles: tuple[tuple[float, float], ...] = spec_field(
        (), doc="known obstacle centres the path is planned around (world frame)", unit="m"
    )
    scale: float = spec_field(
        1.0,
        doc="world metres per planning unit (0.25: a 1 m run is the paper's 4 m)",
        unit="m",
        gt=0.0,
    )
    rho_eff: float = spec_field(
        0.557, doc="obstacle influence radius, in planning units (paper: 0.557)", gt=0.0
    )
    crosspoints: Literal["foot", "particle"] = spec_field(
        "foot", doc="cross points solved as perpendicular feet, or searched (paper's layout)"
    )
    particles: int = spec_field(20, doc="PSO swarm size (paper: 20)", ge=2, le=10_000)
    iterations: int = spec_field(
        1200, doc="PSO iterations of the one plan at start (paper: 1200)", ge=1, le=1_000_000
    )
    speed_mps: float = spec_field(
        0.06, doc="speed of the reference point along the path", unit="m/s", gt=0.0
    )
    spacing_m: float = spec_field(
        0.002, doc="waypoint spacing of the tracked polyline", unit="m", ge=1e-4
    )

    def __post_init__(self) -> None:
        if not (self.scale > 0.0 and self.rho_eff > 0.0 and self.speed_mps > 0.0):
            raise ValueError("scale, rho_eff and speed_mps must be > 0")
        if self.particles < 2 or self.iterations < 1:
            raise ValueError("need particles >= 2 and iterations >= 1")


@dataclass(frozen=True)
class PathFollowerParams(PathPlanParams):
    max_lead_m: float = spec_field(
        0.05,
        doc="the reference waits while it is farther than this ahead of the robot",
        unit="m",
        gt=0.0,
    )
    gains: KanayamaGains = spec_field(factory=KanayamaGains, doc="Kanayama tracking gains")


def plan_path(
    start: np.ndarray,
    goal: np.ndarray,
    obstacles: np.ndarray,
    params: PathPlanParams,
    rng: np.random.Generator,
) -> tuple[PolynomialPath, float, np.ndarray]:
    """The Li–Chen plan (planning units), its fitness and its world-frame waypoints."""
    length = float(np.linalg.norm(goal - start)) / params.scale
    local = to_path_frame(obstacles, start, goal) / params.scale
    problem = LiChenProblem(
        local, length=length, rho_eff=params.rho_eff, crosspoints=params.crosspoints
    )
    path, fitness = plan(problem, rng, params.iterations, n_particles=params.particles)
    points = path_waypoints(path, start, goal, params.spacing_m, scale=params.scale)
    return path, fitness, points


@register_stack(
    "path_follower",
    PathFollowerParams,
    doc="plan a Li-Chen PSO polynomial path at start, track it (Kanayama), broadcast pose",
    needs=("goal",),
    broadcasts=True,
)  # needs: plans one path to the goal at start
class PathFollower(Agent):
    def __init__(self, context: AgentContext, params: PathFollowerParams) -> None:
        super().__init__(context, params)
        if context.goal is None:
            raise ValueError("path_follower needs a goal")
        self.estimator = context.new_estimator()
        self.tracker: PathTracker | None = None
        self.path: PolynomialPath | None = None
        self.fitness = float("nan")

    def _plan(self) -> np.ndarray:
        """Plan the path (once, at the first tick) and return its world-frame waypoints."""
        start = self.context.start_pose.xy
        goal = np.asarray(self.context.goal, dtype=float)
        obstacles = np.asarray(self.params.obstacles, dtype=float).reshape(-1, 2)
        self.path, self.fitness, points = plan_path(
            start, goal, obstacles, self.params, self.context.rng
        )
        return points

    def plan_stats(self) -> dict[str, float]:
        """The first tick's telemetry: the plan's iterations, coefficients and fitness."""
        assert self.path is not None
        return {"iterations": float(self.params.iterations), "a5": self.path.a5,
                "a3": self.path.a3, "fitness": self.fitness}  # fmt: skip

    def tick(self, obs: Observation) -> AgentOutput:
        pose = self.estimator.update(obs)
        stats: dict[str, float] = {}
        if self.tracker is None:
            points = self._plan()
            self.tracker = PathTracker(
                points, self.params.speed_mps, self.params.gains, self.params.max_lead_m
            )
            stats = self.plan_stats()
        assert self.tracker is not None
        goal = self.context.goal
        assert goal is not None  # registered with needs=("goal",)
        near = np.hypot(goal[0] - pose.x, goal[1] - pose.y) <= 0.5 * self.context.goal_tolerance
        if self.tracker.finished and near:
            command, mode = STOP, "at_goal"
        else:
            twist = self.tracker.command(pose, obs.dt)
            command, mode = twist_to_wheels(twist, self.context.geometry), "track"
        sent = wheels_to_twist(command, self.context.geometry)
        broadcast = StateMessage(pose, sent)
        ref, _ = self.tracker.path.pose_at(self.tracker.progress_m)
        error = float(np.hypot(ref[0] - pose.x, ref[1] - pose.y))
        stats |= {"ref_x": float(ref[0]), "ref_y": float(ref[1]), "error_m": error}
        return AgentOutput(command, broadcast=broadcast, mode=mode, estimate=pose, stats=stats)
