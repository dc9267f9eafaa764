"""Exact horizontal ray casting against the world's vertical prisms, vectorised in numpy.

Every body in a world is a vertical prism — walls and box obstacles are boxes, cylinders and
robots are circles in plan — and every ray sensor is horizontal, so a ray test is a 2-D
problem. Solving it here costs a fraction of pybullet's ``rayTestBatch``, which spends most of
its time on convex casts against the cylinder the ray starts next to (its own robot).

Rays are only tested against shapes that can be within their reach: a robot-level distance
check picks candidate shapes, and only those (ray, shape) pairs are solved.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from lfbullet.sim.ray_fans import TURN, fan_of

_NO_HIT = np.inf
_DENSE_PAIRS = 20_000  # up to this many (robot, shape) pairs a dense test is faster
_ALL_PAIRS = 4096  # up to this many (ray, shape) pairs every ray is tested on every shape
_FEW_SHAPES = 32  # up to this many shapes (the walls, a few obstacles) a dense test is faster


@dataclass
class Circles:
    """Circles in plan: centres (K, 2) and radii (K,)."""

    centres: np.ndarray
    radii: np.ndarray


@dataclass
class Boxes:
    """Oriented boxes in plan: centres (K, 2), half extents (K, 2), yaws (K,)."""

    centres: np.ndarray
    half: np.ndarray
    yaw: np.ndarray

    @property
    def bounding_radii(self) -> np.ndarray:
        return np.hypot(self.half[:, 0], self.half[:, 1])


def ray_circles(
    origin: np.ndarray, direction: np.ndarray, centre: np.ndarray, radius: np.ndarray
) -> np.ndarray:
    """Distance along each (ray, circle) pair to the first crossing into the circle.

    Points are (..., 2) and radii (...): pair by pair, or broadcast (rays (M, 1, 2) against
    circles (1, K, 2) give (M, K))."""
    rx, ry = origin[..., 0] - centre[..., 0], origin[..., 1] - centre[..., 1]
    dx, dy = direction[..., 0], direction[..., 1]
    b = rx * dx + ry * dy
    c = (rx * rx + ry * ry) - radius * radius
    disc = b * b - c
    root = np.sqrt(np.maximum(disc, 0.0))
    t = -b - root
    return np.where((disc >= 0.0) & (t >= 0.0) & (c > 0.0), t, _NO_HIT)


def ray_boxes(
    origin: np.ndarray, direction: np.ndarray, centre: np.ndarray, half: np.ndarray, yaw: np.ndarray
) -> np.ndarray:
    """Distance along each (ray, box) pair to the box (slab method in the box's frame).

    Points and half extents are (..., 2), yaws (...): pair by pair, or broadcast as in
    :func:`ray_circles`. Both slabs are solved at once, on (2, ...) arrays of the x and y
    parts."""
    rel = _axis_first(origin) - _axis_first(centre)
    u = _axis_first(direction)
    if yaw.any():  # into each box's frame (else every box is axis-aligned: the arena's walls)
        c, s = np.cos(yaw), np.sin(yaw)
        rel = np.stack([c * rel[0] + s * rel[1], -s * rel[0] + c * rel[1]])
        u = np.stack([c * u[0] + s * u[1], -s * u[0] + c * u[1]])
    h = _axis_first(half)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / u
        t1 = (-h - rel) * inv
        t2 = (h - rel) * inv
    near, far = np.minimum(t1, t2), np.maximum(t1, t2)
    # A ray parallel to a slab is inside it for all t or for none.
    parallel = u == 0.0
    if parallel.any():
        parallel = np.broadcast_to(parallel, near.shape)
        inside_slab = np.abs(rel) <= h
        near = np.where(parallel, np.where(inside_slab, -np.inf, np.inf), near)
        far = np.where(parallel, np.where(inside_slab, np.inf, -np.inf), far)
    t_near = np.maximum(near[0], near[1])
    t_far = np.minimum(far[0], far[1])
    return np.where((t_near <= t_far) & (t_near >= 0.0), t_near, _NO_HIT)


def _axis_first(points: np.ndarray) -> np.ndarray:
    """A view of (..., 2) points as (2, ...): the x parts, then the y parts."""
    return points.transpose((points.ndim - 1, *range(points.ndim - 1)))


def box_distances(
    p: np.ndarray, centre: np.ndarray, half: np.ndarray, yaw: np.ndarray
) -> np.ndarray:
    """Signed distance from points ``p`` (K, 2) to boxes (negative inside), pair by pair:
    sd(q) = |max(|q| - h, 0)| + min(max(|q_x| - h_x, |q_y| - h_y), 0), q in the box frame."""
    c, s = np.cos(yaw), np.sin(yaw)
    rel = p - centre
    q = np.abs(np.column_stack([c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]]))
    q -= half
    return np.hypot(*np.maximum(q, 0.0).T) + np.minimum(q.max(axis=1), 0.0)


def _near_pairs(
    owner_xy: np.ndarray, reach: np.ndarray, shape_xy: np.ndarray, shape_r: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(robot, shape) pairs whose bounding circles are within reach, sorted by robot.

    Small scenes and few shapes test every pair; many shapes near many robots ask k-d
    trees for the pairs within the largest reach, so the cost grows with the pairs that are
    near rather than with robots x shapes.
    """
    if len(owner_xy) * len(shape_xy) <= _DENSE_PAIRS or len(shape_xy) <= _FEW_SHAPES:
        gap = np.hypot(*(owner_xy[:, None, :] - shape_xy[None, :, :]).transpose(2, 0, 1))
        robots, shapes = np.nonzero(gap <= reach[:, None] + shape_r[None, :])
        return robots, shapes
    near = cKDTree(owner_xy).sparse_distance_matrix(
        cKDTree(shape_xy), float(reach.max() + shape_r.max()), output_type="ndarray"
    )
    robot, shape = near["i"], near["j"]
    keep = near["v"] <= reach[robot] + shape_r[shape]
    robot, shape = robot[keep], shape[keep]
    order = np.argsort(robot, kind="stable")
    return robot[order], shape[order]


def near_boxes(xy: np.ndarray, reach: np.ndarray, boxes: Boxes) -> tuple[np.ndarray, np.ndarray]:
    """(point, box) pairs where a box's axis-aligned bounds come within ``reach`` (per point)
    of the point: every pair whose box is within reach, and a few more (a wall's bounding
    circle spans the arena; its bounds are a thin strip)."""
    if not len(xy) or not len(boxes.yaw):
        return np.zeros(0, dtype=np.intp), np.zeros(0, dtype=np.intp)
    if len(xy) * len(boxes.yaw) > _DENSE_PAIRS and len(boxes.yaw) > _FEW_SHAPES:
        return _near_pairs(xy, reach, boxes.centres, boxes.bounding_radii)
    c, s = np.abs(np.cos(boxes.yaw)), np.abs(np.sin(boxes.yaw))
    hx, hy = boxes.half[:, 0], boxes.half[:, 1]
    limit = reach[:, None] + 1e-9
    near = np.abs(xy[:, None, 0] - boxes.centres[None, :, 0]) - (c * hx + s * hy) <= limit
    near &= np.abs(xy[:, None, 1] - boxes.centres[None, :, 1]) - (s * hx + c * hy) <= limit
    robots, shapes = np.nonzero(near)
    return robots, shapes


def _ray_pairs(
    owners: np.ndarray, n_robots: int, robot: np.ndarray, shape: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(ray, shape) pairs from robot-sorted (robot, shape) pairs: each ray meets its robot's."""
    first = np.searchsorted(robot, np.arange(n_robots))
    per_ray = np.bincount(robot, minlength=n_robots)[owners]
    rays = np.repeat(np.arange(len(owners)), per_ray)
    within = np.arange(len(rays)) - np.repeat(np.cumsum(per_ray) - per_ray, per_ray)
    return rays, shape[np.repeat(first[owners], per_ray) + within]


class PointTree:
    """The k-d tree of a set of points and their close pairs, kept while the points stay put:
    the sensors, the kinematic engine's sweep and its contact test all ask about the same
    robot positions, each for pairs within its own distance.

    The first ask at new positions queries the tree for the largest distance asked at the last
    ones (or its own, if larger); every smaller ask filters those pairs by distance, as the
    tree does (squared distance at most the squared cutoff), so each ask gets what a query of
    its own would give, in another order.
    """

    def __init__(self) -> None:
        self._xy: np.ndarray | None = None
        self._tree: cKDTree | None = None
        self._pairs: np.ndarray = np.zeros((0, 2), dtype=np.intp)
        self._gap2: np.ndarray = np.zeros(0)
        self._cutoff = -1.0  # distance of the kept pairs (-1: none kept at these positions)
        self._widest = 0.0  # largest distance asked at these positions or the last ones

    def of(self, xy: np.ndarray) -> cKDTree:
        """The tree of ``xy`` (built now unless these are the points of the last call)."""
        if self._tree is None or self._xy is None or not np.array_equal(self._xy, xy):
            self._xy = np.array(xy, dtype=float)
            # Unbalanced, not compacted: about half the build time; the same pairs.
            self._tree = cKDTree(self._xy, balanced_tree=False, compact_nodes=False)
            self._cutoff = -1.0
        return self._tree

    def pairs(self, xy: np.ndarray, cutoff: float) -> tuple[np.ndarray, np.ndarray]:
        """Index pairs (i < j) of points of ``xy`` at most ``cutoff`` apart (any order)."""
        tree = self.of(xy)
        self._widest = max(self._widest, cutoff)
        if cutoff > self._cutoff:
            self._cutoff = self._widest
            self._pairs = tree.query_pairs(self._cutoff, output_type="ndarray")
            points = tree.data
            gap = rows_of(points, self._pairs[:, 0]) - rows_of(points, self._pairs[:, 1])
            self._gap2 = gap[:, 0] * gap[:, 0] + gap[:, 1] * gap[:, 1]
        if cutoff == self._cutoff:
            return self._pairs[:, 0], self._pairs[:, 1]
        keep = np.flatnonzero(self._gap2 <= cutoff * cutoff)
        picked = rows_of(self._pairs, keep)
        return picked[:, 0], picked[:, 1]


def close_pairs(
    xy: np.ndarray, cutoff: float, trees: PointTree | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Index pairs (i < j) of points at most about ``cutoff`` apart, for callers that filter
    by their own distance test (at exactly ``cutoff`` the two searches may differ)."""
    n = len(xy)
    if n < 2:
        return np.zeros(0, dtype=np.intp), np.zeros(0, dtype=np.intp)
    if n * n <= _DENSE_PAIRS:
        gap = np.hypot(*(xy[:, None, :] - xy[None, :, :]).transpose(2, 0, 1))
        i, j = np.nonzero(np.triu(gap <= cutoff, 1))
        return i, j
    if trees is not None:
        return trees.pairs(xy, cutoff)
    pairs = cKDTree(xy).query_pairs(cutoff, output_type="ndarray")
    return pairs[:, 0], pairs[:, 1]


_AIM_SLACK = 1e-7  # rad added to every aiming window (rounding of headings and bins)


def _aim_windows(rel: np.ndarray, radius: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(bearing, half-width, distance) of the headings from which a ray whose line passes
    through a robot's centre can meet a circle at ``rel`` from it: the line passes the circle's
    centre at d |sin Δ| (Δ: ray heading minus the bearing, d: the distance), so rays with
    |Δ| > asin(R / d) miss; a robot inside the circle (R >= d) may see it in any heading."""
    distance = np.hypot(rel[:, 0], rel[:, 1])
    bearing = np.arctan2(rel[:, 1], rel[:, 0])
    ratio = radius / np.maximum(distance, 1e-12)
    window = np.where(ratio < 1.0, np.arcsin(np.minimum(ratio, 1.0)), np.pi) + _AIM_SLACK
    return bearing, window, distance


def cast(
    origins: np.ndarray,
    directions: np.ndarray,
    lengths: np.ndarray,
    owners: np.ndarray,
    owner_xy: np.ndarray,
    circles: Circles,
    boxes: Boxes,
    robot_radius: float | None = None,
    headings: np.ndarray | None = None,
    trees: PointTree | None = None,
) -> np.ndarray:
    """Hit fraction of each ray (1 where it reaches its full length unobstructed).

    ``origins``/``directions`` (M, 2) are ray starts and unit directions, ``lengths`` (M,) their
    ranges; ``owners`` (M,) index the robot each ray belongs to, whose centre is ``owner_xy``.
    Every ray starts on the half-line from its owner's centre along its direction. With
    ``robot_radius`` the owners are also circles of that radius that the rays can hit (found
    pair by pair among near robots instead of as one more set of circles). ``headings`` (M,)
    are the directions' angles if the caller has them (any branch: within 1e-8 rad of the
    direction's angle modulo 2 pi); ``trees`` keeps the k-d tree of ``owner_xy`` for other
    queries on the same positions. Rays that start inside a shape do not see it (as with
    pybullet's ray test).

    Candidate (ray, shape) pairs are only the rays of a robot within reach of the shape, and for
    circles only those aimed at it (:func:`_aim_windows`, the rays found by heading in
    :mod:`lfbullet.sim.ray_fans`); every other pair cannot hit, so the result is that of testing
    every ray against every shape.
    """
    n = len(owner_xy)
    if not len(owners):
        return np.ones(0)
    robots = robot_radius is not None and n > 1
    if len(owners) * (len(circles.radii) + len(boxes.yaw) + (n if robots else 0)) <= _ALL_PAIRS:
        if robots:
            assert robot_radius is not None
            circles = Circles(
                np.vstack([circles.centres, owner_xy]),
                np.concatenate([circles.radii, np.full(n, robot_radius)]),
            )
        return _every_pair(origins, directions, lengths, circles, boxes)
    if headings is None:
        headings = np.arctan2(directions[:, 1], directions[:, 0])
    else:
        headings = headings - TURN * np.floor((headings + np.pi) / TURN)  # [-pi, pi)
    fan = fan_of(headings, owners, n)
    reach = fan.per_robot_max(lengths) + 0.05  # rays start a little outside the centre
    robot_parts, centre_parts, radius_parts, bearing_parts, window_parts = [], [], [], [], []
    if len(circles.radii):
        robot, k = _near_pairs(owner_xy, reach, circles.centres, circles.radii)
        bearing, window, distance = _aim_windows(
            rows_of(circles.centres, k) - rows_of(owner_xy, robot), circles.radii[k]
        )
        # A circle centred on the robot's centre is behind every ray's start (or around it):
        # no ray of the robot can enter it.
        keep = np.flatnonzero(distance > 0.0)
        robot_parts.append(robot[keep])
        centre_parts.append(rows_of(circles.centres, k[keep]))
        radius_parts.append(circles.radii[k[keep]])
        bearing_parts.append(bearing[keep])
        window_parts.append(window[keep])
    if robots:
        assert robot_radius is not None
        a, b = close_pairs(owner_xy, float(reach.max()) + robot_radius, trees)
        radius = np.full(len(a), robot_radius)
        bearing, window, distance = _aim_windows(
            rows_of(owner_xy, b) - rows_of(owner_xy, a), radius
        )
        back = np.where(bearing > 0.0, bearing - np.pi, bearing + np.pi)  # b towards a
        for me, other, towards in ((a, b, bearing), (b, a, back)):
            seen = (distance > 0.0) & (distance <= reach[me] + robot_radius)
            picked: slice | np.ndarray = slice(None) if seen.all() else np.flatnonzero(seen)
            robot_parts.append(me[picked])
            centre_parts.append(rows_of(owner_xy, other[picked]))
            radius_parts.append(radius[picked])
            bearing_parts.append(towards[picked])
            window_parts.append(window[picked])
    hit_rays, hit_t = [], []
    if robot_parts:
        rays, pair = fan.aimed(
            np.concatenate(robot_parts), np.concatenate(bearing_parts), np.concatenate(window_parts)
        )
        centre = rows_of(np.concatenate(centre_parts), pair)
        radius = np.concatenate(radius_parts)[pair]
        t = ray_circles(rows_of(origins, rays), rows_of(directions, rays), centre, radius)
        hit = np.flatnonzero(t < _NO_HIT)
        hit_rays.append(rays[hit])
        hit_t.append(t[hit])
    if len(boxes.yaw):
        robot, k = near_boxes(owner_xy, reach, boxes)  # then the boxes really within reach
        close = box_distances(
            rows_of(owner_xy, robot),
            rows_of(boxes.centres, k),
            rows_of(boxes.half, k),
            boxes.yaw[k],
        )
        keep = np.flatnonzero(close <= reach[robot])
        robot, k = robot[keep], k[keep]
        every = np.full(len(robot), np.pi)  # all the robot's rays
        rays, pair = fan.aimed(robot, np.zeros(len(robot)), every)
        k = k[pair]
        t = ray_boxes(
            rows_of(origins, rays),
            rows_of(directions, rays),
            rows_of(boxes.centres, k),
            rows_of(boxes.half, k),
            boxes.yaw[k],
        )
        hit = np.flatnonzero(t < _NO_HIT)
        hit_rays.append(rays[hit])
        hit_t.append(t[hit])
    best = np.full(len(origins), _NO_HIT)
    if hit_rays:
        np.minimum.at(best, np.concatenate(hit_rays), np.concatenate(hit_t))
    return np.minimum(best / lengths, 1.0)


def rows_of(values: np.ndarray, index: np.ndarray) -> np.ndarray:
    """``values[index]`` along the first axis (``np.take``: several times quicker than fancy
    indexing for (K, 2) arrays)."""
    return np.take(values, index, axis=0)


def _every_pair(
    origins: np.ndarray,
    directions: np.ndarray,
    lengths: np.ndarray,
    circles: Circles,
    boxes: Boxes,
) -> np.ndarray:
    """:func:`cast` by testing every ray on every shape (few rays and shapes: the fewest
    steps), as (rays, shapes) arrays broadcast from the rays and the shapes."""
    best = np.full(len(origins), _NO_HIT)
    o, d = origins[:, None, :], directions[:, None, :]
    if len(circles.radii):
        t = ray_circles(o, d, circles.centres[None], circles.radii[None])
        best = np.minimum(best, t.min(axis=1))
    if len(boxes.yaw):
        t = ray_boxes(o, d, boxes.centres[None], boxes.half[None], boxes.yaw[None])
        best = np.minimum(best, t.min(axis=1))
    return np.minimum(best / lengths, 1.0)
