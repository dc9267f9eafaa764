"""The leader's obstacle memory: a fixed-size evidence grid and its geodesic distance-to-goal.

Everything is preallocated when the grid is built and updated in place, so memory does not grow
over a run and a tick allocates only a few small index arrays (docs/architecture.md §7):

- ``evidence`` (uint8 per cell): a ring hit adds ``hit_gain``; a ray passing through a cell
  removes one (free-space clearing), so moving obstacles leave no permanent trail while walls,
  hit over and over, stay; a cell is *occupied* at ``occupied_at`` or more.
- ``clear``: distance (m) from each cell centre to the nearest occupied cell centre (chamfer
  relaxation, capped at ``safe_m``), recomputed only when the occupied set changes.
- ``cost``: traversal cost per metre, 1 in the open, rising near obstacles and infinite inside
  the robot's inflation radius (``block_m``).
- ``seen``: cells some ray has crossed or hit. A cell no ray has seen costs ``unknown_cost``
  times its free-space cost: 1 is the free-space assumption of D* Lite (Koenig & Likhachev 2002,
  "D* Lite"), larger values make the cost-to-goal prefer routes through seen space and so rank the
  frontiers (seen free cells next to unseen ones, Yamauchi 1997, "A frontier-based approach for
  autonomous exploration") by how much unseen ground still lies between them and the goal.
- ``dist``: geodesic cost-to-goal over the sensed map, unknown cells passable. It is kept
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

from lfbullet.core.layout import ArenaSpec, ObstacleSpec
from lfbullet.core.schema import spec_field
from lfbullet.core.types import Pose2D, RangeScan

_SCAN_SPARE = 3  # samples beyond the ring's range: rays start up to two cells off the centre
_SHIFTS = ((0, 1), (0, -1), (1, 0), (-1, 0), (1, 1), (1, -1), (-1, 1), (-1, -1))


@dataclass(frozen=True)
class GridParams:
    cell_m: float = spec_field(0.04, doc="grid cell size of the obstacle memory", unit="m", gt=0.0)
    size_m: float = spec_field(
        4.0,
        doc="side of the square memory, centred between start and goal",
        unit="m",
        gt=0.0,
        le=1000.0,
    )
    block_m: float = spec_field(
        0.067,
        doc="cells closer than this to a sensed obstacle are not traversable",
        unit="m",
        ge=0.0,
    )
    safe_m: float = spec_field(
        0.1, doc="clearance beyond which the cost is that of the open", unit="m", gt=0.0
    )
    clearance_cost: float = spec_field(
        3.0, doc="extra cost per metre next to the blocked zone (falls to 0 at safe_m)", ge=0.0
    )
    hit_gain: int = spec_field(3, doc="evidence a ring hit adds to its cell", ge=1, le=255)
    evidence_max: int = spec_field(
        20, doc="evidence saturates here (one byte per cell)", ge=1, le=255
    )
    occupied_at: int = spec_field(3, doc="a cell with this much evidence is occupied", ge=1, le=255)
    unknown_cost: float = spec_field(
        1.0,
        doc="cost per metre of a cell no ray has seen, relative to seen free space (1: unseen"
        " space is taken as free, D* Lite's assumption)",
        ge=1.0,
    )
    relax_iters: int = spec_field(
        40, doc="most geodesic relaxation sweeps per tick (continued next tick)", ge=1, le=10_000
    )

    def __post_init__(self) -> None:
        if not self.block_m < self.safe_m:
            raise ValueError(f"block_m ({self.block_m:g}) must be below safe_m ({self.safe_m:g})")


class SensedGrid:
    """Evidence grid, clearance, cost and geodesic distance to one goal; see module docstring."""

    def __init__(
        self,
        params: GridParams,
        centre: tuple[float, float],
        goal: tuple[float, float],
        *,
        geodesic: bool = True,
    ) -> None:
        """``geodesic=False``: no cost-to-goal (``dist``, its edge weights and relaxation
        buffers are not allocated; ``relax`` does nothing) — for planners that only read
        ``cost`` (``cost: global``)."""
        self.params = p = params
        self.geodesic = geodesic
        n = int(math.ceil(p.size_m / p.cell_m))
        self.n, self.cell = n, p.cell_m
        self.origin = np.array(centre, dtype=float) - 0.5 * n * p.cell_m
        # Arrays carry a one-cell border (never free, never occupied) so that the 8 neighbour
        # shifts are contiguous 1-D slices of the flattened grid: no ufunc buffering, no copies.
        shape = (n + 2, n + 2)
        self.width = w = n + 2
        self.evidence = np.zeros(shape, dtype=np.uint8)
        self.occupied = np.zeros(shape, dtype=bool)
        self.seen = np.zeros(shape, dtype=bool)
        self.clear = np.full(shape, p.safe_m, dtype=np.float32)
        self.cost = np.ones(shape, dtype=np.float32)
        self._cost_old = np.ones(shape, dtype=np.float32)
        no_geodesic = (0, 0)
        self.dist = np.full(shape if geodesic else no_geodesic, np.inf, dtype=np.float32)
        self._prev = np.empty(shape if geodesic else no_geodesic, dtype=np.float32)
        self._tmp = np.empty(shape, dtype=np.float32)
        self._mask = np.empty(shape, dtype=bool)
        self._border = np.ones(shape, dtype=bool)
        self._border[1:-1, 1:-1] = False
        size = w * w
        self._span = slice(w + 1, size - w - 1)
        self._offsets = [dy * w + dx for dy, dx in _SHIFTS]
        self._shifted = [slice(w + 1 + o, size - w - 1 + o) for o in self._offsets]
        self._steps = [np.float32(p.cell_m * math.hypot(dy, dx)) for dy, dx in _SHIFTS]
        self._edge = [np.empty(size - 2 * w - 2, dtype=np.float32) for _ in _SHIFTS * geodesic]
        # Known static layout (preload): its cells stay occupied, and hits within one cell of
        # it are that layout seen through the grid's quantisation, not new obstacles.
        self._known: np.ndarray | None = None
        self._near_known: np.ndarray | None = None
        self._scan_buffers: tuple[np.ndarray, ...] | None = None
        gi = self.cell_of(np.asarray(goal, dtype=float))
        if gi is None:
            raise ValueError("the goal lies outside the obstacle memory; enlarge size_m")
        self.goal_cell = gi
        if geodesic:
            self.dist[gi] = 0.0
        self._edges()
        self.converged = False
        self.changes = 0
        self.relax(4 * n)

    # -- geometry ----------------------------------------------------------------------------
    def cell_of(self, xy: np.ndarray) -> tuple[int, int] | None:
        """(row, col) of the padded arrays holding point xy, None outside the memory."""
        i = np.floor((xy - self.origin) / self.cell).astype(int)
        if np.any(i < 0) or np.any(i >= self.n):
            return None
        return int(i[1]) + 1, int(i[0]) + 1

    def _indices(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(row, col) of the padded arrays for points; points outside land on the border."""
        col = np.floor((x - self.origin[0]) / self.cell).astype(np.intp) + 1
        row = np.floor((y - self.origin[1]) / self.cell).astype(np.intp) + 1
        np.clip(col, 0, self.n + 1, out=col)
        np.clip(row, 0, self.n + 1, out=row)
        return row, col

    def lookup(self, field: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Nearest-cell values of ``field`` at points (its border value beyond the memory)."""
        row, col = self._indices(x, y)
        return field[row, col]

    def distance_at(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Geodesic cost-to-goal, bilinear between cell centres (inf where blocked or unknown)."""
        if not self.geodesic:
            raise RuntimeError("this obstacle memory keeps no geodesic (geodesic=False)")
        fx = (x - self.origin[0]) / self.cell + 0.5
        fy = (y - self.origin[1]) / self.cell + 0.5
        c0, r0 = np.floor(fx), np.floor(fy)
        ax, ay = fx - c0, fy - r0
        c0 = np.clip(c0.astype(np.intp), 0, self.n)
        r0 = np.clip(r0.astype(np.intp), 0, self.n)
        d = self.dist
        with np.errstate(invalid="ignore"):  # inf · 0 next to blocked cells, handled below
            top = d[r0, c0] * (1.0 - ax) + d[r0, c0 + 1] * ax
            bottom = d[r0 + 1, c0] * (1.0 - ax) + d[r0 + 1, c0 + 1] * ax
            value = top * (1.0 - ay) + bottom * ay
        # Next to a blocked cell the blend is inf: fall back to the nearest cell's own value.
        bad = ~np.isfinite(value)
        if np.any(bad):
            value[bad] = self.lookup(d, x[bad], y[bad])
        return value

    def preload(self, arena: ArenaSpec, obstacles: tuple[ObstacleSpec, ...]) -> None:
        """Mark a known static layout occupied at full evidence: obstacles and arena walls.

        A cell counts when its centre lies within half a cell of a shape, so one-cell-thin walls
        are not missed; the geodesic is then relaxed to convergence.
        """
        centres = self.origin[:, None] + (np.arange(self.n) + 0.5) * self.cell
        x, y = np.meshgrid(centres[0], centres[1])  # rows are y, columns x
        margin = 0.5 * self.cell
        known = np.zeros(x.shape, dtype=bool)
        for obstacle in obstacles:
            known |= _outside_distance(obstacle, x, y) <= margin
        if arena.walls:
            hx, hy = 0.5 * arena.size[0], 0.5 * arena.size[1]
            known |= (np.abs(x) >= hx - margin) | (np.abs(y) >= hy - margin)
        self.evidence[1:-1, 1:-1][known] = self.params.evidence_max
        self.occupied[1:-1, 1:-1] |= known
        self._known = np.zeros_like(self.occupied)
        self._known[1:-1, 1:-1] = known
        near = self._known.copy()
        for dy, dx in _SHIFTS:  # one-cell (8-neighbour) dilation, inside the border
            near[1:-1, 1:-1] |= self._known[
                1 + dy : self.width - 1 + dy, 1 + dx : self.width - 1 + dx
            ]
        self._near_known = near
        self.seen[1:-1, 1:-1] = True  # the whole layout is known
        self._on_map_change()
        self.relax(4 * self.n)

    # -- sensing -----------------------------------------------------------------------------
    def reserve_scan(self, rays: int, max_range_m: float) -> None:
        """Allocate the per-scan work arrays for a ring now rather than on its first scan (so
        the first tick's working memory is like every other's)."""
        self._allocate_scan(rays, int(math.ceil(max_range_m / self.cell)) + _SCAN_SPARE)

    def _allocate_scan(self, rays: int, samples: int) -> None:
        self._scan_buffers = (
            np.empty((rays, samples)),
            np.empty((rays, samples)),
            np.empty((rays, samples), dtype=np.intp),
            np.empty((rays, samples), dtype=np.intp),
            np.empty((rays, samples), dtype=bool),
        )

    def _buffers(self, rays: int, samples: int) -> tuple[np.ndarray, ...]:
        """Per-scan work arrays, rays × at least ``samples`` (allocated once: a ring never
        changes; the spare samples lie beyond every ray's reach and are never free)."""
        b = self._scan_buffers
        if b is None or b[0].shape[0] != rays or b[0].shape[1] < samples:
            self._allocate_scan(rays, samples)
            b = self._scan_buffers
        assert b is not None
        return b

    def integrate(self, pose: Pose2D, scan: RangeScan, ignore: np.ndarray | None = None) -> bool:
        """Add one ring scan taken at ``pose``; True if the occupied set changed.

        ``ignore`` is an optional (k, 3) array of (x, y, radius) discs (team mates) whose hits
        are not obstacles.
        """
        p, cell, w = self.params, self.cell, self.width
        heading = scan.angles + pose.yaw
        cos, sin = np.cos(heading), np.sin(heading)
        reach = scan.origin_radius_m + scan.ranges
        # Free space: samples every cell from the centre to just before the hit / max range.
        samples = int(math.ceil((scan.origin_radius_m + scan.max_range_m) / cell))
        fx, fy, col, row, free = self._buffers(len(heading), samples)
        s = np.arange(free.shape[1], dtype=float) * cell
        np.less(s[None, :], (reach - 0.75 * cell)[:, None], out=free)
        np.multiply(cos[:, None], s[None, :], out=fx)
        np.multiply(sin[:, None], s[None, :], out=fy)
        np.add(fx, pose.x - self.origin[0], out=fx)
        np.add(fy, pose.y - self.origin[1], out=fy)
        np.floor_divide(fx, cell, out=fx)
        np.floor_divide(fy, cell, out=fy)
        np.copyto(col, fx, casting="unsafe")
        np.copyto(row, fy, casting="unsafe")
        np.add(col, 1, out=col)
        np.add(row, 1, out=row)
        np.clip(col, 0, self.n + 1, out=col)
        np.clip(row, 0, self.n + 1, out=row)
        np.multiply(row, w, out=row)
        np.add(row, col, out=row)
        cleared = row[free]
        if self._known is not None:  # rays do not clear the known layout
            cleared = cleared[~self._known.reshape(-1)[cleared]]
        hx, hy = pose.x + cos * reach, pose.y + sin * reach
        keep = scan.hits.copy()
        if ignore is not None and len(ignore):
            near = np.hypot(hx[:, None] - ignore[None, :, 0], hy[:, None] - ignore[None, :, 1])
            keep &= ~np.any(near < ignore[None, :, 2], axis=1)
        hrow, hcol = self._indices(hx[keep], hy[keep])
        hit = hrow * w + hcol
        if self._near_known is not None:
            hit = hit[~self._near_known.reshape(-1)[hit]]
        ev = self.evidence.reshape(-1)
        ev[cleared] = np.maximum(ev[cleared], 1) - 1
        ev[hit] = np.minimum(ev[hit].astype(np.int16) + p.hit_gain, p.evidence_max)
        self.evidence[self._border] = 0
        touched = np.concatenate([cleared, hit])
        seen = self.seen.reshape(-1)
        discovered = p.unknown_cost != 1.0 and not np.all(seen[touched])
        seen[touched] = True
        self.seen[self._border] = False
        now = ev[touched] >= p.occupied_at
        occupied = self.occupied.reshape(-1)
        if not np.any(now != occupied[touched]):
            if discovered:  # costs only fell: the old cost-to-goal is an upper bound, relax it
                self._edges()
                self.converged = False
            return False
        occupied[touched] = now
        self._on_map_change()
        return True

    # -- fields ------------------------------------------------------------------------------
    def _on_map_change(self) -> None:
        """Clearance, costs and the geodesic reset after the occupied set changed."""
        p = self.params
        clear, tmp = self.clear.reshape(-1), self._tmp.reshape(-1)
        clear.fill(p.safe_m)
        np.copyto(self.clear, 0.0, where=self.occupied)
        span = self._span
        for _ in range(int(math.ceil(p.safe_m / self.cell))):
            for shifted, step in zip(self._shifted, self._steps, strict=True):
                np.add(clear[shifted], step, out=tmp[span])
                np.minimum(clear[span], tmp[span], out=clear[span])
        np.copyto(self._cost_old, self.cost)
        self._edges()
        # Cells whose value may have depended on a cell that became dearer: reset them.
        np.greater(self.cost, self._cost_old, out=self._mask)
        if self.geodesic and np.any(self._mask):
            floor = float(np.min(self.dist, where=self._mask, initial=np.inf))
            np.greater_equal(self.dist, floor, out=self._mask)
            np.copyto(self.dist, np.inf, where=self._mask)
            if self.geodesic:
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
        if p.unknown_cost != 1.0:
            np.logical_not(self.seen, out=self._mask)
            np.multiply(cost, np.float32(p.unknown_cost), out=cost, where=self._mask)
        np.less(self.clear, p.block_m, out=self._mask)
        np.logical_or(self._mask, self._border, out=self._mask)
        np.copyto(cost, np.inf, where=self._mask)
        cost[self.goal_cell] = 1.0
        if not self.geodesic:
            return
        flat, span = cost.reshape(-1), self._span
        for shifted, step, edge in zip(self._shifted, self._steps, self._edge, strict=True):
            np.add(flat[span], flat[shifted], out=edge)
            np.multiply(edge, 0.5 * step, out=edge)

    def relax(self, max_sweeps: int | None = None) -> int:
        """Bellman–Ford sweeps until nothing changes or ``max_sweeps``; returns sweeps done."""
        if self.converged or not self.geodesic:
            return 0
        d, tmp, span = self.dist.reshape(-1), self._tmp.reshape(-1), self._span
        limit = self.params.relax_iters if max_sweeps is None else max_sweeps
        for sweep in range(1, limit + 1):
            np.copyto(self._prev, self.dist)
            for shifted, edge in zip(self._shifted, self._edge, strict=True):
                np.add(d[shifted], edge, out=tmp[span])
                np.minimum(d[span], tmp[span], out=d[span])
            if not np.not_equal(self._prev, self.dist, out=self._mask).any():
                self.converged = True
                return sweep
        return limit


def _outside_distance(obstacle: ObstacleSpec, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Signed distance (m) from points to a box or cylinder obstacle, negative inside."""
    assert obstacle.center is not None
    dx, dy = x - obstacle.center[0], y - obstacle.center[1]
    if obstacle.shape == "cylinder":
        assert obstacle.radius is not None
        return np.hypot(dx, dy) - obstacle.radius
    assert obstacle.size is not None
    c, s = math.cos(obstacle.yaw), math.sin(obstacle.yaw)
    qx = np.abs(c * dx + s * dy) - 0.5 * obstacle.size[0]
    qy = np.abs(-s * dx + c * dy) - 0.5 * obstacle.size[1]
    return np.hypot(np.maximum(qx, 0.0), np.maximum(qy, 0.0)) + np.minimum(np.maximum(qx, qy), 0.0)
