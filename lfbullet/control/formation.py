"""Leader–follower formation laws (ALGORITHMS §5.1, §5.2): a follower's Twist from its pose
estimate, the leader's pose and twist as received over the radio, and its slot.

A law turns the geometry into a position error e_d and an orientation error e_θ; an *error
controller* turns those into two rates — :class:`ProportionalController` or the Mamdani
:class:`~lfbullet.control.fuzzy.FuzzyController` — and the law maps the rates back to (v, ω),
adding what the leader's motion requires. Laws never saturate (``control/wheels.py`` does) and hold
no state, so a saturated command only slows convergence: there is nothing to wind up.

Everything is numpy over followers: poses (..., 3) as (x, y, yaw), offsets (..., 2) in the
leader's frame; :meth:`FormationLaw.command` is the one-follower form returning a Twist.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from lfbullet.control.fuzzy import FuzzyConfig, FuzzyController
from lfbullet.schema import spec_field
from lfbullet.types import Pose2D, Twist, wrap_angles


class ErrorController(Protocol):
    """(e_d, e_θ) arrays -> two rate arrays (a speed in m/s and a turn rate in rad/s)."""

    def __call__(self, e_d: np.ndarray, e_theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]: ...


@dataclass(frozen=True)
class ProportionalController:
    """Rates proportional to the errors: k_d·e_d and k_θ·e_θ."""

    k_d: float = spec_field(1.0, doc="gain on the position error", unit="1/s", ge=0.0)
    k_theta: float = spec_field(2.0, doc="gain on the orientation error", unit="1/s", ge=0.0)

    def __call__(self, e_d: np.ndarray, e_theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return self.k_d * np.asarray(e_d, dtype=float), self.k_theta * np.asarray(e_theta, float)


@dataclass(frozen=True)
class SlotReference:
    """Where a slot is and how it moves: position (m), heading of its path (rad), signed speed.

    The slot is a point rigidly attached to the leader, so its velocity is the leader's plus
    ω_L × offset; its path heading differs from the leader's on a curve (a slot behind the leader
    on a circle points inward of the leader's heading). A slot moving backwards keeps a heading
    near the leader's with a negative speed, so followers reverse rather than turn round.
    """

    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray
    speed: np.ndarray
    omega: np.ndarray


def slot_reference(
    leader: np.ndarray, leader_v: float, leader_omega: float, offset: np.ndarray
) -> SlotReference:
    """The reference of slot(s) ``offset`` (..., 2, leader frame) of a leader pose (3,)."""
    ox, oy = np.moveaxis(np.asarray(offset, dtype=float), -1, 0)
    c, s = math.cos(leader[2]), math.sin(leader[2])
    ux, uy = leader_v - leader_omega * oy, leader_omega * ox  # slot velocity, leader frame
    sign = np.where(ux < 0.0, -1.0, 1.0)
    return SlotReference(
        x=leader[0] + c * ox - s * oy,
        y=leader[1] + s * ox + c * oy,
        heading=wrap_angles(leader[2] + np.arctan2(sign * uy, sign * ux)),
        speed=sign * np.hypot(ux, uy),
        omega=np.full_like(ox, leader_omega),
    )


class FormationLaw(ABC):
    """A leader–follower law; subclasses are frozen dataclasses of their parameters."""

    @abstractmethod
    def rates(
        self,
        follower: np.ndarray,
        leader: np.ndarray,
        leader_twist: tuple[float, float],
        offset: np.ndarray,
        controller: ErrorController,
    ) -> tuple[np.ndarray, np.ndarray]:
        """(v, ω) arrays for follower poses (..., 3) with slots ``offset`` (..., 2)."""

    def command(
        self,
        follower: Pose2D,
        leader: Pose2D,
        leader_twist: Twist,
        offset: tuple[float, float],
        controller: ErrorController,
    ) -> Twist:
        """The unsaturated Twist of one follower."""
        v, omega = self.rates(
            np.array([follower.x, follower.y, follower.yaw]),
            np.array([leader.x, leader.y, leader.yaw]),
            (leader_twist.v, leader_twist.omega),
            np.asarray(offset, dtype=float),
            controller,
        )
        return Twist(v=float(v), omega=float(omega))


@dataclass(frozen=True)
class CartesianLaw(FormationLaw):
    """Kanayama-style tracking of the slot in the follower's frame (ALGORITHMS §5.2).

    e_d is the slot's position ahead of the follower along the follower's heading (negative:
    overshot). e_θ is the heading error to θ_slot - atan(e_lat / lookahead), with e_lat the
    follower's offset to the left of the slot's path: steer for a point one lookahead down that
    path. The target heading does not depend on the follower's own heading, so turning always
    reduces |e_θ| (a robot-frame lateral error would flip sign as the robot turns with the slot
    behind it, and chatter). Command: v = v_slot cos(θ_slot - θ) + u_d, ω = ω_L + u_θ, with
    (u_d, u_θ) the controller's rates. Linearised, e_lat obeys ë + k ė + k v_slot e / lookahead
    = 0 for a proportional k = k_θ: stable whenever the slot moves forward; at rest the follower
    still closes e_d but may keep a pure lateral offset.
    """

    lookahead_m: float = spec_field(
        0.1, doc="distance down the slot's path that the follower steers for", unit="m", gt=0.0
    )

    def rates(self, follower, leader, leader_twist, offset, controller):
        ref = slot_reference(leader, *leader_twist, offset)
        x, y, yaw = np.moveaxis(np.asarray(follower, dtype=float), -1, 0)
        dx, dy = ref.x - x, ref.y - y
        e_x = np.cos(yaw) * dx + np.sin(yaw) * dy
        e_lat = np.sin(ref.heading) * dx - np.cos(ref.heading) * dy
        heading_error = wrap_angles(ref.heading - yaw)
        e_theta = wrap_angles(heading_error - np.arctan2(e_lat, self.lookahead_m))
        u_d, u_theta = controller(e_x, e_theta)
        return ref.speed * np.cos(heading_error) + u_d, ref.omega + u_theta


@dataclass(frozen=True)
class SeparationBearingLaw(FormationLaw):
    """Desai's l–ψ law on an offset point d ahead of the follower's axle (ALGORITHMS §5.1).

    e_d = l_d - l and e_θ = ψ_d - ψ (wrapped); the controller's rates are the wanted l̇ and ψ̇
    (a proportional controller gives Desai's a1 = k_d, a2 = k_θ). (l_d, ψ_d) are the polar
    coordinates, in the leader's frame, of the slot pushed d along the slot's path, so the axle
    itself settles on the slot on lines and circles alike. With A = l̇ + v_L cos ψ and
    B = l ψ̇ - v_L sin ψ + l ω_L the kinematics give [v; dω] = Rot(γ) [A; B]: Desai's
    ρ = A / cos γ, v = ρ - d ω tan γ is the same expression with its removable singularity at
    cos γ = 0 divided out, so no guard is needed there (the matrix has determinant d > 0).
    """

    offset_point_m: float = spec_field(
        0.05, doc="d: how far ahead of the axle the controlled point is (> 0)", unit="m"
    )

    def __post_init__(self) -> None:
        if not self.offset_point_m > 0.0:
            raise ValueError("offset_point_m must be > 0")

    def rates(self, follower, leader, leader_twist, offset, controller):
        d = self.offset_point_m
        v_l, omega_l = leader_twist
        ref = slot_reference(leader, v_l, omega_l, offset)
        along = ref.heading - leader[2]  # slot path heading in the leader frame
        ox, oy = np.moveaxis(np.asarray(offset, dtype=float), -1, 0)
        l_d = np.hypot(ox + d * np.cos(along), oy + d * np.sin(along))
        psi_d = np.arctan2(oy + d * np.sin(along), ox + d * np.cos(along))
        x, y, yaw = np.moveaxis(np.asarray(follower, dtype=float), -1, 0)
        px, py = x + d * np.cos(yaw) - leader[0], y + d * np.sin(yaw) - leader[1]
        sep = np.hypot(px, py)
        psi = wrap_angles(np.arctan2(py, px) - leader[2])
        gamma = leader[2] + psi - yaw
        sep_rate, bearing_rate = controller(l_d - sep, wrap_angles(psi_d - psi))
        a = sep_rate + v_l * np.cos(psi)
        b = sep * bearing_rate - v_l * np.sin(psi) + sep * omega_l
        cg, sg = np.cos(gamma), np.sin(gamma)
        return a * cg - b * sg, (a * sg + b * cg) / d


LAWS: dict[str, type[FormationLaw]] = {
    "cartesian": CartesianLaw,
    "l_psi": SeparationBearingLaw,
}

CONTROLLERS: dict[str, type] = {
    "proportional": ProportionalController,
    "fuzzy": FuzzyConfig,
}


def make_law(name: str, params: dict[str, Any] | None = None) -> FormationLaw:
    """A formation law by its world-file name, with keyword parameters."""
    if name not in LAWS:
        raise ValueError(f"unknown formation law {name!r}; choose from {', '.join(LAWS)}")
    return LAWS[name](**(params or {}))


def make_controller(name: str, params: Any = None) -> ErrorController:
    """An error controller by name; ``params`` is its dataclass, a dict of its fields or None."""
    if name not in CONTROLLERS:
        raise ValueError(f"unknown controller {name!r}; choose from {', '.join(CONTROLLERS)}")
    config = (
        params if isinstance(params, CONTROLLERS[name]) else CONTROLLERS[name](**(params or {}))
    )
    return FuzzyController(config) if isinstance(config, FuzzyConfig) else config
