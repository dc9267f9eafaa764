"""Exact plan-view contact geometry of robot discs: gaps, sweeps and push-outs (no pybullet).

A robot is a disc of radius r in plan; obstacles are circles and oriented boxes
(:mod:`lfbullet.sim.plan`). Every function works on flat arrays of (disc, shape) pairs:

- gap: signed distance between the disc's rim and the shape (negative: overlap). For a circle
  (c, R) it is |p - c| - R - r; for a box it is the box's signed distance field at the disc's
  centre, sd(q) = |max(|q| - h, 0)| + min(max(|q_x| - h_x, |q_y| - h_y), 0), minus r, with q the
  centre in the box frame and h its half extents.
- sweep: the share of a straight move ``disp`` the disc makes before it touches the shape. The
  disc touches a shape exactly when its centre enters the shape grown by r (the Minkowski sum): a
  circle of radius R + r, or the box's rounded rectangle (two boxes grown along x and along y and
  four corner circles of radius r), so a sweep is a ray cast of the centre (the same exact ray
  tests as the sensors, :mod:`lfbullet.sim.raycast`). The disc stops ``SKIN_M`` short of contact,
  so a resting disc never starts inside what it touches.
"""

from __future__ import annotations

import numpy as np

from lfbullet.sim.raycast import box_distances, ray_boxes, ray_circles

SKIN_M = 1e-6  # a stopped disc rests this far from what it touched
_CORNERS = np.array([[1.0, 1.0], [1.0, -1.0], [-1.0, 1.0], [-1.0, -1.0]])


def to_box_frame(p: np.ndarray, centre: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """Points ``p`` (K, 2) in the frames of boxes at ``centre`` (K, 2) turned by ``yaw`` (K,)."""
    c, s = np.cos(yaw), np.sin(yaw)
    rel = p - centre
    return np.column_stack([c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]])


def circle_gaps(p: np.ndarray, r: float, centre: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """Rim-to-rim distance of discs at ``p`` (radius r) and circles ``(centre, radius)``."""
    return np.hypot(*(p - centre).T) - radius - r


def box_gaps(
    p: np.ndarray, r: float, centre: np.ndarray, half: np.ndarray, yaw: np.ndarray
) -> np.ndarray:
    """Signed distance from discs at ``p`` (radius r) to boxes (negative: overlapping)."""
    return box_distances(p, centre, half, yaw) - r


def box_normals(p: np.ndarray, centre: np.ndarray, half: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """World-frame unit directions in which the boxes' distance fields grow fastest at ``p``."""
    local = to_box_frame(p, centre, yaw)
    q = np.abs(local) - half
    outside = np.maximum(q, 0.0)
    # Inside a box the nearest face is along the axis with the largest (least negative) q.
    inner_axis = np.where(q[:, 0] >= q[:, 1], 0, 1)
    inner = np.zeros_like(q)
    inner[np.arange(len(q)), inner_axis] = 1.0
    n = np.where((q > 0.0).any(axis=1)[:, None], outside, inner) * np.sign(local + 1e-300)
    n /= np.maximum(np.hypot(*n.T), 1e-300)[:, None]
    c, s = np.cos(yaw), np.sin(yaw)
    return np.column_stack([c * n[:, 0] - s * n[:, 1], s * n[:, 0] + c * n[:, 1]])


def _shares(t: np.ndarray, length: np.ndarray) -> np.ndarray:
    """Distance to contact along a move -> share of the move made, stopping SKIN_M short."""
    with np.errstate(divide="ignore", invalid="ignore"):
        share = np.where(np.isfinite(t), (t - SKIN_M) / length, 1.0)
    return np.clip(np.where(length > 0.0, share, 1.0), 0.0, 1.0)


def _unit(disp: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    length = np.hypot(*disp.T)
    safe = np.where(length > 0.0, length, 1.0)
    return disp / safe[:, None], length


def sweep_circles(
    start: np.ndarray, disp: np.ndarray, r: float, centre: np.ndarray, radius: np.ndarray
) -> np.ndarray:
    """Share of each disc's move ``disp`` made before it touches its circle (1: never)."""
    direction, length = _unit(disp)
    t = ray_circles(start, direction, centre, radius + r)
    return _shares(np.where(t <= length, t, np.inf), length)


def sweep_boxes(
    start: np.ndarray,
    disp: np.ndarray,
    r: float,
    centre: np.ndarray,
    half: np.ndarray,
    yaw: np.ndarray,
) -> np.ndarray:
    """Share of each disc's move made before it touches its box (1: never).

    The centre is cast against the rounded rectangle the disc's centre cannot enter: the box
    grown by r along x, along y, and the four corner circles of radius r.
    """
    direction, length = _unit(disp)
    grow_x = half + np.array([r, 0.0])
    grow_y = half + np.array([0.0, r])
    t = np.minimum(
        ray_boxes(start, direction, centre, grow_x, yaw),
        ray_boxes(start, direction, centre, grow_y, yaw),
    )
    c, s = np.cos(yaw), np.sin(yaw)
    for corner in _CORNERS:
        local = half * corner
        world = centre + np.column_stack(
            [c * local[:, 0] - s * local[:, 1], s * local[:, 0] + c * local[:, 1]]
        )
        t = np.minimum(t, ray_circles(start, direction, world, np.full(len(start), r)))
    return _shares(np.where(t <= length, t, np.inf), length)
