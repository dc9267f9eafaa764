"""The leader's obstacle memory: a fixed-size evidence grid and its geodesic distance-to-goal.

Everything is preallocated when the grid is built and updated in place, so memory does not grow
over a run and a tick allocates only a few small index arrays (DESIGN §7):

- ``evidence`` (uint8 per cell): a ring hit adds ``hit_gain``; a ray passing through a cell
  removes one (free-space clearing), so moving obstacles leave no permanent trail while walls,
  hit over and over, stay; a cell is *occupied* at ``occupied_at`` or more.
- ``clear``: distance (m) from each cell centre to the nearest occupied cell centre (chamfer
  relaxation, capped at ``safe_m``), recomputed only when the occupied set changes.
- ``cost``: traversal cost per metre, 1 in the open, rising near obstacles and infinite inside
  the robot's inflation radius (``block_m``).
- ``dist``: geodesic cost-to-goal over the sensed map, unknown cells assumed free. It is kept
  between ticks and relaxed incrementally (Bellman–Ford sweeps over the 8 neighbour shifts):
  when costs fall the old values are valid upper bounds and relaxation lowers them; when costs
  rise, only cells whose value is at least the smallest value among the changed cells can have
  depended on them, so exactly those are reset before relaxing. A greedy planner descending this
  field cannot be caught in a U-trap: once the trap's walls are sensed, the field inside it
  rises above the way around.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lfbullet.types import Pose2D, RangeScan
from lfbullet.world.spec import spec_field

_SHIFTS = ((0, 1), (0, -1), (1, 0), (-1, 0), (1, 1), (1, -1), (-1, 1), (-1, -1))


@dataclass(frozen=True)
class GridParams:
    cell_m: float = spec_field(0.04, doc="grid cell size of the obstacle memory", unit="m")
    size_m: float = spec_field(
        4.0, doc="side of the square memory, centred between start and goal", unit="m"
    )
    block_m: float = spec_field(
        0.067, doc="cells closer than this to a sensed obstacle are not traversable", unit="m"
    )
    safe_m: float = spec_field(
        0.2, doc="clearance beyond which the cost is that of the open", unit="m"
    )
    clearance_cost: float = spec_field(
        3.0, doc="extra cost per metre next to the blocked zone (falls to 0 at safe_m)"
    )
    hit_gain: int = spec_field(3, doc="evidence a ring hit adds to its cell")
    evidence_max: int = spec_field(20, doc="evidence saturates here")
    occupied_at: int = spec_field(3, doc="a cell with this much evidence is occupied")
    relax_iters: int = spec_field(
        40, doc="most geodesic relaxation sweeps per tick (continued next tick)"
    )


def _shift_slices(dy: int, dx: int, n: int) -> tuple[tuple[slice, slice], tuple[slice, slice]]:
    """(dst, src) slices so that src cell = dst cell + (dy, dx) for every valid cell."""

    def one(d: int) -> tuple[slice, slice]:
        if d > 0:
            return slice(0, n - d), slice(d, n)
        if d < 0:
            return slice(-d, n), slice(0, n + d)
        return slice(0, n), slice(0, n)

    (dy0, sy), (dx0, sx) = one(dy), one(dx)
    return (dy0, dx0), (sy, sx)


class SensedGrid:
    """Evidence grid, clearance, cost and geodesic distance to one goal; see module docstring."""

    def __init__(
        self, params: GridParams, centre: tuple[float, float], goal: tuple[float, float]
    ) -> None:
        self.params = p = params
        n = int(math.ceil(p.size_m / p.cell_m))
        self.n, self.cell = n, p.cell_m
        self.origin = np.array(centre, dtype=float) - 0.5 * n * p.cell_m
        self.evidence = np.zeros((n, n), dtype=np.uint8)
        self.occupied = np.zeros((n, n), dtype=bool)
        self.clear = np.full((n, n), p.safe_m, dtype=np.float32)
        self.cost = np.ones((n, n), dtype=np.float32)
        self._cost_old = np.ones((n, n), dtype=np.float32)
        self.dist = np.full((n, n), np.inf, dtype=np.float32)
        self._prev = np.empty((n, n), dtype=np.float32)
        self._tmp = np.empty((n, n), dtype=np.float32)
        self._mask = np.empty((n, n), dtype=bool)
        self._slices = [_shift_slices(dy, dx, n) for dy, dx in _SHIFTS]
        self._steps = [p.cell_m * math.hypot(dy, dx) for dy, dx in _SHIFTS]
        self._edge = [np.empty_like(self.dist[dst]) for dst, _ in self._slices]
        gi = self.cell_of(np.asarray(goal, dtype=float))
        if gi is None:
            raise ValueError("the goal lies outside the obstacle memory; enlarge size_m")
        self.goal_cell = gi
        self.dist[gi] = 0.0
        self._edges()
        self.converged = False
        self.changes = 0
        self.relax(4 * n)

    # -- geometry ----------------------------------------------------------------------------
    def cell_of(self, xy: np.ndarray) -> tuple[int, int] | None:
        i = np.floor((xy - self.origin) / self.cell).astype(int)
        if np.any(i < 0) or np.any(i >= self.n):
            return None
        return int(i[1]), int(i[0])

    def _indices(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(row, col, inside) for arrays of points; outside points map to cell 0."""
        col = np.floor((x - self.origin[0]) / self.cell).astype(np.intp)
        row = np.floor((y - self.origin[1]) / self.cell).astype(np.intp)
        inside = (col >= 0) & (col < self.n) & (row >= 0) & (row < self.n)
        col[~inside] = 0
        row[~inside] = 0
        return row, col, inside

    def lookup(self, field: np.ndarray, x: np.ndarray, y: np.ndarray, outside: float) -> np.ndarray:
        """Nearest-cell values of ``field`` at points; ``outside`` beyond the memory."""
        row, col, inside = self._indices(x, y)
        values = field[row, col]
        values[~inside] = outside
        return values

    def distance_at(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Geodesic cost-to-goal, bilinear between cell centres (inf where blocked or unknown)."""
        fx = (x - self.origin[0]) / self.cell - 0.5
        fy = (y - self.origin[1]) / self.cell - 0.5
        c0, r0 = np.floor(fx), np.floor(fy)
        ax, ay = fx - c0, fy - r0
        c0 = np.clip(c0.astype(np.intp), 0, self.n - 2)
        r0 = np.clip(r0.astype(np.intp), 0, self.n - 2)
        d = self.dist
        top = d[r0, c0] * (1.0 - ax) + d[r0, c0 + 1] * ax
        bottom = d[r0 + 1, c0] * (1.0 - ax) + d[r0 + 1, c0 + 1] * ax
        with np.errstate(invalid="ignore"):
            value = top * (1.0 - ay) + bottom * ay
        # Next to a blocked cell the blend is inf: fall back to the nearest cell's own value.
        bad = ~np.isfinite(value)
        if np.any(bad):
            value[bad] = self.lookup(d, x[bad], y[bad], np.inf)
        return value

    # -- sensing -----------------------------------------------------------------------------
    def integrate(self, pose: Pose2D, scan: RangeScan, ignore: np.ndarray | None = None) -> bool:
        """Add one ring scan taken at ``pose``; True if the occupied set changed.

        ``ignore`` is an optional (k, 3) array of (x, y, radius) discs (team mates) whose hits
        are not obstacles.
        """
        p = self.params
        heading = scan.angles + pose.yaw
        cos, sin = np.cos(heading), np.sin(heading)
        rim = scan.origin_radius_m
        reach = rim + scan.ranges
        # Free space: samples every half cell from the rim to just before the hit / max range.
        step = 0.5 * self.cell
        k = int(math.ceil((rim + scan.max_range_m) / step))
        s = np.arange(k) * step
        free = s[None, :] < (reach - 0.75 * self.cell)[:, None]
        fx = pose.x + cos[:, None] * s[None, :]
        fy = pose.y + sin[:, None] * s[None, :]
        row, col, inside = self._indices(fx[free], fy[free])
        row, col = row[inside], col[inside]
        hx, hy = pose.x + cos * reach, pose.y + sin * reach
        keep = scan.hits.copy()
        if ignore is not None and len(ignore):
            near = np.hypot(hx[:, None] - ignore[None, :, 0], hy[:, None] - ignore[None, :, 1])
            keep &= ~np.any(near < ignore[None, :, 2], axis=1)
        hrow, hcol, hin = self._indices(hx[keep], hy[keep])
        hrow, hcol = hrow[hin], hcol[hin]
        ev = self.evidence
        ev[row, col] = np.maximum(ev[row, col], 1) - 1
        ev[hrow, hcol] = np.minimum(ev[hrow, hcol].astype(np.int16) + p.hit_gain, p.evidence_max)
        touched_r = np.concatenate([row, hrow])
        touched_c = np.concatenate([col, hcol])
        now = ev[touched_r, touched_c] >= p.occupied_at
        if not np.any(now != self.occupied[touched_r, touched_c]):
            return False
        self.occupied[touched_r, touched_c] = now
        self._on_map_change()
        return True

    # -- fields ------------------------------------------------------------------------------
    def _on_map_change(self) -> None:
        """Clearance, costs and the geodesic reset after the occupied set changed."""
        p = self.params
        clear = self.clear
        clear.fill(p.safe_m)
        np.copyto(clear, 0.0, where=self.occupied)
        for _ in range(int(math.ceil(p.safe_m / self.cell))):
            for (dst, src), step in zip(self._slices, self._steps, strict=True):
                np.add(clear[src], step, out=self._tmp[dst])
                np.minimum(clear[dst], self._tmp[dst], out=clear[dst])
        np.copyto(self._cost_old, self.cost)
        self._edges()
        # Cells whose value may have depended on a cell that became dearer: reset them.
        np.greater(self.cost, self._cost_old, out=self._mask)
        if np.any(self._mask):
            floor = float(np.min(self.dist, where=self._mask, initial=np.inf))
            np.greater_equal(self.dist, floor, out=self._mask)
            np.copyto(self.dist, np.inf, where=self._mask)
            self.dist[self.goal_cell] = 0.0
        self.converged = False
        self.changes += 1

    def _edges(self) -> None:
        """Cost per cell from the clearance, and the 8 per-shift edge weights."""
        p = self.params
        cost = self.cost
        # 1 + k·(1 − (clear − block)/(safe − block))² inside safe_m, inf inside block_m.
        np.subtract(self.clear, p.block_m, out=cost)
        np.divide(cost, p.safe_m - p.block_m, out=cost)
        np.clip(cost, 0.0, 1.0, out=cost)
        np.subtract(1.0, cost, out=cost)
        np.multiply(cost, cost, out=cost)
        np.multiply(cost, p.clearance_cost, out=cost)
        np.add(cost, 1.0, out=cost)
        np.copyto(cost, np.inf, where=np.less(self.clear, p.block_m, out=self._mask))
        cost[self.goal_cell] = 1.0
        for (dst, src), step, edge in zip(self._slices, self._steps, self._edge, strict=True):
            np.add(cost[dst], cost[src], out=edge)
            np.multiply(edge, 0.5 * step, out=edge)

    def relax(self, max_sweeps: int | None = None) -> int:
        """Bellman–Ford sweeps until nothing changes or ``max_sweeps``; returns sweeps done."""
        if self.converged:
            return 0
        d, tmp = self.dist, self._tmp
        limit = self.params.relax_iters if max_sweeps is None else max_sweeps
        for sweep in range(1, limit + 1):
            np.copyto(self._prev, d)
            for (dst, src), edge in zip(self._slices, self._edge, strict=True):
                np.add(d[src], edge, out=tmp[dst])
                np.minimum(d[dst], tmp[dst], out=d[dst])
            if not np.not_equal(self._prev, d, out=self._mask).any():
                self.converged = True
                return sweep
        return limit
