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

_NO_HIT = np.inf
_DENSE_PAIRS = 20_000  # up to this many (robot, shape) pairs a dense test is faster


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
    """Distance along each (ray, circle) pair to the first crossing into the circle."""
    rel = origin - centre
    b = np.einsum("ij,ij->i", rel, direction)
    c = np.einsum("ij,ij->i", rel, rel) - radius * radius
    disc = b * b - c
    root = np.sqrt(np.maximum(disc, 0.0))
    t = -b - root
    return np.where((disc >= 0.0) & (t >= 0.0) & (c > 0.0), t, _NO_HIT)


def ray_boxes(
    origin: np.ndarray, direction: np.ndarray, centre: np.ndarray, half: np.ndarray, yaw: np.ndarray
) -> np.ndarray:
    """Distance along each (ray, box) pair to the box (slab method in the box's frame)."""
    c, s = np.cos(yaw), np.sin(yaw)
    rel = origin - centre
    local_o = np.column_stack([c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]])
    local_d = np.column_stack(
        [c * direction[:, 0] + s * direction[:, 1], -s * direction[:, 0] + c * direction[:, 1]]
    )
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / local_d
        t1 = (-half - local_o) * inv
        t2 = (half - local_o) * inv
    # A ray parallel to a slab is inside it for all t or for none.
    parallel = local_d == 0.0
    inside_slab = np.abs(local_o) <= half
    near = np.where(parallel, np.where(inside_slab, -np.inf, np.inf), np.minimum(t1, t2))
    far = np.where(parallel, np.where(inside_slab, np.inf, -np.inf), np.maximum(t1, t2))
    t_near = near.max(axis=1)
    t_far = far.min(axis=1)
    return np.where((t_near <= t_far) & (t_near >= 0.0), t_near, _NO_HIT)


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

    Small scenes test every pair; large ones (many robots, so many robot circles) ask k-d
    trees for the pairs within the largest reach, so the cost grows with the pairs that are
    near rather than with robots x shapes.
    """
    if len(owner_xy) * len(shape_xy) <= _DENSE_PAIRS:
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


def _ray_pairs(
    owners: np.ndarray, n_robots: int, robot: np.ndarray, shape: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(ray, shape) pairs from robot-sorted (robot, shape) pairs: each ray meets its robot's."""
    first = np.searchsorted(robot, np.arange(n_robots))
    per_ray = np.bincount(robot, minlength=n_robots)[owners]
    rays = np.repeat(np.arange(len(owners)), per_ray)
    within = np.arange(len(rays)) - np.repeat(np.cumsum(per_ray) - per_ray, per_ray)
    return rays, shape[np.repeat(first[owners], per_ray) + within]


def cast(
    origins: np.ndarray,
    directions: np.ndarray,
    lengths: np.ndarray,
    owners: np.ndarray,
    owner_xy: np.ndarray,
    circles: Circles,
    boxes: Boxes,
) -> np.ndarray:
    """Hit fraction of each ray (1 where it reaches its full length unobstructed).

    ``origins``/``directions`` (M, 2) are ray starts and unit directions, ``lengths`` (M,) their
    ranges; ``owners`` (M,) index the robot each ray belongs to, whose centre is ``owner_xy``.
    Rays that start inside a shape do not see it (as with pybullet's ray test).
    """
    best = np.full(len(origins), _NO_HIT)
    reach = np.zeros(len(owner_xy))
    np.maximum.at(reach, owners, lengths)
    reach += 0.05  # rays start a little outside the robot's centre
    n = len(owner_xy)
    if len(circles.radii) and len(owners):
        robot, k = _near_pairs(owner_xy, reach, circles.centres, circles.radii)
        rays, pair = _ray_pairs(owners, n, robot, np.arange(len(robot)))
        # A ray can only meet a circle it points at: the ray's line passes the centre c at
        # d |sin Δ| (Δ: ray heading minus the bearing of c from the robot's centre, d: their
        # distance) wherever on the ray's line it starts, so rays with |Δ| > asin(R / d) miss.
        rel = circles.centres[k] - owner_xy[robot]
        distance = np.hypot(rel[:, 0], rel[:, 1])
        bearing = np.arctan2(rel[:, 1], rel[:, 0])
        ratio = circles.radii[k] / np.maximum(distance, 1e-12)
        window = np.where(ratio < 1.0, np.arcsin(np.minimum(ratio, 1.0)), np.pi) + 1e-9
        heading = np.arctan2(directions[:, 1], directions[:, 0])
        off = np.abs((heading[rays] - bearing[pair] + np.pi) % (2.0 * np.pi) - np.pi)
        aimed = off <= window[pair]
        rays, k = rays[aimed], k[pair[aimed]]
        t = ray_circles(origins[rays], directions[rays], circles.centres[k], circles.radii[k])
        np.minimum.at(best, rays, t)
    if len(boxes.yaw) and len(owners):
        robot, k = _near_pairs(owner_xy, reach, boxes.centres, boxes.bounding_radii)
        # Bounding circles of walls span the arena: keep the boxes really within reach.
        close = box_distances(owner_xy[robot], boxes.centres[k], boxes.half[k], boxes.yaw[k])
        keep = close <= reach[robot]
        rays, k = _ray_pairs(owners, n, robot[keep], k[keep])
        t = ray_boxes(
            origins[rays], directions[rays], boxes.centres[k], boxes.half[k], boxes.yaw[k]
        )
        np.minimum.at(best, rays, t)
    return np.minimum(best / lengths, 1.0)
