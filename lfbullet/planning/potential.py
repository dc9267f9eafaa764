"""Artificial potential fields (Khatib 1986; seed 001's saturated repulsion, ALGORITHMS §8).

Forces are computed in the robot frame from a range scan, so an agent can steer by them with no
map: each ray that hits contributes a repulsion along the ray, away from the obstacle.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfbullet.schema import spec_field
from lfbullet.types import RangeScan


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
    repulsion_gain: float = spec_field(0.001, doc="η (D in seed 001): repulsion strength", ge=0.0)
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


def with_vortex(repulse: np.ndarray, toward: np.ndarray, share: float) -> np.ndarray:
    """Repulsion turned partly sideways, towards the side of ``toward`` (a vortex field).

    A pure repulsion cancels the attraction in front of a wall and leaves the robot turning on
    the spot; rotating a ``share`` of it by 90° makes the robot slide along the obstacle instead.
    """
    tangent = np.array([-repulse[1], repulse[0]])
    if tangent @ toward < 0.0:
        tangent = -tangent
    return (1.0 - share) * repulse + share * tangent
