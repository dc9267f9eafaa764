"""Every fault kind acts on every drive and engine a world may give it (issue 25, class 6): a
speed_limit on a torque-driven robot had no effect. Each run is compared with the same run
without the fault (same seed), so only the fault's effect is measured."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from lfbullet.agents.base import Agent
from lfbullet.core.registry import register_stack
from lfbullet.core.robot_model import EPUCK
from lfbullet.core.schema import spec_field
from lfbullet.core.types import AgentOutput, Observation, TorqueCommand, WheelCommand
from lfbullet.simulation.loop import Simulation
from tests.helpers import world


@dataclass(frozen=True)
class PushParams:
    torque_nm: float = spec_field(0.001, doc="torque on each wheel", unit="N m")


@register_stack("test_push", PushParams, doc="test only: constant wheel torques", drive="torque")
class Push(Agent):
    def tick(self, obs: Observation) -> AgentOutput:
        tau = self.params.torque_nm
        return AgentOutput(TorqueCommand(tau, tau), mode="push")


@dataclass(frozen=True)
class CruiseParams:
    speed: float = spec_field(5.0, doc="wheel speed", unit="rad/s")


@register_stack("test_cruise", CruiseParams, doc="test only: constant wheel speeds")
class Cruise(Agent):
    def tick(self, obs: Observation) -> AgentOutput:
        return AgentOutput(WheelCommand(self.params.speed, self.params.speed), mode="cruise")


START_S, DURATION_S = 0.5, 2.5
# (drive, engine) pairs a world may combine (torque drive is dynamic-only: checked at load).
COMBOS = [("velocity", "kinematic"), ("velocity", "dynamic"), ("torque", "dynamic")]


def _world(drive: str, engine: str, fault: str = ""):
    stack = "test_push" if drive == "torque" else "test_cruise"
    faults = f"faults: [{{{fault}, robot: r, start_s: {START_S}}}]\n" if fault else ""
    return world(
        f"name: fault_drive\nseed: 3\n"
        f"sim: {{duration_s: {DURATION_S}, stop: duration, engine: {engine}}}\n"
        "arena: {size: [3.0, 3.0]}\n"
        f"robots: [{{name: r, role: driver, pose: [-1.2, 0.0, 0.0], drive: {drive}}}]\n"
        f"agents: {{driver: {{stack: {stack}}}}}\n"
        "sensors: {driver: {gps: {rate_hz: 5.0}}}\n" + faults
    )


def _run(spec):
    with Simulation(spec) as sim:
        sim.run()
        traj = sim.recorder.trajectory()
    t = np.asarray(traj.t)
    return t, np.asarray(traj.pose)[:, 0, :]


def _after(t, pose):
    """Pose and speed from the fault's start (plus one tick of settling) on."""
    keep = t >= START_S + 0.1
    xy = pose[keep, :2]
    speed = np.hypot(*np.diff(xy, axis=0).T) / np.diff(t[keep])
    return pose[keep], speed


MOTOR_FAULTS = {
    "motor_failure": "kind: motor_failure",
    "wheel_stuck": "kind: wheel_failure, wheel: left, factor: 0.0",
    "wheel_weak": "kind: wheel_failure, wheel: left, factor: 0.3",
    "speed_limit": "kind: speed_limit, factor: 0.3",
}


@pytest.mark.parametrize(("drive", "engine"), COMBOS)
@pytest.mark.parametrize("fault", sorted(MOTOR_FAULTS))
def test_each_motor_fault_acts_on_each_drive_and_engine(drive, engine, fault):
    t0, clean = _run(_world(drive, engine))
    t1, faulty = _run(_world(drive, engine, MOTOR_FAULTS[fault]))
    clean_pose, clean_speed = _after(t0, clean)
    pose, speed = _after(t1, faulty)
    travelled = np.hypot(*(clean_pose[-1, :2] - clean_pose[0, :2]))
    assert travelled > 0.1  # the fault-free robot does drive
    moved = np.hypot(*(pose[-1, :2] - pose[0, :2]))
    yaw = np.unwrap(pose[:, 2])
    turned = yaw[-1] - yaw[0]  # positive: to the left
    if fault == "motor_failure" and drive == "torque":  # no torque: it rolls, never faster
        assert clean_speed[-5:].max() > clean_speed[:3].max() + 0.02  # the clean run speeds up
        assert speed[-5:].max() <= speed[:3].max() + 0.005
    elif fault == "motor_failure":
        assert moved < 0.25 * travelled, (moved, travelled)
        assert speed[-5:].max() < 0.01  # stopped
    elif fault.startswith("wheel_"):
        assert turned > 0.3, turned  # the weak or stuck left wheel turns it left
    else:
        cap = 0.3 * EPUCK.max_wheel_speed * EPUCK.wheel_radius_m
        assert clean_speed.max() > 1.3 * cap
        assert speed[-20:].max() < 1.15 * cap, (speed[-20:].max(), cap)  # the last second


@pytest.mark.parametrize(("drive", "engine"), COMBOS)
def test_the_other_faults_act_whatever_the_drive(drive, engine):
    spec = _world(drive, engine)
    faults = (
        "faults: [{kind: sensor_dropout, sensor: gps, robot: r, start_s: 0.5},"
        " {kind: radio_blackout, robot: r, start_s: 0.5},"
        " {kind: robot_removed, robot: r, start_s: 1.0}]\n"
    )
    spec = world(
        f"name: fault_drive\nseed: 3\nsim: {{duration_s: 2.0, stop: duration, engine: {engine}}}\n"
        "arena: {size: [3.0, 3.0]}\n"
        f"robots: [{{name: r, role: driver, pose: [-1.2, 0.0, 0.0], drive: {drive}}}]\n"
        f"agents: {{driver: {{stack: {spec.agents['driver'].stack}}}}}\n"
        "sensors: {driver: {gps: {rate_hz: 20.0}}}\n" + faults
    )
    with Simulation(spec) as sim:
        seen_gps, after = [], []
        while sim.t < 1.5 - 1e-9:
            (obs,) = sim.observe()
            if obs is not None:
                (seen_gps if sim.t < 0.5 else after).append(obs.gps)
                assert sim.faults.can_send(0) == (sim.t < 0.5 - 1e-9)
            sim.step()
        assert any(g is not None for g in seen_gps) and all(g is None for g in after)
        assert sim.observe() == [None] and sim.status["r"] == "removed"
