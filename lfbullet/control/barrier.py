"""Safety barrier certificates on a unicycle's offset point (Wang, Ames & Egerstedt 2017,
"Safety barrier certificates for collisions-free multirobot systems", IEEE Trans. Robotics
33(3)), with the reciprocal half share of van den Berg, Guy, Lin & Manocha (2011, "Reciprocal
n-body collision avoidance", Robotics Research, STAR 70).

A potential field only *adds* a push to the command; at speed, or against a pull towards a slot
on the far side of a mate, the sum can still drive two robots into each other, and the speed
and turn-rate limits applied after it can cut the avoiding part away. A barrier certificate is
a hard last filter instead. The robot steers its offset point p̂ = p + d (cos θ, sin θ), whose
velocity u it sets freely (:mod:`lfbullet.control.offset_point`). For every point q it must keep
R clear of, h = ‖p̂ − q‖² − R² must satisfy ḣ ≥ −γ h, so h ≥ 0 is never left:

    obstacle point (still):   2 (p̂ − q)ᵀ u ≥ −γ h                          (all the duty)
    team mate j:              2 (p̂ − p̂_j)ᵀ (u − (u_i⁰ + u_j⁰)/2) ≥ −γ h / 2   (half each)

where u_i⁰ is the robot's own last command and u_j⁰ the mate's radioed one: if both robots
obey their half, 2 (p̂ − p̂_j)ᵀ (u − u_j) ≥ −γ h holds for the pair, and a team moving together
at one velocity is not held back (a split over absolute velocities would brake every robot that
follows a mate). The speed and turn-rate limits are linear in u too and join the constraints, so
the answer needs no clipping afterwards (clipping v and ω one by one turns the command and can
undo the avoidance). The command is the u closest to the nominal one under all of them: a
quadratic programme in two unknowns, solved exactly by enumerating its vertices. With the
points kept R = radius + d + margin from obstacle points and 2 (radius + d) + margin from a
mate's point, the bodies stay ``margin`` apart.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfbullet.core.schema import spec_field


@dataclass(frozen=True)
class BarrierParams:
    enabled: bool = spec_field(
        True, doc="filter the command through the safety barrier certificates"
    )
    rate: float = spec_field(
        2.0, doc="γ: how fast the barrier h may shrink, ḣ ≥ −γ h", unit="1/s", gt=0.0
    )
    margin_m: float = spec_field(
        0.02,
        doc="clearance kept between bodies (pose estimates, radio latency, ray spacing)",
        unit="m",
        ge=0.0,
    )
    reach_m: float = spec_field(
        0.15, doc="points farther than this beyond the clearance are left out", unit="m", gt=0.0
    )


def barrier_rows(
    point: np.ndarray,
    others: np.ndarray,
    clearance: float,
    rate: float,
    share: float = 1.0,
    velocity: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Constraints A u ≤ b, one row per point q of ``others`` (K, 2), that keep the steered
    ``point`` ``clearance`` R from them: A (u − m) ≤ share · γ h with A = −2 (p̂ − q),
    h = ‖p̂ − q‖² − R² and m the row's ``velocity`` (K, 2): 0 for a still point, the pair's mean
    velocity for a team mate (the reciprocal half share)."""
    rel = np.asarray(point, dtype=float) - np.asarray(others, dtype=float).reshape(-1, 2)
    a = -2.0 * rel
    b = share * rate * (np.sum(rel * rel, axis=1) - clearance**2)
    if velocity is not None:
        b = b + np.sum(a * np.asarray(velocity, dtype=float).reshape(-1, 2), axis=1)
    return a, b


def limit_rows(
    yaw: float, d: float, max_v: float, max_omega: float
) -> tuple[np.ndarray, np.ndarray]:
    """The unicycle's limits |v| ≤ max_v, |ω| ≤ max_omega as constraints on its offset point's
    velocity u (v = eᵀu, d ω = e⊥ᵀu), so that the filter meets them itself instead of having
    its answer clipped afterwards (which turns it and can undo the avoidance)."""
    e = np.array([np.cos(yaw), np.sin(yaw)])
    side = np.array([-e[1], e[0]])
    return np.vstack([e, -e, side, -side]), np.array([max_v, max_v, d * max_omega, d * max_omega])


def closest_feasible(nominal: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """argmin ‖u − nominal‖² subject to a u ≤ b, for u in the plane.

    The optimum is the nominal command, its projection onto one constraint line, or the
    meeting point of two; every candidate is tried at once and the feasible one of least cost
    kept. If none is feasible (a body already inside its clearance, boxed in), the candidate that
    violates the constraints least is taken (0 among them: stand still rather than push in).
    """
    nominal = np.asarray(nominal, dtype=float)
    if len(a) == 0 or np.all(a @ nominal <= b):
        return nominal
    norm2 = np.maximum(np.sum(a * a, axis=1), 1e-18)
    projections = nominal - ((a @ nominal - b) / norm2)[:, None] * a
    i, j = np.triu_indices(len(a), k=1)
    det = a[i, 0] * a[j, 1] - a[i, 1] * a[j, 0]
    ok = np.abs(det) > 1e-12
    i, j, det = i[ok], j[ok], det[ok]
    meets = np.column_stack(
        [(b[i] * a[j, 1] - b[j] * a[i, 1]) / det, (a[i, 0] * b[j] - a[j, 0] * b[i]) / det]
    )
    candidates = np.vstack([projections, meets, np.zeros((1, 2))])
    violation = np.max(candidates @ a.T - b, axis=1)
    cost = np.sum((candidates - nominal) ** 2, axis=1)
    feasible = violation <= 1e-9 * (1.0 + np.abs(b).max())
    if np.any(feasible):
        return candidates[np.flatnonzero(feasible)[np.argmin(cost[feasible])]]
    return candidates[np.argmin(violation)]
