"""Mataric "friend" formation law with P, PI and NPI forward commands (pure numpy).

Fredslund & Matarić, "A general algorithm for robot formations using local sensing and minimal
communication", IEEE TRA 18(5), 2002: each follower keeps one designated team mate, its friend,
at a target range r* and bearing θ* in its own frame. With Δr = r − r*, Δθ = wrap(θ − θ*):

    ω = K_ω Δθ
    P  : u = K_u Δr cos Δθ
    PI : u = u_P + K_I ∫ Δr dt
    NPI: u = u_P + K_I ∫ Δr f(Δθ) dt,   f(Δθ) = 1 − β / (1 + exp(−s(|Δθ| − γ)))

NPI is the nonlinear PI of Falconi, Gowal & Martinoli (ICRA 2010): γ = α₀ + ln(β − 1)/s puts
f(α₀) = 0 exactly, f(0) ≈ 1, and f → 1 − β < 0 for large bearing errors, so the integrator
discharges while the robot is misaligned. Integrals use Tustin's rule
I += Δt/2 (g_prev + g), as the course code does; the integral term is clipped to ±``i_limit_mps``
(anti-windup). Course gains K_u = 0.1, K_ω = 0.4 in its units (SI: 0.78 and 3.14 1/s through its
7.84 m/s-per-unit wheel mapping); s = 10, β = 5, α₀ = π/4. The course integrates Δθ with
K_I = 0.001 in its units (PI: I += Δt/2 (Δθ_prev + Δθ); NPI: the same on Δθ f(Δθ), with f of the
signed Δθ); integrating Δr as the paper writes needs a larger K_I to matter within a run (default
0.1 1/s²). ``integrand: bearing`` is the course code's law: u = u_P + K_I ∫ Δθ (f(Δθ)) dt with
K_I = 0.001 × 7.84 = 0.00784 m/s per rad·s through its wheel mapping (``COURSE_K_I``); the
integral then adds forward speed while the friend is off its bearing on the left.

``hold_margin_m`` (0.03 m by default; 0 is the paper's plain law) is a stop rule for a friend
that stops: the integral has learned the friend's cruising speed and would carry the follower
past it, so a follower more than the margin inside its target range keeps only a backing-off P
command and drops its integral
(conditional integration, an anti-windup; Åström & Hägglund, "Advanced PID control", 2006).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from lfbullet.core.schema import spec_field
from lfbullet.core.types import wrap_angles

COURSE_K_I = 0.001 * 1000.0 * 6.28 / 801.0  # the course's K_I through its 7.84 m/s-per-unit map


@dataclass(frozen=True)
class MataricGains:
    controller: Literal["P", "PI", "NPI"] = spec_field("PI", doc="forward command: P, PI or NPI")
    integrand: Literal["range", "bearing"] = spec_field(
        "range",
        doc="what PI / NPI integrate: range (the paper's ∫Δr) or bearing (its code's ∫Δθ, "
        "with k_i = 0.00784 m/(s·rad·s) as the course's 0.001)",
    )
    k_u: float = spec_field(0.78, doc="forward gain K_u on the range error", unit="1/s", ge=0.0)
    k_omega: float = spec_field(3.14, doc="turn gain K_ω on the bearing error", unit="1/s", ge=0.0)
    k_i: float = spec_field(0.1, doc="integral gain K_I (PI, NPI)", unit="1/s²", ge=0.0)
    i_limit_mps: float = spec_field(
        0.1, doc="the integral term is clipped to ± this", unit="m/s", ge=0.0
    )
    slope: float = spec_field(10.0, doc="NPI sigmoid slope s", unit="1/rad", gt=0.0)
    beta: float = spec_field(5.0, doc="NPI sigmoid weight β (above 1)", gt=1.0)
    alpha0: float = spec_field(
        math.pi / 4, doc="NPI: bearing error where the integrand changes sign", unit="rad", gt=0.0
    )
    hold_margin_m: float = spec_field(
        0.03,
        doc="closer than the target range by more than this, the follower does not drive "
        "forward and its integral is dropped (its friend stopped; 0: off, the paper's plain law)",
        unit="m",
        ge=0.0,
    )


def npi_weight(delta_theta: np.ndarray, gains: MataricGains) -> np.ndarray:
    """f(Δθ) = 1 − β / (1 + exp(−s(|Δθ| − γ))), γ = α₀ + ln(β − 1)/s."""
    gamma = gains.alpha0 + math.log(gains.beta - 1.0) / gains.slope
    return 1.0 - gains.beta / (1.0 + np.exp(-gains.slope * (np.abs(delta_theta) - gamma)))


class FriendLaw:
    """The friend law's state (one integrator per robot of a batch) and its step."""

    def __init__(self, gains: MataricGains, shape: tuple[int, ...] = ()) -> None:
        self.gains = gains
        self.integral = np.zeros(shape)
        self._prev = np.zeros(shape)

    def step(
        self,
        range_m: np.ndarray,
        bearing: np.ndarray,
        target_range: np.ndarray,
        target_bearing: np.ndarray,
        dt: float,
    ) -> tuple[np.ndarray, np.ndarray]:
        """(u m/s, ω rad/s) from the friend's measured range and bearing."""
        g = self.gains
        delta_r = np.asarray(range_m) - target_range
        delta_theta = wrap_angles(np.asarray(bearing) - target_bearing)
        u_p = g.k_u * delta_r * np.cos(delta_theta)
        u = u_p
        if g.controller != "P":
            error = delta_r if g.integrand == "range" else delta_theta
            integrand = error if g.controller == "PI" else error * npi_weight(delta_theta, g)
            self.integral = self.integral + 0.5 * dt * (self._prev + integrand)
            self._prev = integrand
            if g.k_i > 0.0:
                bound = g.i_limit_mps / g.k_i
                self.integral = np.clip(self.integral, -bound, bound)
            u = u + g.k_i * self.integral
        if g.hold_margin_m > 0.0:
            held = delta_r < -g.hold_margin_m
            self.integral = np.where(held, 0.0, self.integral)
            u = np.where(held, np.minimum(u_p, 0.0), u)
        return u, g.k_omega * delta_theta
