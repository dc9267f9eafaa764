"""The leader–follower law: slot reference and closed-loop convergence with both controllers.

The closed loops integrate pure unicycle kinematics at dt = 0.05 s with the e-puck's wheel
saturation (twist_to_wheels + wheels_to_twist); the leader drives at 0.06 m/s.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from lfbullet.control.formation import CartesianLaw, ProportionalController, slot_reference
from lfbullet.control.fuzzy import FuzzyConfig
from lfbullet.control.wheels import twist_to_wheels, wheels_to_twist
from lfbullet.core.types import Pose2D, Twist
from lfbullet.world.tuned_files import make_error_controller

DT = 0.05
LEADER_V = 0.06
CIRCLE_OMEGA = LEADER_V / 0.4  # a 0.4 m radius circle
SETTLE_S, BOUND_M, DURATION_S = 30.0, 0.01, 40.0


def saturate(command: Twist) -> Twist:
    """What the e-puck's wheels actually do with a command."""
    return wheels_to_twist(twist_to_wheels(command))


def unicycle_step(pose: np.ndarray, twist: Twist, dt: float = DT) -> np.ndarray:
    """Exact-enough unicycle integration over one step (midpoint heading)."""
    heading = pose[2] + 0.5 * twist.omega * dt
    return np.array(
        [
            pose[0] + twist.v * math.cos(heading) * dt,
            pose[1] + twist.v * math.sin(heading) * dt,
            math.remainder(pose[2] + twist.omega * dt, 2 * math.pi),
        ]
    )


def slot_errors(law, controller, leader_omega, offset, start_error, duration_s=DURATION_S):
    """Distance of the follower's axle from its slot at every tick."""
    leader = np.zeros(3)
    ref = slot_reference(leader, LEADER_V, leader_omega, np.array(offset))
    follower = np.array([ref.x, ref.y, ref.heading]) + np.array(start_error)
    errors = []
    for _ in range(int(round(duration_s / DT))):
        twist = law.command(
            Pose2D(*follower), Pose2D(*leader), Twist(LEADER_V, leader_omega), offset, controller
        )
        follower = unicycle_step(follower, saturate(twist))
        leader = unicycle_step(leader, Twist(LEADER_V, leader_omega))
        ref = slot_reference(leader, LEADER_V, leader_omega, np.array(offset))
        errors.append(math.hypot(follower[0] - ref.x, follower[1] - ref.y))
    return np.array(errors)


def controller(name: str):
    """The stacks' own error controller of that name, with its default parameters."""
    return make_error_controller(name, ProportionalController(), FuzzyConfig())


@pytest.mark.parametrize("path", ["line", "circle"])
@pytest.mark.parametrize("controller_name", ["proportional", "fuzzy"])
@pytest.mark.parametrize("offset", [(-0.15, 0.0), (-0.1, 0.1)])
def test_follower_settles_on_its_slot(controller_name, path, offset):
    omega = 0.0 if path == "line" else CIRCLE_OMEGA
    errors = slot_errors(
        CartesianLaw(), controller(controller_name), omega, offset, (-0.1, 0.08, 0.6)
    )
    assert errors[0] > 0.1
    assert errors[int(SETTLE_S / DT) :].max() < BOUND_M


@pytest.mark.parametrize("controller_name", ["proportional", "fuzzy"])
@pytest.mark.parametrize("start", [(-0.4, 0.13, 2.7), (0.15, -0.1, 2.5)])
def test_cartesian_recovers_from_facing_away(controller_name, start):
    """Behind (or past) the slot and facing backwards, the follower turns round and settles."""
    errors = slot_errors(CartesianLaw(), controller(controller_name), 0.0, (-0.15, 0.0), start)
    assert errors[int(SETTLE_S / DT) :].max() < BOUND_M


def test_slot_reference_moves_with_the_leader():
    """The slot's path heading and speed are those of the point rigidly attached to the leader."""
    leader, offset, dt = np.array([0.3, -0.2, 0.7]), np.array([-0.15, 0.1]), 1e-6
    ref = slot_reference(leader, LEADER_V, CIRCLE_OMEGA, offset)
    moved = unicycle_step(leader, Twist(LEADER_V, CIRCLE_OMEGA), dt)
    after = slot_reference(moved, LEADER_V, CIRCLE_OMEGA, offset)
    velocity = np.array([after.x - ref.x, after.y - ref.y]) / dt
    assert np.hypot(*velocity) == pytest.approx(float(ref.speed), rel=1e-5)
    assert math.atan2(velocity[1], velocity[0]) == pytest.approx(float(ref.heading), abs=1e-5)
    assert slot_reference(leader, -LEADER_V, 0.0, offset).speed == pytest.approx(-LEADER_V)
