"""Shortest collision-free path on the true map, the yardstick of path-length ratios (Tutuko et al.
2019).

The static obstacles and walls are rasterised on a fine grid (1 cm by default) and inflated by the
robot radius — a cell is free when the robot's centre may stand there — using vectorised signed
distances. A* (heap-based, 8-connected, octile heuristic) finds a grid path, which is then
shortened greedily by line of sight (a vectorised segment test), so the length reported is
close to the any-angle shortest path rather than the 4–8 % longer grid path.
Moving obstacles are ignored: the shortest path is that of the static map.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import numpy as np

from lfbullet.core.layout import ArenaSpec, ObstacleSpec, signed_distance
from lfbullet.core.robot_model import EPUCK

_MOVES = ((0, 1), (0, -1), (1, 0), (-1, 0), (1, 1), (1, -1), (-1, 1), (-1, -1))


@dataclass(frozen=True)
class FreeMap:
    """Free-space grid: ``free[row, col]`` is centred at origin + (col + ½, row + ½)·cell_m."""

    free: np.ndarray
    origin: tuple[float, float]
    cell_m: float

    def cell(self, xy: tuple[float, float]) -> tuple[int, int]:
        return (
            int(math.floor((xy[1] - self.origin[1]) / self.cell_m)),
            int(math.floor((xy[0] - self.origin[0]) / self.cell_m)),
        )

    def centre(self, rc: tuple[int, int]) -> tuple[float, float]:
        return (
            self.origin[0] + (rc[1] + 0.5) * self.cell_m,
            self.origin[1] + (rc[0] + 0.5) * self.cell_m,
        )

    def segment_free(self, a: tuple[float, float], b: tuple[float, float]) -> bool:
        """True if every cell sampled at half-cell steps on the segment a→b is free."""
        k = max(2, int(math.ceil(2.0 * math.hypot(b[0] - a[0], b[1] - a[1]) / self.cell_m)) + 1)
        s = np.linspace(0.0, 1.0, k)
        cols = np.floor((a[0] + s * (b[0] - a[0]) - self.origin[0]) / self.cell_m).astype(int)
        rows = np.floor((a[1] + s * (b[1] - a[1]) - self.origin[1]) / self.cell_m).astype(int)
        n_r, n_c = self.free.shape
        if np.any((rows < 0) | (rows >= n_r) | (cols < 0) | (cols >= n_c)):
            return False
        return bool(np.all(self.free[rows, cols]))


def free_map(
    arena: ArenaSpec,
    obstacles: tuple[ObstacleSpec, ...],
    cell_m: float = 0.01,
    inflate_m: float = EPUCK.body_radius_m,
) -> FreeMap:
    """The static free space for the robot centre (static obstacles and walls inflated);
    moving obstacles (those with ``motion``) are left out."""
    half = 0.5 * np.asarray(arena.size, dtype=float)
    n_c, n_r = (int(math.ceil(2.0 * h / cell_m)) for h in half)
    xs = -half[0] + (np.arange(n_c) + 0.5) * cell_m
    ys = -half[1] + (np.arange(n_r) + 0.5) * cell_m
    gx, gy = np.meshgrid(xs, ys)
    points = np.column_stack([gx.ravel(), gy.ravel()])
    gap = np.full(len(points), np.inf)
    for obstacle in obstacles:
        if obstacle.motion is None:
            assert obstacle.center is not None
            np.minimum(gap, signed_distance(points, obstacle, np.asarray(obstacle.center)), out=gap)
    if arena.walls:
        np.minimum(gap, np.min(half - np.abs(points), axis=1), out=gap)
    return FreeMap(gap.reshape(n_r, n_c) > inflate_m, (-half[0], -half[1]), cell_m)


def astar(
    fmap: FreeMap, start: tuple[float, float], goal: tuple[float, float]
) -> list[tuple[float, float]] | None:
    """Grid A* from start to goal (world points); None if the goal cannot be reached."""
    free = fmap.free
    n_r, n_c = free.shape
    s, g = fmap.cell(start), fmap.cell(goal)
    for r, c in (s, g):
        if not (0 <= r < n_r and 0 <= c < n_c and free[r, c]):
            return None
    cost = np.full(free.shape, np.inf)
    parent = np.full(free.shape, -1, dtype=np.int64)
    cost[s] = 0.0
    sqrt2 = math.sqrt(2.0)

    def h(r: int, c: int) -> float:
        dr, dc = abs(r - g[0]), abs(c - g[1])
        return (dr + dc) + (sqrt2 - 2.0) * min(dr, dc)

    heap = [(h(*s), 0.0, s[0], s[1])]
    while heap:
        _, d, r, c = heapq.heappop(heap)
        if (r, c) == g:
            break
        if d > cost[r, c]:
            continue
        for dr, dc in _MOVES:
            rr, cc = r + dr, c + dc
            if not (0 <= rr < n_r and 0 <= cc < n_c) or not free[rr, cc]:
                continue
            if dr and dc and not (free[r + dr, c] and free[r, c + dc]):
                continue  # no corner cutting
            nd = d + (sqrt2 if dr and dc else 1.0)
            if nd < cost[rr, cc]:
                cost[rr, cc] = nd
                parent[rr, cc] = r * n_c + c
                heapq.heappush(heap, (nd + h(rr, cc), nd, rr, cc))
    if not math.isfinite(cost[g]):
        return None
    cells = [g]
    while cells[-1] != s:
        k = int(parent[cells[-1]])
        cells.append((k // n_c, k % n_c))
    points = [start, *(fmap.centre(rc) for rc in reversed(cells[1:-1])), goal]
    return shortcut(fmap, points)


def shortcut(fmap: FreeMap, points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """Greedy line-of-sight shortening: from each kept point jump to the farthest visible one."""
    out = [points[0]]
    i = 0
    while i < len(points) - 1:
        lo, hi = i + 1, len(points) - 1
        while lo < hi:  # binary search for the farthest visible point (visibility is near-monotone)
            mid = (lo + hi + 1) // 2
            if fmap.segment_free(points[i], points[mid]):
                lo = mid
            else:
                hi = mid - 1
        out.append(points[lo])
        i = lo
    return out


def path_length(points: list[tuple[float, float]]) -> float:
    return float(sum(math.dist(a, b) for a, b in zip(points[:-1], points[1:], strict=True)))


def shortest_path_length(
    arena: ArenaSpec,
    obstacles: tuple[ObstacleSpec, ...],
    start: tuple[float, float],
    goal: tuple[float, float],
    tolerance: float,
    cell_m: float = 0.01,
) -> float | None:
    """Length (m) of the shortest collision-free path from ``start`` into the goal disc (to its
    centre minus ``tolerance``), or None if there is none."""
    path = astar(free_map(arena, obstacles, cell_m), start, goal)
    if path is None:
        return None
    return max(0.0, path_length(path) - tolerance)
