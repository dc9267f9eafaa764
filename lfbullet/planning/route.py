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

With ``cost: global`` (:mod:`lfbullet.planning.global_route`) a particle is a whole route instead:
K via-points anywhere in the map's box (the known arena, else the obstacle memory's square), the
route start → via-points → goal scored by its cost on the obstacle memory (the known map when the
world gives one, what the ring has sensed otherwise). The swarm plans in *events*: one begins on
the first tick and whenever a map change makes the rest of the followed route dearer by
``global_route.replan_m``; it runs ``iterations_per_tick`` iterations a tick until its best route
has not improved by ``converge_m`` for ``patience`` iterations or ``global_route.iterations``
(1000, the paper's maximum) are spent; then the swarm rests and the leader follows the route (a
carrot ``step_radius_m`` ahead on it, pulled nearer if the straight move to it is blocked). While an
event runs the leader follows the best route so far. Each event restarts the variant's schedule and
re-evaluates the swarm's bests on the new problem; DPSO also re-initialises 30 % of its particles
uniformly over the whole box (its change response), OPSO and the Gaussian swarms keep theirs.
:class:`PlanningEvents` counts events, their iterations and their iterations to convergence.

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

import numpy as np

from lfbullet.core.layout import ArenaSpec, ObstacleSpec
from lfbullet.core.robot_model import RingSpec
from lfbullet.core.types import Pose2D, RangeScan
from lfbullet.planning.global_route import (
    PlanningEvents,
    RouteCost,
    along,
    project,
    remaining_length,
)
from lfbullet.planning.grid import SensedGrid
from lfbullet.planning.route_params import RouteParams
from lfbullet.planning.scan_cost import ScanCost
from lfbullet.pso.swarm import Swarm
from lfbullet.pso.variants import VARIANTS

_SAMPLES = 4  # points checked along the straight move to a candidate waypoint
_UNREACHABLE_M = 1.0  # cost-to-goal excess given to candidates the geodesic cannot reach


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
            self.grid = SensedGrid(p.grid, centre, goal, geodesic=p.cost != "global")
            if known is not None:
                self.grid.preload(*known)
            if ring is not None:
                self.grid.reserve_scan(rays, ring.range_m)
        self.route_cost: RouteCost | None = None
        self.events = PlanningEvents()
        dims = 2 * p.global_route.via_points if p.cost == "global" else 2
        self._lo, self._hi = np.empty(dims), np.empty(dims)
        if p.cost == "global":
            assert self.grid is not None
            self._global_box(known[0] if known is not None else None)
        else:
            self._set_box(start)
        variant = VARIANTS[p.planner]()
        self.swarm = Swarm(
            variant, self._lo, self._hi, p.particles, rng, budget=p.schedule_iterations
        )
        if p.cost == "paper":
            self.scan_cost = ScanCost(p.paper, rays, self.swarm.max_rows)
        if p.cost == "global":
            assert self.grid is not None
            self.route_cost = RouteCost(p.global_route, self.grid, self.swarm.max_rows)
        k = p.global_route.via_points
        self._start = np.array([start.x, start.y])
        self._goal = np.array(goal, dtype=float)
        self._route = np.empty((k + 2, 2))  # the route followed: start, via-points, goal
        self._segment = 0
        self._planning = False
        self._event_iters = self._event_last = 0
        self._event_best = math.inf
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

    def _global_box(self, arena: ArenaSpec | None) -> None:
        """The whole search space: the known arena (inset by the inflation radius), else the
        obstacle memory's square; the same box for every via-point."""
        grid = self.grid
        assert grid is not None
        if arena is not None:
            inset = grid.params.block_m
            half = np.array(arena.size, dtype=float) / 2.0 - inset
            lo, hi = -half, half
        else:
            lo, hi = grid.origin, grid.origin + grid.n * grid.cell
        k = self.params.global_route.via_points
        self._lo[:] = np.tile(lo, k)
        self._hi[:] = np.tile(hi, k)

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
        """J (or the paper's f) of candidate waypoints (rows of x), see the module docstring;
        with ``cost: global`` the rows are whole routes from the planning event's start."""
        if self.route_cost is not None:
            return self.route_cost(x, self._start, self._goal)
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
        if self.route_cost is not None:
            return self._step_global(pose, scan, ignore)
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

    # -- cost: global ------------------------------------------------------------------------
    def _step_global(
        self, pose: Pose2D, scan: RangeScan | None, ignore: np.ndarray | None
    ) -> RouteStep:
        """Sense; start a planning event (first tick, or the map change made the rest of the
        route dearer); run this tick's share of the event; follow the best route."""
        p, g, grid, swarm = self.params, self.params.global_route, self.grid, self.swarm
        rc = self.route_cost
        assert grid is not None and rc is not None
        here = (pose.x, pose.y)
        rest_before = self._rest_cost(here) if self.events.started else math.inf
        changed = scan is not None and grid.integrate(pose, scan, ignore)
        replan = not self.events.started
        if changed and self._planning:
            swarm.notify_change()  # the map moved under the event: re-evaluate, re-diversify
            self._event_best, self._event_last = math.inf, self._event_iters
        elif changed and not replan and self._rest_cost(here) > rest_before + g.replan_m:
            replan = True  # (before the first event there is no route to cost yet)
        if replan:
            self._start_event(pose)
        ran = 0
        if self._planning:
            ran = min(p.iterations_per_tick, g.iterations - self._event_iters)
            for _ in range(ran):
                swarm.tell(self.cost(swarm.ask()))
                self._event_iters += 1
                if swarm.gbest_f < self._event_best - g.converge_m:
                    self._event_best, self._event_last = swarm.gbest_f, self._event_iters
            self._set_route()
            if (
                self._event_iters - self._event_last >= g.patience
                or self._event_iters >= g.iterations
            ):
                self._planning = False
                self.events.finished(self._event_iters, self._event_last)
                if rc.crosses_blocked(self._route):
                    # The search ended on a route through a blocked cell (a local minimum of
                    # J): plan again from here at once (DPSO re-initialises part of its swarm
                    # over the whole space; the others restart their schedule).
                    self._start_event(pose)
        route = self._route
        segment, t = project(route, 0 if self._planning else self._segment, here)
        if not self._planning:
            self._segment = segment
        self._d_here = remaining_length(route, segment, t) + math.dist(
            here, tuple(route[segment] + t * (route[segment + 1] - route[segment]))
        )
        arc = p.step_radius_m
        waypoint = along(route, segment, t, arc)
        for _ in range(3):  # the straight move to the waypoint must stay free
            if not rc.blocked(here, waypoint):
                break
            arc *= 0.5
            waypoint = along(route, segment, t, arc)
        stalled, stuck = self._stalled(replan), self._stuck(pose)
        return RouteStep(
            waypoint=waypoint,
            cost=float(swarm.gbest_f),
            distance_to_goal=self._d_here,
            iterations=ran,
            failed=stalled or stuck,
            map_changed=changed,
        )

    def _start_event(self, pose: Pose2D) -> None:
        """A new planning event from the robot's position: the schedule restarts and the
        swarm's bests are re-evaluated on the new problem (DPSO re-initialises part of its
        swarm over the whole space, its response to a change)."""
        self._start[:] = pose.x, pose.y
        self.swarm.notify_change(restart_schedule=True)
        self.events.started += 1
        self._planning = True
        self._event_iters = self._event_last = 0
        self._event_best = math.inf
        self._segment = 0
        if self.swarm.rounds == 0:  # the route the first tick follows: straight to the goal
            self._route[0] = self._start
            self._route[1:] = self._goal

    def _set_route(self) -> None:
        """The followed route := the event's start, the swarm's best via-points, the goal."""
        k = self.params.global_route.via_points
        self._route[0] = self._start
        self._route[1 : k + 1] = self.swarm.gbest.reshape(k, 2)
        self._route[k + 1] = self._goal

    def _rest_cost(self, here: tuple[float, float]) -> float:
        """J of the rest of the followed route: from here through the via-points still ahead."""
        assert self.route_cost is not None
        ahead = self._route[self._segment + 1 :]
        vertices = np.empty((len(ahead) + 1, 2))
        vertices[0] = here
        vertices[1:] = ahead
        return self.route_cost.route_cost(vertices)

    def state_bytes(self) -> int:
        """Bytes of the numpy arrays the planner keeps between ticks (swarm, obstacle memory,
        work buffers): its fixed state, beside the per-tick peak that tracemalloc reports."""
        seen: set[int] = set()
        total = 0
        for owner in (self, self.swarm, self.grid, self.scan_cost, self.route_cost):
            if owner is None:
                continue
            for value in vars(owner).values():
                arrays = value if isinstance(value, list | tuple) else (value,)
                for a in arrays:
                    if isinstance(a, np.ndarray):
                        base = a if a.base is None else a.base
                        if isinstance(base, np.ndarray) and id(base) not in seen:
                            seen.add(id(base))
                            total += base.nbytes
        return total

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
