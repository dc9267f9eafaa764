"""Torque-level path tracking: the adaptive two-layer NN controller of Li & Chen (2005), and PD.

Model (Li & Chen 2005, §2.1). The tracked point p = [x + d cos θ, y + d sin θ] lies d ahead of
the axle; with T = [[cos θ, sin θ], [−sin θ, cos θ]] the robot-frame velocity is
η = T ṗ = [v, d ω], and the wheel torques τ = [τ_l, τ_r] drive it as

    M0 T p̈ + M0 Ṫ ṗ = Sᵀ B τ − τ̄d,    M0 = diag(m, I / d²),
    Sᵀ B = (1 / r) [[1, 1], [−b / 2d, b / 2d]]      (r wheel radius, b axle length)

Only Sᵀ B (the robot's geometry) is known to the controller; m, I, friction and τ̄d are not.

Errors (Li & Chen 2005, §2.2). e = p − p_d, ṗ_r = ṗ_d − Λ e, z = ṗ − ṗ_r = ė + Λ e and
z̃ = T z, so that M0 dz̃/dt = Sᵀ B τ − f(X) − τ̄d with f(X) = M0 (T p̈_r + Ṫ ṗ_r) the unknown
dynamics the network estimates.

Control, eq. (1), after Lewis, Yesildirek & Liu (1996), "Multilayer neural-net robot controller
with guaranteed tracking performance", IEEE Trans. Neural Networks 7(2):

    τ = (Sᵀ B)⁻¹ (f̂(X) − K z̃ + γ),   f̂(X) = Ŵᵀ σ(V̂ᵀ X),   K = diag(k1, k2) > 0
    γ = −K_Y (‖Ŷ‖_F + Y_M) z̃ − J z̃ / max(‖z̃‖, ε),   Ŷ = diag(Ŵ, V̂)

Tuning, eq. (2) (Lewis et al. 1996, Theorem 3.3: augmented backpropagation with
e-modification; F, U > 0, κ > 0; the signs are theirs with r = −z̃, since there e = q_d − q):

    dŴ/dt = F σ̂′ V̂ᵀ X z̃ᵀ − F σ̂ z̃ᵀ − κ F ‖z̃‖ Ŵ
    dV̂/dt = −U X (σ̂′ᵀ Ŵ z̃)ᵀ − κ U ‖z̃‖ V̂

σ̂ = [1, σ(V̂ᵀX)] (the 1 is the output layer's threshold) and σ̂′ its Jacobian. Departures,
for a 20 Hz firmware loop: the tuning ODEs are integrated by forward Euler once per tick; the
switching term J z̃/‖z̃‖ gets a boundary layer of width ε (it chatters otherwise); X is
[1, T ṗ_r, T p̈_r, v, ω] scaled to order one; F = f·I and U = u·I. The same structure with the
network and γ removed, τ = −(Sᵀ B)⁻¹ K z̃, is the PD baseline (P gain KΛ, D gain K on e).
Fierro & Lewis (1998), "Control of a nonholonomic mobile robot using neural networks", IEEE
Trans. Neural Networks 9(4), apply the same tuning laws to a nonholonomic robot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from lfbullet.control.reference import ReferenceState
from lfbullet.core.robot_model import DiffDriveGeometry
from lfbullet.core.schema import spec_field

N_INPUTS = 7  # X = [1, T ṗ_r (2), T p̈_r (2), v, ω]


@dataclass(frozen=True)
class TorqueGains:
    """Gains shared by the PD and the NN torque trackers."""

    lookahead_m: float = spec_field(
        0.03, doc="d: the tracked point lies this far ahead of the axle", unit="m", gt=0.0
    )
    lam: float = spec_field(2.0, doc="Λ = λ I in z = ė + Λ e", unit="1/s", gt=0.0)
    k_forward: float = spec_field(
        1.0, doc="k1 of K: along-track velocity-error gain", unit="N s/m", gt=0.0
    )
    k_lateral: float = spec_field(
        1.0, doc="k2 of K: cross-track velocity-error gain", unit="N s/m", gt=0.0
    )


@dataclass(frozen=True)
class NNParams:
    """The network, its tuning laws and the robust term γ (Lewis et al. 1996)."""

    hidden: int = spec_field(10, doc="sigmoid units in the hidden layer", ge=1, le=200)
    f_rate: float = spec_field(
        1.0, doc="F = f I: output-layer learning rate", unit="N s/m per s", gt=0.0
    )
    u_rate: float = spec_field(0.1, doc="U = u I: hidden-layer learning rate", gt=0.0)
    kappa: float = spec_field(0.5, doc="κ: e-modification weight leakage", gt=0.0)
    k_y: float = spec_field(
        0.01, doc="K_Y: gain of the weight-norm robust term", unit="N s/m", ge=0.0
    )
    y_m: float = spec_field(1.0, doc="Y_M: assumed bound on the ideal weights' norm", ge=0.0)
    j: float = spec_field(
        0.08, doc="J: switching gain against τ̄d and the approximation error", unit="N", ge=0.0
    )
    j_width: float = spec_field(
        0.04, doc="ε: boundary layer of the switching term", unit="m/s", gt=0.0
    )
    init_scale: float = spec_field(
        1.0, doc="hidden weights V̂ start uniform in ±init_scale (Ŵ starts at 0)", ge=0.0
    )
    speed_scale: float = spec_field(0.1, doc="speeds are divided by this in X", unit="m/s", gt=0.0)
    accel_scale: float = spec_field(
        0.1, doc="accelerations are divided by this in X", unit="m/s^2", gt=0.0
    )
    turn_scale: float = spec_field(1.0, doc="ω is divided by this in X", unit="rad/s", gt=0.0)


def input_matrix(geometry: DiffDriveGeometry, lookahead_m: float) -> np.ndarray:
    """Sᵀ B (2, 2): wheel torques [τ_l, τ_r] (N m) -> generalised forces on η = [v, d ω] (N)."""
    r, half = geometry.wheel_radius_m, 0.5 * geometry.axle_m / lookahead_m
    return np.array([[1.0, 1.0], [-half, half]]) / r


def rotation(yaw: float) -> np.ndarray:
    """T(θ): world-frame vectors to the robot frame."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, s], [-s, c]])


@dataclass(frozen=True, slots=True)
class TrackingError:
    """One tick's errors: e (m, world), z̃ (m/s, robot frame) and the NN inputs' raw parts."""

    e: np.ndarray
    z_tilde: np.ndarray
    u_r: np.ndarray  # T ṗ_r
    a_r: np.ndarray  # T p̈_r


def tracking_error(
    pose: np.ndarray, v: float, omega: float, ref: ReferenceState, gains: TorqueGains
) -> TrackingError:
    """e, z̃ and the robot-frame reference velocity and acceleration for pose [x, y, θ]."""
    d, lam = gains.lookahead_m, gains.lam
    x, y, yaw = pose
    t = rotation(yaw)
    p = np.array([x + d * math.cos(yaw), y + d * math.sin(yaw)])
    dp = t.T @ np.array([v, d * omega])
    e, de = p - ref.p, dp - ref.dp
    dp_r, ddp_r = ref.dp - lam * e, ref.ddp - lam * de
    return TrackingError(e=e, z_tilde=t @ (dp - dp_r), u_r=t @ dp_r, a_r=t @ ddp_r)


class TwoLayerNN:
    """f̂(X) = Ŵᵀ σ̂(V̂ᵀ X) with the tuning laws of eq. (2); X includes its leading 1."""

    def __init__(self, params: NNParams, rng: np.random.Generator, n_out: int = 2) -> None:
        self.params = params
        s = params.init_scale
        self.V = rng.uniform(-s, s, (N_INPUTS, params.hidden))
        self.W = np.zeros((params.hidden + 1, n_out))

    def forward(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """f̂ (n_out,), σ̂ (h + 1,) and σ̂′ (h + 1, h) at input x."""
        hidden = 1.0 / (1.0 + np.exp(-(x @ self.V)))
        sigma = np.concatenate([[1.0], hidden])
        dsigma = np.vstack([np.zeros(len(hidden)), np.diag(hidden * (1.0 - hidden))])
        return sigma @ self.W, sigma, dsigma

    def tune(
        self, x: np.ndarray, z: np.ndarray, sigma: np.ndarray, dsigma: np.ndarray, dt: float
    ) -> None:
        """One forward-Euler step of eq. (2) over ``dt`` seconds (σ̂, σ̂′ from :meth:`forward`)."""
        p = self.params
        leak = p.kappa * float(np.linalg.norm(z))
        d_w = p.f_rate * (np.outer(dsigma @ (self.V.T @ x) - sigma, z) - leak * self.W)
        d_v = p.u_rate * (-np.outer(x, dsigma.T @ (self.W @ z)) - leak * self.V)
        self.W = self.W + dt * d_w
        self.V = self.V + dt * d_v

    def norms(self) -> tuple[float, float]:
        """‖Ŵ‖_F and ‖V̂‖_F."""
        return float(np.linalg.norm(self.W)), float(np.linalg.norm(self.V))


@dataclass(frozen=True, slots=True)
class TorqueStep:
    """One tick of a torque tracker: the wheel torques and what produced them."""

    torques: np.ndarray  # (2,) [τ_l, τ_r], N m, clipped to the motor bound
    error: TrackingError
    f_hat: np.ndarray  # (2,) NN estimate of f (zeros for PD), N
    weight_norms: tuple[float, float]  # ‖Ŵ‖_F, ‖V̂‖_F (zeros for PD)


class TorqueTracker:
    """PD (``law="pd"``) or adaptive NN (``law="nn"``) torques onto a moving reference."""

    def __init__(
        self,
        law: Literal["pd", "nn"],
        geometry: DiffDriveGeometry,
        gains: TorqueGains,
        nn: NNParams,
        rng: np.random.Generator,
    ) -> None:
        self.law = law
        self.geometry = geometry
        self.gains = gains
        self.nn_params = nn
        self.K = np.array([gains.k_forward, gains.k_lateral])
        self._inverse = np.linalg.inv(input_matrix(geometry, gains.lookahead_m))
        self.nn = TwoLayerNN(nn, rng) if law == "nn" else None

    def inputs(self, err: TrackingError, v: float, omega: float) -> np.ndarray:
        """X = [1, T ṗ_r, T p̈_r, v, ω], each part divided by its scale."""
        p = self.nn_params
        return np.concatenate(
            [
                [1.0],
                err.u_r / p.speed_scale,
                err.a_r / p.accel_scale,
                [v / p.speed_scale, omega / p.turn_scale],
            ]
        )

    def step(
        self, pose: np.ndarray, v: float, omega: float, ref: ReferenceState, dt: float
    ) -> TorqueStep:
        """Torques for this tick from the estimated pose and speeds; tunes the NN by ``dt``."""
        err = tracking_error(pose, v, omega, ref, self.gains)
        z = err.z_tilde
        force = -self.K * z
        f_hat = np.zeros(2)
        norms = (0.0, 0.0)
        if self.nn is not None:
            x = self.inputs(err, v, omega)
            f_hat, sigma, dsigma = self.nn.forward(x)
            force = force + f_hat + self._robust(z)
            self.nn.tune(x, z, sigma, dsigma, dt)
            norms = self.nn.norms()
        limit = self.geometry.max_wheel_torque_nm
        torques = np.clip(self._inverse @ force, -limit, limit)
        return TorqueStep(torques=torques, error=err, f_hat=f_hat, weight_norms=norms)

    def _robust(self, z: np.ndarray) -> np.ndarray:
        """γ = −K_Y (‖Ŷ‖_F + Y_M) z̃ − J z̃ / max(‖z̃‖, ε)."""
        assert self.nn is not None
        p = self.nn_params
        w, v = self.nn.norms()
        norm_y = math.hypot(w, v)
        size = max(float(np.linalg.norm(z)), p.j_width)
        return -p.k_y * (norm_y + p.y_m) * z - p.j * z / size
