"""On-board route planner of the leader (Tutuko et al. 2019): a swarm picks the next waypoint each
tick.

Each control tick the planner

1. adds the ring scan (if one arrived) to its obstacle memory (:mod:`lfbullet.planning.grid`),
   an evidence grid of fixed size with a geodesic cost-to-goal relaxed incrementally;
2. moves the swarm's box to the disc of radius ``step_radius_m`` around the pose estimate
   (``Swarm.set_bounds``: no reallocation, the swarm is kept — a warm start) and tells the swarm
   the landscape changed (the robot moved; on a change of the sensed map the variant's schedule
   restarts too, so DPSO re-diversifies when an obstacle appears or moves);
3. runs exactly ``iterations_per_tick`` ask/tell rounds of the configured variant (OPSO, GPSO or
   DPSO, docs/algorithms.md §1–2) on the cost of a candidate waypoint w (vectorised over particles):

       J(w) = w_progress·(D(w) − D(p))             progress: geodesic cost-to-goal D, sensed map
            + w_block·(blocked samples on p→w)     clearance: the straight move must stay free
            + w_turn·R·(1 − cos Δθ)                 non-holonomic reachability: turning costs
            + w_smooth·R·(1 − cos Δφ)               smoothness: change of the waypoint direction

   where Δθ is the bearing of w from the robot's heading and Δφ the change of that bearing from
   the previous waypoint's; D already rises near obstacles (clearance cost) and is infinite
   inside the inflation radius;
4. returns the projected best position as the waypoint.

With ``cost: paper`` step 1 keeps only the latest scan's hits and step 3 minimises Tutuko et al.
2019's
kind of fitness instead (:mod:`lfbullet.planning.scan_cost`): Euclidean distance to the goal
plus an obstacle penalty, no memory, no geodesic. It reproduces the paper's experiment, local
minima included; the geodesic cost (default) is the product planner.

The warm start keeps the swarm in world coordinates and clips it into the moved box; particles
the box leaves behind land on its trailing edge, which keeps some spread for OPSO (w = 1) and
DPSO (re-initialisation). Keeping the swarm in robot coordinates instead (moving it with the
robot) was tried and made OPSO stall at walls on three of four worlds. Krohling's GPSO has no
velocity memory, so its swarm collapses onto its best point within a few seconds (spread exactly
zero); the robot then drives onto that point and stops, and the stall detector reports failure.
That is the premature convergence Tutuko et al. 2019 sets out to cure, shown here without a remedy.

The memory starts empty (unseen cells are passable at ``grid.unknown_cost`` times the cost of
seen free space, 1 by default: taken as free) unless ``map_known`` is set and the agent was handed
the world's static layout, which then pre-fills it.

The memory that escapes U-traps is the geodesic field D: a greedy descent of Euclidean distance
sits in the trap, but D inside the trap grows as soon as its walls are sensed, so the best
waypoint turns round and leaves. The planner never circles silently: if D at the robot has not
improved by ``progress_m`` for ``stall_s`` seconds (reset when new obstacles raise D), or if the
robot has stayed within ``stuck_m`` of one point for that long, it reports failure. The second test
is needed because map changes near a stuck robot (a team mate or a moving obstacle passing by)
raise and lower D and so look like progress to the first.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from lfbullet.core.layout import ArenaSpec, ObstacleSpec
from lfbullet.core.robot_model import RingSpec
from lfbullet.core.schema import spec_field
from lfbullet.core.types import Pose2D, RangeScan
from lfbullet.planning.grid import GridParams, SensedGrid
from lfbullet.planning.scan_cost import ScanCost, ScanCostParams
from lfbullet.pso.swarm import Swarm
from lfbullet.pso.variants import VARIANTS

PlannerName = Literal["opso", "gpso", "gpso_inertia", "dpso"]
CostName = Literal["geodesic", "paper"]
_SAMPLES = 4  # points checked along the straight move to a candidate waypoint
_UNREACHABLE_M = 1.0  # cost-to-goal excess given to candidates the geodesic cannot reach


@dataclass(frozen=True)
class RouteParams:
    planner: PlannerName = spec_field(
        "dpso",
        doc="swarm variant: opso, gpso (Krohling), gpso_inertia (Gaussian with inertia) or dpso",
    )
    cost: CostName = spec_field(
        "geodesic",
        doc="waypoint cost: geodesic (obstacle memory, cost-to-goal) or paper (distance to the"
        " goal plus a penalty from the latest scan, no memory: Tutuko et al. 2019's experiment)",
    )
    particles: int = spec_field(30, doc="swarm size", ge=2, le=10_000)
    iterations_per_tick: int = spec_field(
        5, doc="swarm iterations run every control tick", ge=1, le=10_000
    )
    schedule_iterations: int = spec_field(
        1000,
        doc="T of the variant's schedule (DPSO's w and c1, c2 run over T iterations)",
        ge=1,
        le=10_000_000,
    )
    step_radius_m: float = spec_field(
        0.15, doc="waypoints lie within this distance", unit="m", gt=0.0
    )
    w_progress: float = spec_field(1.0, doc="weight of progress (geodesic cost-to-goal)", ge=0.0)
    w_block: float = spec_field(
        1.0, doc="cost of each blocked sample on the way to a waypoint", ge=0.0
    )
    w_turn: float = spec_field(0.3, doc="weight of the turn needed to face the waypoint", ge=0.0)
    w_smooth: float = spec_field(0.2, doc="weight of the change of waypoint direction", ge=0.0)
    progress_m: float = spec_field(
        0.05, doc="cost-to-goal decrease that counts as progress", unit="m", ge=0.0
    )
    stall_s: float = spec_field(
        40.0, doc="report failure after this long without progress", unit="s", gt=0.0
    )
    stuck_m: float = spec_field(
        0.1, doc="report failure after stall_s within this distance of one point", unit="m", ge=0.0
    )
    grid: GridParams = spec_field(factory=GridParams, doc="obstacle memory (cost: geodesic)")
    paper: ScanCostParams = spec_field(
        factory=ScanCostParams, doc="per-step fitness of cost: paper"
    )
    map_known: bool = spec_field(
        False, doc="start with the world's static obstacles and walls in the obstacle memory"
    )


@dataclass(frozen=True, slots=True)
class RouteStep:
    """One tick's outcome: the waypoint (world frame), its cost and the planner's state."""

    waypoint: tuple[float, float]
    cost: float
    distance_to_goal: float
    iterations: int
    failed: bool
    map_changed: bool


class RoutePlanner:
    """The leader's planner; see the module docstring."""

    def __init__(
        self,
        params: RouteParams,
        start: Pose2D,
        goal: tuple[float, float],
        control_dt: float,
        rng: np.random.Generator,
        known: tuple[ArenaSpec, tuple[ObstacleSpec, ...]] | None = None,
        ring: RingSpec | None = None,
    ) -> None:
        self.params = p = params
        self.goal = goal
        self.control_dt = control_dt
        rays = (len(ring.angles) if ring.angles else ring.rays) if ring is not None else 0
        self.grid: SensedGrid | None = None
        self.scan_cost: ScanCost | None = None
        if p.cost != "paper":
            centre = (0.5 * (start.x + goal[0]), 0.5 * (start.y + goal[1]))
            self.grid = SensedGrid(p.grid, centre, goal)
            if known is not None:
                self.grid.preload(*known)
            if ring is not None:
                self.grid.reserve_scan(rays, ring.range_m)
        self._lo, self._hi = np.empty(2), np.empty(2)
        self._set_box(start)
        variant = VARIANTS[p.planner]()
        self.swarm = Swarm(
            variant, self._lo, self._hi, p.particles, rng, budget=p.schedule_iterations
        )
        if p.cost == "paper":
            self.scan_cost = ScanCost(p.paper, rays, self.swarm.max_rows)
        self._frac = (np.arange(1, _SAMPLES + 1) / _SAMPLES)[None, :]
        self._pose = start
        self._prev_bearing = start.yaw
        self._best_d = math.inf
        self._since_progress = 0.0
        self._last_d = math.inf
        self._d_here = math.inf
        self._anchor = (start.x, start.y)
        self._since_moved = 0.0
        self._ref = math.hypot(goal[0] - start.x, goal[1] - start.y)
        self._radius = p.step_radius_m

    def _set_box(self, pose: Pose2D) -> None:
        r = self.params.step_radius_m
        self._lo[:] = pose.x - r, pose.y - r
        self._hi[:] = pose.x + r, pose.y + r

    @property
    def box(self) -> tuple[np.ndarray, np.ndarray]:
        """The swarm's current search box (lower, upper corners; world frame, read-only use)."""
        return self._lo, self._hi

    def _project(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Candidate rows pulled into the step disc around the pose: (dx, dy) offsets."""
        dx = x[:, 0] - self._pose.x
        dy = x[:, 1] - self._pose.y
        norm = np.hypot(dx, dy)
        scale = np.minimum(1.0, self._radius / np.maximum(norm, 1e-9))
        return dx * scale, dy * scale

    def cost(self, x: np.ndarray) -> np.ndarray:
        """J (or the paper's f) of candidate waypoints (rows of x), see the module docstring."""
        if self.scan_cost is not None:
            return self.scan_cost(x, self._pose, self.goal, self._radius)
        p, pose, grid = self.params, self._pose, self.grid
        assert grid is not None
        dx, dy = self._project(x)
        wx, wy = pose.x + dx, pose.y + dy
        d = grid.distance_at(wx, wy)
        # Unreachable candidates cost more than any one-step move (a constant within the tick).
        np.copyto(d, self._ref + _UNREACHABLE_M, where=~np.isfinite(d))
        sx = pose.x + dx[:, None] * self._frac
        sy = pose.y + dy[:, None] * self._frac
        blocked = grid.lookup(grid.cost, sx.ravel(), sy.ravel())
        n_blocked = np.isinf(blocked).reshape(sx.shape).sum(axis=1)
        bearing = np.arctan2(dy, dx)
        turn = 1.0 - np.cos(bearing - pose.yaw)
        swing = 1.0 - np.cos(bearing - self._prev_bearing)
        r = self._radius
        return (
            p.w_progress * (d - self._ref)
            + p.w_block * n_blocked
            + p.w_turn * r * turn
            + p.w_smooth * r * swing
        )

    def step(
        self, pose: Pose2D, scan: RangeScan | None, ignore: np.ndarray | None = None
    ) -> RouteStep:
        """One control tick (see the module docstring); ``ignore`` as in SensedGrid.integrate."""
        p, grid, swarm = self.params, self.grid, self.swarm
        self._pose = pose
        if grid is None:  # cost: paper — this scan only, Euclidean progress
            assert self.scan_cost is not None
            changed = scan is not None and self.scan_cost.update(pose, scan, ignore)
            self._d_here = math.hypot(self.goal[0] - pose.x, self.goal[1] - pose.y)
        else:
            changed = scan is not None and grid.integrate(pose, scan, ignore)
            grid.relax()
            self._d_here = float(grid.distance_at(np.array([pose.x]), np.array([pose.y]))[0])
        if math.isfinite(self._d_here):
            self._ref = self._d_here
        self._set_box(pose)
        swarm.set_bounds(self._lo, self._hi)
        swarm.notify_change(restart_schedule=changed)
        for _ in range(p.iterations_per_tick):
            swarm.tell(self.cost(swarm.ask()))
        dx, dy = self._project(swarm.gbest[None, :])
        waypoint = (pose.x + float(dx[0]), pose.y + float(dy[0]))
        if math.hypot(float(dx[0]), float(dy[0])) > 1e-6:
            self._prev_bearing = math.atan2(float(dy[0]), float(dx[0]))
        stalled, stuck = self._stalled(changed), self._stuck(pose)  # both keep their clocks
        return RouteStep(
            waypoint=waypoint,
            cost=float(swarm.gbest_f),
            distance_to_goal=self._d_here,
            iterations=p.iterations_per_tick,
            failed=stalled or stuck,
            map_changed=changed,
        )

    def arrived(self) -> None:
        """The robot is at its goal (and not stepping the planner): restart both failure clocks."""
        self._since_progress = self._since_moved = 0.0

    def _stuck(self, pose: Pose2D) -> bool:
        """True once the robot has stayed within stuck_m of one point for stall_s seconds."""
        if math.dist(self._anchor, (pose.x, pose.y)) > self.params.stuck_m:
            self._anchor = (pose.x, pose.y)
            self._since_moved = 0.0
        else:
            self._since_moved += self.control_dt
        return self._since_moved >= self.params.stall_s

    def _stalled(self, changed: bool) -> bool:
        """True once D at the robot has not improved by progress_m for stall_s seconds."""
        d = self._d_here
        if changed and math.isfinite(d) and d > self._last_d + self.params.progress_m:
            self._best_d = d  # newly sensed obstacles raised the cost-to-goal: a fresh start
        self._last_d = d
        if d < self._best_d - self.params.progress_m:
            self._best_d = d
            self._since_progress = 0.0
        else:
            self._since_progress += self.control_dt
        return self._since_progress >= self.params.stall_s
