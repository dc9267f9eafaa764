"""Artificial potential fields (Khatib 1986; the hybrid-formation paper's saturated repulsion,
docs/algorithms.md §8).

Forces are computed in the robot frame from a range scan, so an agent can steer by them with no
map: each ray that hits contributes a repulsion along the ray, away from the obstacle.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfbullet.core.schema import spec_field
from lfbullet.core.types import RangeScan


@dataclass(frozen=True)
class PotentialParams:
    attraction_gain: float = spec_field(
        1.0, doc="ξ: attractive force per metre to the goal", ge=0.0
    )
    attraction_cap_m: float = spec_field(
        0.3,
        doc="d*: beyond this distance the attraction stops growing (conic well)",
        unit="m",
        gt=0.0,
    )
    repulsion_gain: float = spec_field(
        0.001, doc="η (D in the hybrid-formation paper): repulsion strength", ge=0.0
    )
    influence_m: float = spec_field(
        0.15, doc="l_t: obstacles farther than this do not repel", unit="m", gt=0.0
    )
    min_distance_m: float = spec_field(
        0.01, doc="l_x: repulsion saturates at this distance", unit="m", gt=0.0
    )


def attraction(to_goal: np.ndarray, params: PotentialParams) -> np.ndarray:
    """Attractive force towards a goal ``to_goal`` away (any frame), conic beyond the cap."""
    distance = float(np.hypot(*to_goal))
    if distance <= params.attraction_cap_m:
        return params.attraction_gain * to_goal
    return params.attraction_gain * params.attraction_cap_m * to_goal / distance


def repulsion(scan: RangeScan, params: PotentialParams) -> np.ndarray:
    """Sum of the rays' repulsions, robot frame: η(1/l − 1/l_t)/l² along −ray, saturated."""
    distance = np.maximum(scan.ranges, params.min_distance_m)
    active = scan.hits & (distance < params.influence_m)
    if not np.any(active):
        return np.zeros(2)
    l = distance[active]
    magnitude = params.repulsion_gain * (1.0 / l - 1.0 / params.influence_m) / (l * l)
    angles = scan.angles[active]
    return -np.array([np.sum(magnitude * np.cos(angles)), np.sum(magnitude * np.sin(angles))])


def saturated_magnitude(distance: np.ndarray, params: PotentialParams) -> np.ndarray:
    """The hybrid-formation repulsion of one obstacle at ``distance`` l (docs/hybrid.md):

        F(l) = D (1/l − 1/l_t)  for l_x < l ≤ l_t,   D (1/l_x − 1/l_t)  for l ≤ l_x,   0 beyond

    with D = ``repulsion_gain``, l_t = ``influence_m`` (the sensors' reach), l_x =
    ``min_distance_m`` (the limited distance, where the force saturates).
    """
    l = np.maximum(np.asarray(distance, dtype=float), params.min_distance_m)
    force = params.repulsion_gain * (1.0 / l - 1.0 / params.influence_m)
    return np.where(l <= params.influence_m, force, 0.0)


def saturated_repulsion(scan: RangeScan, params: PotentialParams) -> np.ndarray:
    """Sum of the rays' :func:`saturated_magnitude` along −ray, robot frame (rays that hit)."""
    magnitude = np.where(scan.hits, saturated_magnitude(scan.ranges, params), 0.0)
    return -np.array(
        [np.sum(magnitude * np.cos(scan.angles)), np.sum(magnitude * np.sin(scan.angles))]
    )


def repulsion_from_points(
    xy: np.ndarray, points: np.ndarray, clearance: float, params: PotentialParams
) -> tuple[np.ndarray, np.ndarray]:
    """Saturated repulsion at positions ``xy`` (..., 2) from obstacle points (K, 2), world frame.

    Distances are measured from a body of radius ``clearance`` (the robot's shell) to the points.
    Returns the force (..., 2) and the nearest gap (...,), for predictors that roll the field out
    over many candidate positions at once.
    """
    if len(points) == 0:
        return np.zeros_like(xy), np.full(xy.shape[:-1], np.inf)
    rel = xy[..., None, :] - points  # (..., K, 2), from the points to the robot
    centre = np.hypot(rel[..., 0], rel[..., 1])
    gap = centre - clearance
    magnitude = saturated_magnitude(gap, params) / np.maximum(centre, 1e-9)
    return np.sum(magnitude[..., None] * rel, axis=-2), np.min(gap, axis=-1)


def with_vortex(repulse: np.ndarray, toward: np.ndarray, share: float) -> np.ndarray:
    """Repulsion turned partly sideways, towards the side of ``toward`` (a vortex field).

    A pure repulsion cancels the attraction in front of a wall and leaves the robot turning on
    the spot; rotating a ``share`` of it by 90° makes the robot slide along the obstacle instead.
    Broadcasts over leading axes (..., 2), e.g. one row per candidate of a predictor.
    """
    repulse = np.asarray(repulse, dtype=float)
    tangent = np.empty_like(repulse)
    tangent[..., 0], tangent[..., 1] = -repulse[..., 1], repulse[..., 0]
    # The two-term sum of tangent * toward, written out (the same rounding as np.sum's).
    flip = tangent[..., 0] * toward[..., 0] + tangent[..., 1] * toward[..., 1] < 0.0
    return (1.0 - share) * repulse + share * np.where(flip[..., None], -tangent, tangent)


def attraction_rows(to_goal: np.ndarray, params: PotentialParams) -> np.ndarray:
    """:func:`attraction` for (G, 2) rows, one robot each."""
    distance = np.hypot(to_goal[:, 0], to_goal[:, 1])
    capped = params.attraction_cap_m / np.maximum(distance, params.attraction_cap_m)
    return (
        params.attraction_gain
        * np.where(distance[:, None] <= params.attraction_cap_m, 1.0, capped[:, None])
        * to_goal
    )


def repulsion_rows(
    ranges: np.ndarray, hits: np.ndarray, angles: np.ndarray, params: PotentialParams
) -> np.ndarray:
    """:func:`repulsion` for (G, R) scans (ray yaws ``angles`` (R,)), robot frames, (G, 2)."""
    distance = np.maximum(ranges, params.min_distance_m)
    active = hits & (distance < params.influence_m)
    magnitude = params.repulsion_gain * (1.0 / distance - 1.0 / params.influence_m) / distance**2
    magnitude = np.where(active, magnitude, 0.0)
    # Row sums, not a matrix product: BLAS would sum a row differently for one row than for
    # many, and the batched path must compute each robot exactly as its own agent does.
    return -np.column_stack(
        [(magnitude * np.cos(angles)).sum(axis=1), (magnitude * np.sin(angles)).sum(axis=1)]
    )
