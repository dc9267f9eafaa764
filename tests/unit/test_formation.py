"""Leader–follower laws: kinematics of the l–ψ law, slot reference, and closed-loop convergence.

The closed loops integrate pure unicycle kinematics at dt = 0.05 s with the e-puck's wheel
saturation (twist_to_wheels + wheels_to_twist); the leader drives at 0.06 m/s.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from lfbullet.control.formation import (
    CartesianLaw,
    ProportionalController,
    SeparationBearingLaw,
    make_controller,
    make_law,
    slot_reference,
)
from lfbullet.control.fuzzy import FuzzyConfig
from lfbullet.control.wheels import twist_to_wheels, wheels_to_twist
from lfbullet.types import Pose2D, Twist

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


# For l–ψ the fuzzy ω output is the bearing rate: its universe should match v_max / l_d.
CONTROLLERS = {
    "proportional": {"cartesian": None, "l_psi": None},
    "fuzzy": {"cartesian": None, "l_psi": FuzzyConfig(omega_max=0.6)},
}


@pytest.mark.parametrize("path", ["line", "circle"])
@pytest.mark.parametrize("controller_name", ["proportional", "fuzzy"])
@pytest.mark.parametrize("law_name", ["cartesian", "l_psi"])
@pytest.mark.parametrize("offset", [(-0.15, 0.0), (-0.1, 0.1)])
def test_follower_settles_on_its_slot(law_name, controller_name, path, offset):
    controller = make_controller(controller_name, CONTROLLERS[controller_name][law_name])
    omega = 0.0 if path == "line" else CIRCLE_OMEGA
    errors = slot_errors(make_law(law_name), controller, omega, offset, (-0.1, 0.08, 0.6))
    assert errors[0] > 0.1
    assert errors[int(SETTLE_S / DT) :].max() < BOUND_M


@pytest.mark.parametrize("controller_name", ["proportional", "fuzzy"])
@pytest.mark.parametrize("start", [(-0.4, 0.13, 2.7), (0.15, -0.1, 2.5)])
def test_cartesian_recovers_from_facing_away(controller_name, start):
    """Behind (or past) the slot and facing backwards, the follower turns round and settles."""
    errors = slot_errors(CartesianLaw(), make_controller(controller_name), 0.0, (-0.15, 0.0), start)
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


@pytest.mark.parametrize("yaw_offset", [0.3, -2.0, "singular"])
def test_l_psi_law_achieves_the_requested_separation_and_bearing_rates(yaw_offset):
    """l̇ = a1 (l_d - l), ψ̇ = a2 (ψ_d - ψ) exactly, including where Desai's form has cos γ = 0."""
    d, gains = 0.05, ProportionalController(k_d=0.7, k_theta=1.3)
    law, leader = SeparationBearingLaw(offset_point_m=d), np.array([0.1, 0.2, 0.4])
    offset, leader_twist = np.array([-0.15, 0.05]), (LEADER_V, CIRCLE_OMEGA)
    point = np.array([-0.2, 0.1])  # the follower's offset point
    psi0 = math.atan2(point[1] - leader[1], point[0] - leader[0]) - leader[2]
    # "singular": the yaw that makes γ = θ_L + ψ - θ_F = π/2
    yaw = leader[2] + psi0 - math.pi / 2 if yaw_offset == "singular" else 0.4 + yaw_offset
    follower = np.array([*(point - d * np.array([math.cos(yaw), math.sin(yaw)])), yaw])

    def polar(f, lead):
        p = f[:2] + d * np.array([math.cos(f[2]), math.sin(f[2])]) - lead[:2]
        return math.hypot(*p), math.atan2(p[1], p[0]) - lead[2]

    sep, psi = polar(follower, leader)
    if yaw_offset == "singular":
        assert math.cos(leader[2] + psi - follower[2]) == pytest.approx(0.0, abs=1e-12)
    v, omega = law.rates(follower, leader, leader_twist, offset, gains)
    assert np.isfinite([v, omega]).all()
    ref = slot_reference(leader, *leader_twist, offset)
    along = float(ref.heading) - leader[2]
    target = offset + d * np.array([math.cos(along), math.sin(along)])
    l_d, psi_d = math.hypot(*target), math.atan2(target[1], target[0])
    dt = 1e-7
    sep2, psi2 = polar(
        unicycle_step(follower, Twist(float(v), float(omega)), dt),
        unicycle_step(leader, Twist(*leader_twist), dt),
    )
    assert (sep2 - sep) / dt == pytest.approx(0.7 * (l_d - sep), rel=1e-4, abs=1e-7)
    bearing_error = math.remainder(psi_d - psi, 2 * math.pi)
    assert (psi2 - psi) / dt == pytest.approx(1.3 * bearing_error, rel=1e-4, abs=1e-6)


def test_registry_and_parameter_checks():
    assert isinstance(make_law("cartesian", {"lookahead_m": 0.2}), CartesianLaw)
    with pytest.raises(ValueError, match="choose from"):
        make_law("virtual_structure")
    with pytest.raises(ValueError, match="choose from"):
        make_controller("pid")
    with pytest.raises(ValueError, match="offset_point_m"):
        make_law("l_psi", {"offset_point_m": 0.0})
    assert make_controller("proportional", {"k_d": 3.0}).k_d == 3.0
