"""The leader–follower formation law (docs/algorithms.md, "Formation keeping"): a follower's
Twist from its pose estimate, the leader's pose and twist as received over the radio, and its slot.

A law turns the geometry into a position error e_d and an orientation error e_θ; an *error
controller* turns those into two rates — :class:`ProportionalController` or the Mamdani
:class:`~lfbullet.control.fuzzy.FuzzyController` — and the law maps the rates back to (v, ω),
adding what the leader's motion requires. Laws never saturate (``control/wheels.py`` does) and hold
no state, so a saturated command only slows convergence: there is nothing to wind up.

Everything is numpy over followers: poses (..., 3) as (x, y, yaw), offsets (..., 2) in the
leader's frame; :meth:`CartesianLaw.command` is the one-follower form returning a Twist.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from lfbullet.core.schema import spec_field
from lfbullet.core.se2 import to_world
from lfbullet.core.types import Pose2D, Twist, wrap_angles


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
    x, y = to_world((leader[0], leader[1], leader[2]), ox, oy)
    ux, uy = leader_v - leader_omega * oy, leader_omega * ox  # slot velocity, leader frame
    sign = np.where(ux < 0.0, -1.0, 1.0)
    return SlotReference(
        x=x,
        y=y,
        heading=wrap_angles(leader[2] + np.arctan2(sign * uy, sign * ux)),
        speed=sign * np.hypot(ux, uy),
        omega=np.full_like(ox, leader_omega),
    )


@dataclass(frozen=True)
class CartesianLaw:
    """Kanayama-style tracking of the slot in the follower's frame (Kanayama et al. 1990).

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

    def rates(
        self,
        follower: np.ndarray,
        leader: np.ndarray,
        leader_twist: tuple[float, float],
        offset: np.ndarray,
        controller: ErrorController,
    ) -> tuple[np.ndarray, np.ndarray]:
        """(v, ω) arrays for follower poses (..., 3) with slots ``offset`` (..., 2)."""
        ref = slot_reference(leader, *leader_twist, offset)
        x, y, yaw = np.moveaxis(np.asarray(follower, dtype=float), -1, 0)
        dx, dy = ref.x - x, ref.y - y
        e_x = np.cos(yaw) * dx + np.sin(yaw) * dy
        e_lat = np.sin(ref.heading) * dx - np.cos(ref.heading) * dy
        heading_error = wrap_angles(ref.heading - yaw)
        e_theta = wrap_angles(heading_error - np.arctan2(e_lat, self.lookahead_m))
        u_d, u_theta = controller(e_x, e_theta)
        return ref.speed * np.cos(heading_error) + u_d, ref.omega + u_theta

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
