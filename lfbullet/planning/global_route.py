"""Whole-search-space route fitness (``cost: global``): each particle is a whole route.

Tutuko et al. (2019, "Route optimization of non-holonomic leader-follower control using dynamic
particle swarm optimization") do not print their fitness, but their text reads as a search over
routes in the whole arena, not over the next step: PSO is "based on global information about the
environment"; "if one particle finds the right or a short way to the target, the rest of the
other group will also be able to follow the path immediately, even though they are located far
away in the group"; DPSO is to "enable the global search ability of particles in the whole search
space", its divergence restored "by moving the positions of particles randomly"; the set-up is
"about 50 particles and 1000 maximum iterations" and Table I's "Data (iteration)" counts
599–1035 iterations per run (not the thousands a per-tick count over 15–80 s would give). This
module is that reading: a particle x = (v_1, …, v_K) ∈ R^{2K} holds K via-points anywhere in the
map's box, the route is the polyline s → v_1 → … → v_K → g (s the robot's position when the
planning event began, g the goal), and its fitness is the route's cost on the robot's map:

    J(x) = Σ_segments ||b − a|| · (1/S) Σ_{j<S} min(c(a + (j + ½)/S·(b − a)), c_block)

with c the obstacle memory's cost per metre (:mod:`lfbullet.planning.grid`: 1 in the open,
rising next to obstacles, infinite inside the inflation radius; the world's static layout when
the map is known, what the ring has sensed otherwise, unseen cells passable) and c_block
(``blocked_cost``) the cost per metre charged inside a blocked cell, so a route through a wall is
dearer than any way round it but the fitness stays finite and graded. Cells beyond the memory are
blocked (its border).

S samples per segment (``samples``) are taken at fixed fractions, so every array has a fixed
shape (rows × (K+1) × S), allocated once: one evaluation of the swarm allocates nothing of that
size (docs/architecture.md §7). :class:`RouteCost` also follows a fixed route (:meth:`carrot`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lfbullet.core.schema import spec_field
from lfbullet.planning.grid import SensedGrid


@dataclass(frozen=True)
class GlobalRouteParams:
    via_points: int = spec_field(
        2, doc="K: via-points a particle holds (its route: start, K via-points, goal)", ge=1, le=16
    )
    iterations: int = spec_field(
        1000,
        doc="most swarm iterations of one planning event (the paper's 1000 maximum iterations),"
        " spread over ticks at iterations_per_tick",
        ge=1,
        le=1_000_000,
    )
    patience: int = spec_field(
        100,
        doc="a planning event ends (converged) after this many iterations without the best"
        " route improving by converge_m",
        ge=1,
        le=1_000_000,
    )
    converge_m: float = spec_field(
        1e-3, doc="improvement of the best route cost that counts", unit="m", ge=0.0
    )
    samples: int = spec_field(
        64, doc="S: cost samples per route segment (fixed fractions)", ge=2, le=4096
    )
    blocked_cost: float = spec_field(
        100.0, doc="c_block: cost per metre of route inside a blocked cell", gt=0.0
    )
    replan_m: float = spec_field(
        0.02,
        doc="after a map change, re-plan if the rest of the route now costs this much more",
        unit="m",
        ge=0.0,
    )


class RouteCost:
    """J of via-point routes on a SensedGrid's cost field; buffers for ``rows`` routes."""

    def __init__(self, params: GlobalRouteParams, grid: SensedGrid, rows: int) -> None:
        self.params = p = params
        self.grid = grid
        k, s = p.via_points, p.samples
        self.k = k
        self._pts = np.empty((rows, k + 2, 2))
        self._seg = np.empty((rows, k + 1, 2))
        self._len = np.empty((rows, k + 1))
        shape = (rows, k + 1, s)
        # float32 sample coordinates (cell indices to well under a micrometre over kilometres)
        # and cell indices: 24 bytes a sample in all.
        self._f = np.empty(shape, dtype=np.float32)
        self._col, self._row = np.empty(shape, dtype=np.intp), np.empty(shape, dtype=np.intp)
        self._c = np.empty(shape, dtype=np.float32)
        self._sum = np.empty((rows, k + 1), dtype=np.float32)
        self._step = np.empty((rows, k + 1), dtype=np.float32)
        self._base = np.empty((rows, k + 1), dtype=np.float32)
        self._out = np.empty(rows)
        self._frac = np.empty(shape, dtype=np.float32)
        self._frac[:] = (np.arange(s) + 0.5) / s
        self._one = np.empty((1, 2 * k))

    def __call__(self, x: np.ndarray, start: np.ndarray, goal: np.ndarray) -> np.ndarray:
        """J of the rows of x (each K via-points, world frame); a view into a reused buffer."""
        n, k, g = len(x), self.k, self.grid
        if n > len(self._pts):
            raise ValueError(f"RouteCost sized for {len(self._pts)} rows, got {n}")
        pts, seg, length = self._pts[:n], self._seg[:n], self._len[:n]
        f, col, row, c = self._f[:n], self._col[:n], self._row[:n], self._c[:n]
        pts[:, 0] = start
        pts[:, 1 : k + 1] = x.reshape(n, k, 2)
        pts[:, k + 1] = goal
        np.subtract(pts[:, 1:], pts[:, :-1], out=seg)
        np.hypot(seg[..., 0], seg[..., 1], out=length)
        step, base = self._step[:n], self._base[:n]
        for axis, index in ((0, col), (1, row)):
            # In cell units, float32 on both sides (a mixed-type ufunc buffers a full copy).
            np.divide(seg[..., axis], g.cell, out=step, casting="same_kind")
            np.subtract(pts[:, :-1, axis], g.origin[axis], out=base, casting="same_kind")
            base /= np.float32(g.cell)
            # Same-shape operands only: numpy materialises a broadcast ufunc operand into a
            # temporary of the full shape, np.copyto does not (c is scratch until the lookup).
            np.copyto(f, step[..., None])
            f *= self._frac[:n]
            np.copyto(c, base[..., None])
            f += c
            np.floor(f, out=f)
            np.copyto(index, f, casting="unsafe")
            index += 1
            np.maximum(index, 0, out=index)
            np.minimum(index, g.n + 1, out=index)
        row *= g.width
        row += col
        np.take(g.cost.reshape(-1), row, out=c, mode="clip")  # in range; "raise" buffers
        np.minimum(c, np.float32(self.params.blocked_cost), out=c)
        total = self._sum[:n]
        np.sum(c, axis=2, out=total)
        out = self._out[:n]
        np.multiply(length, total, out=length)
        np.sum(length, axis=1, out=out)
        out /= self.params.samples
        return out

    def route_cost(self, vertices: np.ndarray) -> float:
        """J of one polyline (2 to K+2 vertices): missing via-points repeat the first vertex."""
        m = len(vertices) - 2
        if not 0 <= m <= self.k:
            raise ValueError(f"a route has 2 to {self.k + 2} vertices, got {len(vertices)}")
        one = self._one.reshape(self.k, 2)
        one[: self.k - m] = vertices[0]
        one[self.k - m :] = vertices[1:-1]
        return float(self(self._one, vertices[0], vertices[-1])[0])

    def crosses_blocked(self, vertices: np.ndarray) -> bool:
        """True if one of J's own samples (fractions (j + ½)/S of each segment) of the polyline
        lies in a blocked cell: the route J charged c_block for."""
        a, b = vertices[:-1, None, :], vertices[1:, None, :]
        frac = self._frac[0, 0, :, None].astype(float)  # (S, 1)
        points = (a + frac * (b - a)).reshape(-1, 2)
        return bool(np.isinf(self.grid.lookup(self.grid.cost, points[:, 0], points[:, 1])).any())

    def blocked(self, a: tuple[float, float], b: tuple[float, float], samples: int = 8) -> bool:
        """True if some of ``samples`` points on the segment a → b lies in a blocked cell."""
        t = np.linspace(0.0, 1.0, samples)
        c = self.grid.lookup(self.grid.cost, a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
        return bool(np.isinf(c).any())


def project(vertices: np.ndarray, first: int, point: tuple[float, float]) -> tuple[int, float]:
    """Closest point of the polyline's segments ``first``… to ``point``: (segment, t ∈ [0, 1])."""
    a, b = vertices[first:-1], vertices[first + 1 :]
    d = b - a
    px, py = point
    dd = np.maximum((d * d).sum(axis=1), 1e-12)
    t = np.clip(((px - a[:, 0]) * d[:, 0] + (py - a[:, 1]) * d[:, 1]) / dd, 0.0, 1.0)
    cx, cy = a[:, 0] + t * d[:, 0], a[:, 1] + t * d[:, 1]
    i = int(np.argmin(np.hypot(cx - px, cy - py)))
    return first + i, float(t[i])


def along(vertices: np.ndarray, segment: int, t: float, arc_m: float) -> tuple[float, float]:
    """The point ``arc_m`` further along the polyline from (segment, t); the end if it is nearer."""
    i = segment
    a, b = vertices[i], vertices[i + 1]
    left = (1.0 - t) * math.dist(a, b)
    x = a + t * (b - a)
    while arc_m > left and i + 2 < len(vertices):
        arc_m -= left
        i += 1
        x, left = vertices[i], math.dist(vertices[i], vertices[i + 1])
    b = vertices[i + 1]
    if arc_m >= left:
        return float(b[0]), float(b[1])
    step = (b - x) * (arc_m / max(left, 1e-12))
    return float(x[0] + step[0]), float(x[1] + step[1])


def remaining_length(vertices: np.ndarray, segment: int, t: float) -> float:
    """Length of the polyline from (segment, t) to its end."""
    seg = np.hypot(*np.diff(vertices[segment:], axis=0).T)
    return float((1.0 - t) * seg[0] + seg[1:].sum())


@dataclass(slots=True)
class PlanningEvents:
    """``cost: global``'s planning events: how many began, how many ended (converged or out of
    budget), the iterations the ended ones ran and the iteration each last improved by
    ``converge_m`` (its iterations to convergence)."""

    started: int = 0
    ended: int = 0
    iterations: int = 0
    to_convergence: int = 0

    def finished(self, iterations: int, converged_at: int) -> None:
        self.ended += 1
        self.iterations += iterations
        self.to_convergence += converged_at

    def per_event(self) -> tuple[float, float]:
        """Mean iterations per ended event and mean iterations to convergence (NaN: none)."""
        if not self.ended:
            return math.nan, math.nan
        return self.iterations / self.ended, self.to_convergence / self.ended
