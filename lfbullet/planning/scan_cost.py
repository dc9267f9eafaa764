"""Tutuko et al. 2019's per-step route fitness: distance to the goal plus a penalty from this scan.

Each particle is a candidate next position w of the robot at p. Tutuko et al. (2019, "Route
optimization of non-holonomic leader-follower control using dynamic particle swarm optimization")
optimise the leader's next move but do not print their fitness; this is our reconstruction in
the usual per-step form of PSO robot navigation:

    f(w) = ||w − g|| − ||p − g||                              progress towards the goal g
         + λ_obs · Σ_k max(0, r_safe − ||w − o_k||)²           obstacle points o_k of this scan
         + λ_obs · Σ_k max(0, r_pass − d(o_k, [p, w]))²        the move itself must pass clear
         + λ_step · max(0, ||w − p|| − r_step)²                the move must fit one step

The obstacle points are the ring hits of the latest scan in the world frame (from the robot's own
pose estimate), team mates excluded; d(o, [p, w]) is the distance from a point to the straight
move (the segment p → w). The paper's swarm plans "the path to the target without collision", so
the move, not only its end, is checked: with the end alone the best waypoint beside the end of a
thin wall lies past it, the straight move to it grazes the wall's corner, the robot's front
stop halts it there and the waypoint, on the same scan, never changes (a dead-lock the stall test
then reports as failure; a swarm that converges well finds that waypoint most often). r_pass is
about the robot's body radius plus its stopping distance.

There is no memory of earlier scans and no geodesic, so a concave obstacle between the robot and
the goal is a local minimum the robot drives into: the premature convergence Tutuko et al. 2019
reports for OPSO. The points and the (particles × points) work arrays live in buffers allocated
once, so a tick allocates only per-particle vectors (the per-tick memory Table I reports).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfbullet.core.schema import spec_field
from lfbullet.core.types import Pose2D, RangeScan


@dataclass(frozen=True)
class ScanCostParams:
    obstacle_weight: float = spec_field(
        100.0, doc="λ_obs: weight of the squared intrusion into r_safe", unit="1/m", ge=0.0
    )
    safe_m: float = spec_field(
        0.12, doc="r_safe: obstacle points closer than this to a candidate cost", unit="m", gt=0.0
    )
    pass_m: float = spec_field(
        0.06,
        doc="r_pass: obstacle points closer than this to the straight move p → w cost",
        unit="m",
        ge=0.0,
    )
    step_weight: float = spec_field(
        100.0, doc="λ_step: weight of the squared overshoot of the step radius", unit="1/m", ge=0.0
    )


class ScanCost:
    """f(w) over the latest scan's obstacle points; see the module docstring."""

    def __init__(self, params: ScanCostParams, rays: int, rows: int) -> None:
        """``rays``: the ring's rays; ``rows``: the most candidates one call evaluates."""
        self.params = params
        self._points = np.empty((max(rays, 1), 2))
        self.points = self._points[:0]
        self._hit_rays = np.zeros(max(rays, 1), dtype=bool)
        self._work = np.empty((6, rows, max(rays, 1)))

    def update(self, pose: Pose2D, scan: RangeScan, ignore: np.ndarray | None = None) -> bool:
        """Take this scan's hits as the obstacle points; True if the set of hit rays changed."""
        heading = scan.angles + pose.yaw
        reach = scan.origin_radius_m + scan.ranges
        hx, hy = pose.x + reach * np.cos(heading), pose.y + reach * np.sin(heading)
        keep = scan.hits.copy()
        if ignore is not None and len(ignore):
            near = np.hypot(hx[:, None] - ignore[None, :, 0], hy[:, None] - ignore[None, :, 1])
            keep &= ~np.any(near < ignore[None, :, 2], axis=1)
        if len(keep) > len(self._points):
            self._points = np.empty((len(keep), 2))
            self._hit_rays = np.zeros(len(keep), dtype=bool)
            self._work = np.empty((6, self._work.shape[1], len(keep)))
        k = int(keep.sum())
        self._points[:k, 0] = hx[keep]
        self._points[:k, 1] = hy[keep]
        self.points = self._points[:k]
        rays = self._hit_rays[: len(keep)]
        changed = bool(np.any(rays != keep))
        rays[:] = keep
        return changed

    def __call__(
        self, x: np.ndarray, pose: Pose2D, goal: tuple[float, float], step_m: float
    ) -> np.ndarray:
        """f of the candidate rows of x (world frame), vectorised over particles and points."""
        p = self.params
        gx, gy = goal
        f = np.hypot(x[:, 0] - gx, x[:, 1] - gy) - np.hypot(pose.x - gx, pose.y - gy)
        overshoot = np.maximum(np.hypot(x[:, 0] - pose.x, x[:, 1] - pose.y) - step_m, 0.0)
        f += p.step_weight * overshoot * overshoot
        n, k = len(x), len(self.points)
        if k:
            if n > self._work.shape[1]:
                self._work = np.empty((6, n, self._work.shape[2]))
            # (n, k) work arrays and every operation between equal shapes: numpy materialises a
            # broadcast operand of a ufunc into a temporary of the full shape, copyto does not.
            mx, my, ox, oy, u, v = self._work[:, :n, :k]
            np.copyto(mx, x[:, 0, None] - pose.x)  # the moves w − p
            np.copyto(my, x[:, 1, None] - pose.y)
            np.copyto(ox, self.points[None, :, 0] - pose.x)  # the obstacle points o − p
            np.copyto(oy, self.points[None, :, 1] - pose.y)
            penalty = _squared_intrusion(
                np.subtract(mx, ox, out=u), np.subtract(my, oy, out=v), p.safe_m
            )
            # Closest point of the segment to each obstacle point: p + t (w − p), t in [0, 1].
            t = np.multiply(mx, ox, out=u)
            t += np.multiply(my, oy, out=v)
            np.multiply(mx, mx, out=v)
            v += np.multiply(my, my, out=ox)
            np.maximum(v, 1e-12, out=v)
            t /= v
            np.clip(t, 0.0, 1.0, out=t)
            np.copyto(ox, self.points[None, :, 0] - pose.x)  # (ox was scratch)
            mx *= t
            mx -= ox
            my *= t
            my -= oy
            penalty += _squared_intrusion(mx, my, p.pass_m)
            f += p.obstacle_weight * penalty
        return f


def _squared_intrusion(dx: np.ndarray, dy: np.ndarray, radius: float) -> np.ndarray:
    """Σ over points of max(0, radius − ||(dx, dy)||)² per row; overwrites dx."""
    np.hypot(dx, dy, out=dx)
    np.subtract(radius, dx, out=dx)
    np.maximum(dx, 0.0, out=dx)
    np.multiply(dx, dx, out=dx)
    return dx.sum(axis=1)
