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

from lfbullet.schema import spec_field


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


def _perp(u: np.ndarray) -> np.ndarray:
    return np.stack([-u[..., 1], u[..., 0]], axis=-1)


def slot_target(
    leader_xy: np.ndarray,
    leader_yaw: np.ndarray,
    leader_v: np.ndarray,
    leader_omega: np.ndarray,
    offset: np.ndarray,
    d: float,
) -> tuple[np.ndarray, np.ndarray]:
    """(p̂_F*, ṗ̂_F*): where a follower's offset point belongs and how that point moves."""
    e = heading(np.asarray(leader_yaw, dtype=float))
    ox, oy = np.asarray(offset, dtype=float)[..., 0], np.asarray(offset, dtype=float)[..., 1]
    rotated = ox[..., None] * e + oy[..., None] * _perp(e)
    lever = d * e + rotated
    target = np.asarray(leader_xy, dtype=float) + lever
    velocity = np.asarray(leader_v)[..., None] * e + np.asarray(leader_omega)[..., None] * _perp(
        lever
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
    e = heading(np.asarray(yaw, dtype=float))
    point = np.asarray(xy, dtype=float) + d * e
    error = np.asarray(target) - point
    correction = np.stack([np.asarray(a1) * error[..., 0], np.asarray(a2) * error[..., 1]], axis=-1)
    norm = np.linalg.norm(correction, axis=-1, keepdims=True)
    correction = correction * np.minimum(1.0, max_correction / np.maximum(norm, 1e-12))
    u = np.asarray(target_velocity, dtype=float) + correction
    if extra is not None:
        u = u + extra
    v = np.sum(e * u, axis=-1)
    omega = np.sum(_perp(e) * u, axis=-1) / d
    return v, omega
