"""Torque drive in the dynamic engine: Newton's law on free wheels, payload, τ̄d, command kinds.

Oracles: from rest, equal wheel torques τ accelerate the robot at 2τ / (r m_eff) with
m_eff = m + 2 I_w / r² (the wheels' spin inertia); a payload adds its mass to m; a constant
disturbance with no command drives the robot backwards at the same rate.
"""

from __future__ import annotations

import numpy as np
import pytest

from lfbullet.core.rng import RngBank
from lfbullet.core.robot_model import EPUCK
from lfbullet.core.types import TorqueCommand, WheelCommand
from lfbullet.sim.disturbance import TorqueDisturbance
from lfbullet.sim.dynamic import PhysicsEngine
from lfbullet.simulation.loop import Simulation
from tests.helpers import run_ticks, world

R = EPUCK.wheel_radius_m
MASS, WHEEL_SPIN_INERTIA = 0.15, 2.10e-6  # urdf/epuck.urdf: total mass, wheel iyy


def torque_world(extra: str = "", drive: str = "torque") -> str:
    return f"""
name: torque
arena: {{size: [3.0, 3.0]}}
robots:
  - {{name: a, role: solo, pose: [0, 0, 0], drive: {drive}{extra}}}
agents: {{solo: {{stack: path_follower_pd}}}}
goal: {{position: [1.0, 0.0]}}
"""


def engine_for(text: str, seed: int = 0) -> PhysicsEngine:
    spec = world(text)
    return PhysicsEngine(spec, rngs=RngBank(seed))


def drive(engine: PhysicsEngine, command, seconds: float) -> None:
    for _ in range(round(seconds * engine.world.sim.control_hz)):
        engine.apply_commands([command])
        engine.step_control_period()


def accel_from_rest(engine: PhysicsEngine, command, seconds: float = 0.5) -> float:
    """Mean forward acceleration (m/s²) over ``seconds`` of ``command``."""
    v0 = engine.truth().velocity[0, 0]
    drive(engine, command, seconds)
    return (engine.truth().velocity[0, 0] - v0) / seconds


def m_eff(mass: float) -> float:
    return mass + 2.0 * WHEEL_SPIN_INERTIA / R**2


def test_equal_torques_accelerate_by_newtons_law():
    engine = engine_for(torque_world())
    try:
        tau = 0.001
        assert accel_from_rest(engine, TorqueCommand(tau, tau)) == pytest.approx(
            2 * tau / (R * m_eff(MASS)), rel=0.03
        )
        assert abs(engine.truth().yaw_rate[0]) < 1e-3
    finally:
        engine.close()


def test_payload_mass_slows_the_same_torque_and_torques_are_clipped():
    payload = ", payload: {mass_kg: 0.075}"
    engine = engine_for(torque_world(payload))
    try:
        tau = 0.001
        assert accel_from_rest(engine, TorqueCommand(tau, tau)) == pytest.approx(
            2 * tau / (R * m_eff(MASS + 0.075)), rel=0.03
        )
    finally:
        engine.close()
    engine = engine_for(torque_world())
    try:  # ten times the motor bound is the bound
        big, bound = 10 * EPUCK.max_wheel_torque_nm, EPUCK.max_wheel_torque_nm
        assert accel_from_rest(engine, TorqueCommand(big, big), 0.1) == pytest.approx(
            2 * bound / (R * m_eff(MASS)), rel=0.1
        )
    finally:
        engine.close()


def test_constant_disturbance_pushes_an_idle_robot_back():
    extra = ", disturbance: [{kind: constant, left_nm: 0.0005, right_nm: 0.0005}]"
    engine = engine_for(torque_world(extra))
    try:
        assert accel_from_rest(engine, TorqueCommand(0.0, 0.0)) == pytest.approx(
            -2 * 0.0005 / (R * m_eff(MASS)), rel=0.03
        )
    finally:
        engine.close()


def test_a_velocity_motor_holds_its_speed_against_the_disturbance():
    extra = ", disturbance: [{kind: constant, left_nm: 0.001, right_nm: 0.001}]"
    text = torque_world(extra, drive="velocity").replace("path_follower_pd", "go_to_goal")
    engine = engine_for(text)
    try:
        drive(engine, WheelCommand(3.0, 3.0), 1.0)
        assert engine.truth().velocity[0, 0] == pytest.approx(3.0 * R, rel=0.03)
    finally:
        engine.close()


def test_noise_disturbance_is_seeded_and_bounded():
    extra = ", disturbance: [{kind: noise, left_nm: 0.001, right_nm: 0.002, hold_s: 0.05}]"

    def track(seed: int) -> np.ndarray:
        engine = engine_for(torque_world(extra), seed)
        try:
            drive(engine, TorqueCommand(0.0, 0.0), 1.0)
            return np.r_[engine.truth().xy[0], engine.truth().yaw[0]]
        finally:
            engine.close()

    first, again, other = track(4), track(4), track(5)
    assert np.array_equal(first, again)
    assert not np.allclose(first, other)
    (term,) = world(torque_world(extra)).robots[0].disturbance
    disturbance = TorqueDisturbance(term, np.random.default_rng(0))
    draws = np.array([disturbance.at(t) for t in np.arange(0.0, 5.0, 0.01)])
    assert (np.abs(draws) <= [0.001, 0.002]).all()
    assert (np.abs(draws).max(axis=0) > [0.0009, 0.0018]).all()  # the bound is reached
    assert len(np.unique(draws[:, 0])) == 100  # one draw per hold_s


def test_a_command_of_the_wrong_kind_is_refused():
    engine = engine_for(torque_world())
    try:
        with pytest.raises(TypeError, match="drive: torque.*WheelCommand"):
            engine.apply_commands([WheelCommand(1.0, 1.0)])
    finally:
        engine.close()
    spec = world(torque_world(drive="velocity").replace("path_follower_pd", "go_to_goal"))
    engine = PhysicsEngine(spec)
    try:
        with pytest.raises(TypeError, match="drive: velocity.*TorqueCommand"):
            engine.apply_commands([TorqueCommand(0.001, 0.001)])
    finally:
        engine.close()


def test_sinusoidal_disturbance_is_the_closed_form():
    extra = ", disturbance: [{kind: sinusoidal, left_nm: 0.001, right_nm: -0.002, frequency_hz: 2}]"
    (term,) = world(torque_world(extra)).robots[0].disturbance
    disturbance = TorqueDisturbance(term, np.random.default_rng(0))
    for t in (0.0, 0.1, 0.125, 0.3):
        assert disturbance.at(t) == pytest.approx(np.array([0.001, -0.002]) * np.sin(4 * np.pi * t))


def test_a_torque_robot_can_fail_by_motor_and_by_removal():
    """Faults meet torque drive: a motor failure zeroes the torques, a removed robot is skipped."""
    text = torque_world(", disturbance: [{kind: constant, left_nm: 0.0005, right_nm: 0.0005}]")
    text += """faults:
  - {kind: motor_failure, robot: a, start_s: 0.0, end_s: 1.0}
  - {kind: robot_removed, robot: a, start_s: 1.5}
sim: {duration_s: 2.0, stop: duration}
"""
    spec = world(text)
    sim = Simulation(spec)
    try:
        run_ticks(sim, 20)  # 1 s: motors dead, only τ̄d acts: the robot rolls backwards
        assert sim.engine.truth().velocity[0, 0] == pytest.approx(
            -2 * 0.0005 / (R * m_eff(MASS)), rel=0.05
        )
        run_ticks(sim, 20)  # the robot is taken out at 1.5 s; nothing breaks
        assert sim.engine.removed[0]
    finally:
        sim.close()
