"""The offset-point ("rotating centre") leader–follower law (Desai, Ostrowski & Kumar 2001).

Each robot is steered by a point ``d`` ahead of its axle, ``p̂ = p + d (cos θ, sin θ)``, whose
velocity a unicycle can set freely (for d > 0). A follower's point is sent to the leader's point
plus the slot offset ``o`` (leader frame), with proportional gains a1, a2 on the two axes:

    p̂_F* = p̂_L + R(θ_L) o,        ṗ̂_F* = v_L e_L + ω_L J (d e_L + R(θ_L) o)
    u    = ṗ̂_F* + diag(a1, a2)(p̂_F* − p̂_F) + u_extra
    v    = cos θ_F u_x + sin θ_F u_y,        ω = (−sin θ_F u_x + cos θ_F u_y) / d

(e_L = (cos θ_L, sin θ_L), J = rotation by +90°). ``u_extra`` lets a potential field push the
point as well (the hybrid formation control of docs/hybrid.md). Every function broadcasts over
leading array axes, so a predictor can run the law for a whole swarm of parameter sets at once.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfbullet.core.schema import spec_field


@dataclass(frozen=True)
class OffsetPointLaw:
    a1: float = spec_field(1.0, doc="gain on the x error of the offset point", unit="1/s", gt=0.0)
    a2: float = spec_field(1.0, doc="gain on the y error of the offset point", unit="1/s", gt=0.0)
    d_m: float = spec_field(
        0.03, doc="distance of the steered point ahead of the axle", unit="m", gt=0.0
    )


def heading(yaw: np.ndarray) -> np.ndarray:
    """(..., 2) unit vectors of headings ``yaw``."""
    return np.stack([np.cos(yaw), np.sin(yaw)], axis=-1)


def slot_target(
    leader_xy: np.ndarray,
    leader_yaw: np.ndarray,
    leader_v: np.ndarray,
    leader_omega: np.ndarray,
    offset: np.ndarray,
    d: float,
) -> tuple[np.ndarray, np.ndarray]:
    """(p̂_F*, ṗ̂_F*): where a follower's offset point belongs and how that point moves."""
    c, s = np.cos(leader_yaw), np.sin(leader_yaw)
    offset = np.asarray(offset, dtype=float)
    ox, oy = offset[..., 0], offset[..., 1]
    lx, ly = d * c + c * ox - s * oy, d * s + s * ox + c * oy  # lever from the leader's axle
    leader_xy = np.asarray(leader_xy, dtype=float)
    target = np.stack([leader_xy[..., 0] + lx, leader_xy[..., 1] + ly], axis=-1)
    velocity = np.stack(
        [leader_v * c - leader_omega * ly, leader_v * s + leader_omega * lx], axis=-1
    )
    return target, velocity


def offset_point_rates(
    xy: np.ndarray,
    yaw: np.ndarray,
    target: np.ndarray,
    target_velocity: np.ndarray,
    a1: np.ndarray,
    a2: np.ndarray,
    d: float,
    extra: np.ndarray | None = None,
    max_correction: float = np.inf,
) -> tuple[np.ndarray, np.ndarray]:
    """(v, ω) that drive the offset point of a robot at (xy, yaw) onto ``target``.

    The proportional correction diag(a1, a2)(p̂* − p̂) is limited to ``max_correction`` (m/s)
    in norm, so that far from its slot a follower's ``extra`` (its obstacle repulsion) is not
    drowned by the pull towards a slot that may lie behind an obstacle.
    """
    c, s = np.cos(yaw), np.sin(yaw)
    xy, target = np.asarray(xy, dtype=float), np.asarray(target, dtype=float)
    ux = a1 * (target[..., 0] - xy[..., 0] - d * c)
    uy = a2 * (target[..., 1] - xy[..., 1] - d * s)
    scale = np.minimum(1.0, max_correction / np.maximum(np.hypot(ux, uy), 1e-12))
    ux = ux * scale + target_velocity[..., 0]
    uy = uy * scale + target_velocity[..., 1]
    if extra is not None:
        ux, uy = ux + extra[..., 0], uy + extra[..., 1]
    return c * ux + s * uy, (c * uy - s * ux) / d
