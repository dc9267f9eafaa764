"""Laplacian (graph-consensus) formation law for unicycle followers (pure numpy).

The consensus problem with biases (Olfati-Saber & Murray, "Consensus problems in networks of
agents with switching topology and time-delays", IEEE TAC 49(9), 2004): with the graph's
incidence matrix I (N × E) and W = I_E, L = I W Iᵀ; for single integrators
ẋ = −L (x − b) drives every x_i − b_i to a common value, i.e. the robots to the shape b.
Falconi, Gowal & Martinoli ("Graph-based distributed control of non-holonomic vehicles endowed
with local positioning information engaged in escorting missions", ICRA 2010) map it onto
unicycles that measure only range e_ij and bearing α_ij (own frame) to each neighbour j, with the
desired range B_ij (−L_ij = 1 for a neighbour):

    e_x = c Σ_j (e_ij − B_ij) cos α_ij,   e_y = c Σ_j (e_ij − B_ij) sin α_ij
    Δr = √(e_x² + e_y²),   Δθ = atan2(e_y, e_x)
    u = K_u Δr cos Δθ,     ω = K_ω Δθ

(each neighbour pulls the robot towards itself when too far and pushes it away when too close).
c = 1/(|N_i| + 1) in the paper's equation and in the group's obstacle-world follower
(obstacle_follower_laplacian.c, the code of Fig. 4b; its crossing follower computes c and does
not apply it): ``normalise``, default off. The paper and that code write u = K_u Δr; the
cos Δθ factor (Falconi et al.; ``cos_factor``, default on) makes the robot back up rather than
drive away while it turns towards a target behind it. Course gains K_u = 0.3, K_ω = 0.4 in its
units; its wheel mapping (7.84 m/s per unit) gives the SI defaults K_u = 2.35 1/s, K_ω = 3.14 1/s.

This distance form (the paper's, and its code's) only fixes the distances along the edges: on a
graph that is not rigid (a path, a tree) the formation can fold, and any formation may rotate
about the leader. The displacement form (``form: displacement``; Olfati-Saber & Murray 2004;
Ren & Beard, *Distributed consensus in multi-vehicle cooperative control*, Springer 2008,
ch. 2) uses the relative positions themselves. Robot i turns each ping into the world-frame
offset z_ij = R(ψ̂_i) e_ij (cos α_ij, sin α_ij) with its own heading estimate ψ̂_i, and with the
desired offset d_ij = g_j − g_i between the slots (world frame):

    e_i = c Σ_j (z_ij − d_ij)                     (world frame; zero exactly on the shape)
    (e_x, e_y) = R(ψ̂_i)ᵀ e_i                      (back into the robot frame)

and the same Δr, Δθ, u, ω as above. Any slot pattern on any connected graph that reaches the
leader is the only equilibrium (the leader is a fixed reference, the followers' errors are
consensus errors with biases), at the price of needing a heading estimate: an error δψ in ψ̂_i
rotates the robot's target by δψ about its neighbours.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from lfbullet.core.schema import spec_field
from lfbullet.core.types import wrap_angles

COURSE_SPEED_SCALE = 1000.0 * 6.28 / 801.0  # course forward-command units -> m/s (7.84)


@dataclass(frozen=True)
class LaplacianGains:
    k_u: float = spec_field(2.35, doc="forward gain K_u on the consensus error", unit="1/s", ge=0.0)
    k_omega: float = spec_field(
        3.14, doc="turn gain K_ω on the consensus direction", unit="1/s", ge=0.0
    )
    normalise: bool = spec_field(
        False,
        doc="divide the error by |N_i| + 1 (the paper's equation and its obstacle-world code)",
    )
    cos_factor: bool = spec_field(
        True, doc="u = K_u Δr cos Δθ (off: u = K_u Δr, the paper's and its code's)"
    )
    form: Literal["distance", "displacement"] = spec_field(
        "distance",
        doc="distance: range errors along the bearings (the paper's code); displacement: "
        "relative positions in the world frame of the own heading estimate (holds any shape)",
    )
    k_i: float = spec_field(
        0.0,
        doc="displacement form: gain on the world-frame integral of the error (removes the "
        "lag v/K_u behind a moving leader; 0: off)",
        unit="1/s²",
        ge=0.0,
    )
    i_limit_mps: float = spec_field(
        0.12, doc="the integral term is clipped to this norm (anti-windup)", unit="m/s", ge=0.0
    )


def consensus_error(
    ranges: np.ndarray, bearings: np.ndarray, desired: np.ndarray, normalise: bool = False
) -> np.ndarray:
    """(e_x, e_y) (..., 2) in the robot frame from K neighbours' (..., K) ranges and bearings."""
    pull = ranges - desired
    error = np.stack(
        [np.sum(pull * np.cos(bearings), axis=-1), np.sum(pull * np.sin(bearings), axis=-1)],
        axis=-1,
    )
    if normalise:
        error = error / (ranges.shape[-1] + 1.0)
    return error


def displacement_error_world(
    ranges: np.ndarray,
    bearings: np.ndarray,
    desired_offsets: np.ndarray,
    yaw: np.ndarray | float,
    normalise: bool = False,
) -> np.ndarray:
    """World-frame e_i = Σ_j (z_ij − d_ij) (..., 2): z_ij the neighbour's offset rotated into the
    world frame by the own heading estimate ``yaw`` (...,), ``desired_offsets`` (..., K, 2) the
    world-frame slot differences g_j − g_i."""
    yaw = np.asarray(yaw, dtype=float)[..., None]
    world = np.stack([ranges * np.cos(bearings + yaw), ranges * np.sin(bearings + yaw)], axis=-1)
    error = np.sum(world - desired_offsets, axis=-2)
    if normalise:
        error = error / (ranges.shape[-1] + 1.0)
    return error


def world_to_robot(vector: np.ndarray, yaw: np.ndarray | float) -> np.ndarray:
    """A world-frame vector (..., 2) in the frame of a robot heading ``yaw`` (...,)."""
    c, s = np.cos(yaw), np.sin(yaw)
    return np.stack(
        [c * vector[..., 0] + s * vector[..., 1], -s * vector[..., 0] + c * vector[..., 1]],
        axis=-1,
    )


def displacement_error(
    ranges: np.ndarray,
    bearings: np.ndarray,
    desired_offsets: np.ndarray,
    yaw: np.ndarray | float,
    normalise: bool = False,
) -> np.ndarray:
    """(e_x, e_y) (..., 2) in the robot frame of :func:`displacement_error_world`."""
    world = displacement_error_world(ranges, bearings, desired_offsets, yaw, normalise)
    return world_to_robot(world, np.asarray(yaw, dtype=float))


def velocity_to_command(
    velocity: np.ndarray, gains: LaplacianGains
) -> tuple[np.ndarray, np.ndarray]:
    """u = ||v|| (cos Δθ), ω = K_ω Δθ, Δθ = atan2(v_y, v_x), from a robot-frame velocity."""
    speed = np.hypot(velocity[..., 0], velocity[..., 1])
    delta_theta = wrap_angles(np.arctan2(velocity[..., 1], velocity[..., 0]))
    u = speed * (np.cos(delta_theta) if gains.cos_factor else 1.0)
    return u, gains.k_omega * delta_theta


def error_to_command(error: np.ndarray, gains: LaplacianGains) -> tuple[np.ndarray, np.ndarray]:
    """u = K_u Δr (cos Δθ), ω = K_ω Δθ from a robot-frame consensus error (..., 2)."""
    return velocity_to_command(gains.k_u * error, gains)


class DisplacementLaw:
    """The displacement form with its optional world-frame integral (one per robot of a batch):
    v = K_u e_i + K_I ∫ e_i dt, ||K_I ∫ e_i dt|| ≤ ``i_limit_mps``. Behind a leader moving at a
    constant velocity the proportional law alone trails by v/K_u per link (more down a chain);
    the integral holds that velocity instead, so the shape is held exactly."""

    def __init__(self, gains: LaplacianGains, shape: tuple[int, ...] = ()) -> None:
        self.gains = gains
        self.integral = np.zeros(shape + (2,))

    def step(
        self,
        ranges: np.ndarray,
        bearings: np.ndarray,
        desired_offsets: np.ndarray,
        yaw: np.ndarray | float,
        dt: float,
    ) -> tuple[np.ndarray, np.ndarray]:
        """(u m/s, ω rad/s) from the neighbours' pings and the own heading estimate."""
        g = self.gains
        error = displacement_error_world(ranges, bearings, desired_offsets, yaw, g.normalise)
        velocity = g.k_u * error
        if g.k_i > 0.0:
            self.integral = self.integral + error * dt
            term = g.k_i * self.integral
            norm = np.hypot(term[..., 0], term[..., 1])[..., None]
            scale = np.minimum(1.0, g.i_limit_mps / np.maximum(norm, 1e-12))
            self.integral = self.integral * scale
            velocity = velocity + term * scale
        return velocity_to_command(world_to_robot(velocity, np.asarray(yaw, dtype=float)), g)


def laplacian_command(
    ranges: np.ndarray, bearings: np.ndarray, desired: np.ndarray, gains: LaplacianGains
) -> tuple[np.ndarray, np.ndarray]:
    """(u m/s, ω rad/s) of the distance-form law; batched over leading axes of (..., K) inputs."""
    return error_to_command(consensus_error(ranges, bearings, desired, gains.normalise), gains)


def displacement_command(
    ranges: np.ndarray,
    bearings: np.ndarray,
    desired_offsets: np.ndarray,
    yaw: np.ndarray | float,
    gains: LaplacianGains,
) -> tuple[np.ndarray, np.ndarray]:
    """(u m/s, ω rad/s) of the displacement-form law (see the module docstring)."""
    error = displacement_error(ranges, bearings, desired_offsets, yaw, gains.normalise)
    return error_to_command(error, gains)
