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
c = 1/(|N_i| + 1) in the paper's equation; the course code computes it but does not apply it
(``normalise``, default off). The paper writes u = K_u Δr; the cos Δθ factor (Falconi et al.)
makes the robot back up rather than drive away while it turns towards a target behind it.
Course gains K_u = 0.3, K_ω = 0.4 in its units; its wheel mapping (7.84 m/s per unit) gives the
SI defaults K_u = 2.35 1/s, K_ω = 3.14 1/s.
"""

from __future__ import annotations

from dataclasses import dataclass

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
        False, doc="divide the error by |N_i| + 1 (the paper's equation; the code does not)"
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


def laplacian_command(
    ranges: np.ndarray, bearings: np.ndarray, desired: np.ndarray, gains: LaplacianGains
) -> tuple[np.ndarray, np.ndarray]:
    """(u m/s, ω rad/s) of the Laplacian law; batched over leading axes of the (..., K) inputs."""
    error = consensus_error(ranges, bearings, desired, gains.normalise)
    delta_r = np.hypot(error[..., 0], error[..., 1])
    delta_theta = wrap_angles(np.arctan2(error[..., 1], error[..., 0]))
    return gains.k_u * delta_r * np.cos(delta_theta), gains.k_omega * delta_theta
