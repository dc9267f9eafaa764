"""The e-puck model drives true: straight lines, turn rates, encoders, sensor frames
(docs/architecture.md §4).

Run as a script to print the physics stepping cost for 5 and 100 robots:
``PYTHONPATH=. /tmp/venv/bin/python tests/sim/test_robot_drive.py``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
import pybullet as pb
import pytest

from lfbullet.core.robot_model import EPUCK
from lfbullet.core.types import wrap_angles
from lfbullet.sim import epuck, robot

PHYSICS_HZ = 240
R = EPUCK.wheel_radius_m
HALF_AXLE = 0.5 * EPUCK.axle_m


@dataclass(frozen=True)
class BareWorld:
    """A DIRECT client with gravity, 240 Hz physics and a box floor whose top is z = 0."""

    client: int
    floor: int

    @classmethod
    def create(cls) -> BareWorld:
        client = pb.connect(pb.DIRECT)
        pb.setGravity(0.0, 0.0, -9.81, physicsClientId=client)
        pb.setTimeStep(1.0 / PHYSICS_HZ, physicsClientId=client)
        half = [5.0, 5.0, 0.01]
        shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=client)
        floor = pb.createMultiBody(0.0, shape, basePosition=[0, 0, -0.01], physicsClientId=client)
        pb.changeDynamics(floor, -1, lateralFriction=1.0, physicsClientId=client)
        return cls(client, floor)

    def step(self, n: int) -> None:
        for _ in range(n):
            pb.stepSimulation(physicsClientId=self.client)


@pytest.fixture
def bare_world() -> Iterator[BareWorld]:
    world = BareWorld.create()
    yield world
    pb.disconnect(world.client)


def _wheels(v: float, omega: float) -> tuple[np.ndarray, np.ndarray]:
    return np.array([(v - HALF_AXLE * omega) / R]), np.array([(v + HALF_AXLE * omega) / R])


class Trace:
    """Steps the world and records the robot's base pose, tilt and lowest height each step."""

    def __init__(self, world: BareWorld, handle: robot.RobotHandle) -> None:
        self.world, self.handle = world, handle
        self.t: list[float] = []
        self.xy: list[tuple[float, float]] = []
        self.yaw: list[float] = []
        self.max_tilt = 0.0
        self.min_z = math.inf
        self.min_contact_distance = math.inf

    def run(self, seconds: float) -> None:
        client, body = self.world.client, self.handle.body_id
        for _ in range(round(seconds * PHYSICS_HZ)):
            self.world.step(1)
            pos, quat = pb.getBasePositionAndOrientation(body, physicsClientId=client)
            roll, pitch, yaw = pb.getEulerFromQuaternion(quat)
            self.t.append(len(self.t) / PHYSICS_HZ)
            self.xy.append((pos[0], pos[1]))
            self.yaw.append(yaw)
            self.max_tilt = max(self.max_tilt, abs(roll), abs(pitch))
            self.min_z = min(self.min_z, pos[2])
            contacts = pb.getContactPoints(body, self.world.floor, physicsClientId=client)
            self.min_contact_distance = min([self.min_contact_distance, *(c[8] for c in contacts)])

    def rates(self, after_s: float) -> tuple[float, float]:
        """Least-squares forward speed (m/s) and turn rate (rad/s) from ``after_s`` on."""
        t = np.asarray(self.t)
        keep = t >= after_s
        xy = np.asarray(self.xy)[keep]
        path = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(xy, axis=0).T))])
        yaw = np.unwrap(np.asarray(self.yaw)[keep])
        return np.polyfit(t[keep], path, 1)[0], np.polyfit(t[keep], yaw, 1)[0]


def test_urdf_agrees_with_firmware_geometry(bare_world: BareWorld) -> None:
    client = bare_world.client
    h = robot.spawn_robot(client, 0.0, 0.0, 0.0)
    body = h.body_id
    links = range(-1, pb.getNumJoints(body, physicsClientId=client))
    masses = [pb.getDynamicsInfo(body, link, physicsClientId=client)[0] for link in links]
    assert sum(masses) == pytest.approx(0.15)
    for link in (-1, h.left_wheel_joint, h.right_wheel_joint):
        assert min(pb.getDynamicsInfo(body, link, physicsClientId=client)[2]) > 0.0
    for joint, side in ((h.left_wheel_joint, 1.0), (h.right_wheel_joint, -1.0)):
        info = pb.getJointInfo(body, joint, physicsClientId=client)
        assert info[2] == pb.JOINT_REVOLUTE
        assert info[13] == pytest.approx((0.0, 1.0, 0.0))
        axle_centre = pb.getLinkState(body, joint, physicsClientId=client)[4]
        assert axle_centre == pytest.approx((0.0, side * HALF_AXLE, R), abs=1e-6)
        (shape,) = pb.getCollisionShapeData(body, joint, physicsClientId=client)
        assert shape[2] == pb.GEOM_SPHERE
        assert shape[3][0] == pytest.approx(R)
    shell = pb.getCollisionShapeData(body, -1, physicsClientId=client)
    cylinders = [s for s in shell if s[2] == pb.GEOM_CYLINDER]
    assert [s[3][1] for s in cylinders] == pytest.approx([epuck.BODY_RADIUS_M])


def test_straight_line(bare_world: BareWorld) -> None:
    yaw0 = 0.7
    h = robot.spawn_robot(bare_world.client, 0.3, -0.2, yaw0)
    trace = Trace(bare_world, h)
    robot.set_wheel_speeds(bare_world.client, [h], *_wheels(0.1, 0.0))
    trace.run(5.0)
    d = np.asarray(trace.xy[-1]) - (0.3, -0.2)
    heading = np.array([math.cos(yaw0), math.sin(yaw0)])
    assert d @ heading == pytest.approx(0.5, rel=0.03)
    assert abs(d @ (-heading[1], heading[0])) < 0.01
    assert trace.max_tilt < math.radians(2.0)
    assert trace.min_z > robot.BASE_COM_HEIGHT_M - 1e-3
    assert trace.min_contact_distance > -1e-3


@pytest.mark.parametrize(("v", "omega"), [(0.0, 1.0), (0.05, 0.5), (0.08, -1.2)])
def test_turn_rate_and_speed(bare_world: BareWorld, v: float, omega: float) -> None:
    h = robot.spawn_robot(bare_world.client, 0.0, 0.0, -2.0)
    trace = Trace(bare_world, h)
    robot.set_wheel_speeds(bare_world.client, [h], *_wheels(v, omega))
    trace.run(3.5)
    speed, turn = trace.rates(after_s=0.5)
    assert turn == pytest.approx(omega, rel=0.05)
    assert speed == pytest.approx(v, abs=0.05 * 0.1)
    assert trace.max_tilt < math.radians(2.0)
    assert trace.min_contact_distance > -1e-3


def test_speed_is_limited_by_the_motor(bare_world: BareWorld) -> None:
    h = robot.spawn_robot(bare_world.client, 0.0, 0.0, 0.0)
    trace = Trace(bare_world, h)
    robot.set_wheel_speeds(bare_world.client, [h], np.array([50.0]), np.array([50.0]))
    trace.run(1.5)
    speed, _ = trace.rates(after_s=0.5)
    assert speed == pytest.approx(EPUCK.max_speed_mps, rel=0.03)


def test_wheel_angles_after_one_revolution(bare_world: BareWorld) -> None:
    client = bare_world.client
    robots = [robot.spawn_robot(client, 0.0, 0.0, 0.0), robot.spawn_robot(client, 0.5, 0.0, 1.0)]
    start = robot.plan_states(client, robots)[:, 6:]
    speed = math.pi  # rad/s: one revolution in 2 s
    robot.set_wheel_speeds(client, robots, np.array([speed, -speed]), np.array([speed, -speed]))
    bare_world.step(2 * PHYSICS_HZ)
    robot.set_wheel_speeds(client, robots, np.zeros(2), np.zeros(2))
    bare_world.step(PHYSICS_HZ // 2)
    turned = robot.plan_states(client, robots)[:, 6:] - start
    assert turned.shape == (2, 2)
    assert turned[0] == pytest.approx([2 * math.pi] * 2, rel=0.01)
    assert turned[1] == pytest.approx([-2 * math.pi] * 2, rel=0.01)
    moved, _ = pb.getBasePositionAndOrientation(robots[0].body_id, physicsClientId=client)
    assert moved[0] == pytest.approx(2 * math.pi * R, rel=0.01)  # rolled without slipping


def test_place_robot_sets_it_down_at_rest(bare_world: BareWorld) -> None:
    client = bare_world.client
    h = robot.spawn_robot(client, 0.0, 0.0, 0.0, floor_id=bare_world.floor)
    robot.set_wheel_speeds(client, [h], *_wheels(0.1, 0.5))
    bare_world.step(PHYSICS_HZ)
    encoders = robot.plan_states(client, [h])[:, 6:]
    robot.place_robot(client, h, 0.5, 0.4, -2.0)
    assert robot.plan_states(client, [h])[:, 6:] == pytest.approx(encoders)
    robot.set_wheel_speeds(client, [h], np.zeros(1), np.zeros(1))
    trace = Trace(bare_world, h)
    trace.run(0.5)
    assert np.asarray(trace.xy) == pytest.approx(np.tile([0.5, 0.4], (len(trace.xy), 1)), abs=1e-3)
    assert trace.yaw[-1] == pytest.approx(-2.0, abs=1e-3)
    assert trace.min_z == pytest.approx(robot.BASE_COM_HEIGHT_M, abs=2e-4)
    assert trace.max_tilt < math.radians(0.5)


def test_sensor_frames_are_on_the_rim_at_the_epuck_angles() -> None:
    frames = robot.urdf_frames()
    ir = np.array([frames[f"ps{k}"].xyz for k in range(8)])
    ir_yaw = np.array([frames[f"ps{k}"].yaw for k in range(8)])
    assert np.hypot(ir[:, 0], ir[:, 1]) == pytest.approx(epuck.BODY_RADIUS_M, abs=1e-4)
    assert ir[:, 2] == pytest.approx(epuck.IR_HEIGHT_M, abs=1e-3)
    assert np.abs(wrap_angles(np.arctan2(ir[:, 1], ir[:, 0]) - epuck.IR_YAWS_RAD)).max() < 1e-3
    assert np.abs(wrap_angles(ir_yaw - np.array(epuck.IR_YAWS_RAD))).max() < 1e-3
    assert ir[0, 1] < 0.0 < ir[7, 1]  # ps0 front-right, ps7 front-left
    assert ir == pytest.approx(epuck.IR_POSITIONS_M, abs=1e-3)
    camera = frames["camera"]
    assert camera.xyz[:2] == pytest.approx((epuck.BODY_RADIUS_M, 0.0), abs=1e-4)
    assert camera.xyz[2] == pytest.approx(epuck.CAMERA_HEIGHT_M, abs=1e-3)
    assert camera.yaw == pytest.approx(0.0)


def _ir_rays(client: int, h: robot.RobotHandle, length: float) -> list[tuple]:
    """Rays from the IR frames of robot ``h``, placed from its base pose."""
    pos, quat = pb.getBasePositionAndOrientation(h.body_id, physicsClientId=client)
    yaw = pb.getEulerFromQuaternion(quat)[2]
    c, s = math.cos(yaw), math.sin(yaw)
    starts, ends = [], []
    for k in range(8):
        frame = robot.urdf_frames()[f"ps{k}"]
        fx, fy, fz = frame.xyz
        start = (pos[0] + c * fx - s * fy, pos[1] + s * fx + c * fy, fz)
        heading = yaw + frame.yaw
        starts.append(start)
        ends.append(
            (start[0] + length * math.cos(heading), start[1] + length * math.sin(heading), fz)
        )
    return pb.rayTestBatch(starts, ends, physicsClientId=client)


def test_ir_rays_see_others_but_not_their_own_robot(bare_world: BareWorld) -> None:
    client = bare_world.client
    me = robot.spawn_robot(client, 0.0, 0.0, 0.3, floor_id=bare_world.floor)
    assert all(hit[0] == -1 for hit in _ir_rays(client, me, 0.07))
    # a neighbour straight to my left, shells 3 cm apart: ps5 (left) sees it
    left = (-0.104 * math.sin(0.3), 0.104 * math.cos(0.3))
    other = robot.spawn_robot(client, *left, 0.3, floor_id=bare_world.floor)
    hits = _ir_rays(client, me, 0.07)
    assert hits[5][0] == other.body_id
    assert hits[5][2] * 0.07 == pytest.approx(0.03, abs=2e-3)
    assert hits[2][0] == -1


@pytest.mark.parametrize("floor_only", [True, False])
def test_wheels_touch_only_the_floor(bare_world: BareWorld, floor_only: bool) -> None:
    """Driving 3 mm from a wall: with ``floor_id`` only the shell could touch it, and does not."""
    client = bare_world.client
    half = [0.5, 0.01, 0.05]
    shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=client)
    wall = pb.createMultiBody(0.0, shape, basePosition=[0.3, 0.05, 0.05], physicsClientId=client)
    floor_id = bare_world.floor if floor_only else None
    h = robot.spawn_robot(client, 0.0, 0.0, 0.0, floor_id=floor_id)
    trace = Trace(bare_world, h)
    robot.set_wheel_speeds(client, [h], *_wheels(0.1, 0.0))
    trace.run(2.0)
    touched = pb.getContactPoints(h.body_id, wall, physicsClientId=client)
    if floor_only:
        assert not touched
        assert abs(trace.xy[-1][1]) < 1e-3
        assert trace.xy[-1][0] == pytest.approx(0.2, rel=0.03)
    else:  # the too-wide wheel spheres rub the wall and turn the robot
        assert abs(np.unwrap(trace.yaw)[-1]) > 0.05


def _stepping_cost(n: int, steps: int = 240) -> float:
    """Seconds per physics step with ``n`` robots on a grid, all driving arcs."""
    world = BareWorld.create()
    side = math.ceil(math.sqrt(n))
    robots = [
        robot.spawn_robot(
            world.client, 0.2 * (i % side), 0.2 * (i // side), 0.0, floor_id=world.floor
        )
        for i in range(n)
    ]
    robot.set_wheel_speeds(world.client, robots, np.full(n, 4.0), np.full(n, 3.0))
    world.step(24)
    start = time.perf_counter()
    world.step(steps)
    cost = (time.perf_counter() - start) / steps
    pb.disconnect(world.client)
    return cost


if __name__ == "__main__":
    for count in (5, 100):
        per_step = _stepping_cost(count)
        rtf = 1.0 / (per_step * PHYSICS_HZ)
        print(f"{count:4d} robots: {per_step * 1e3:.3f} ms/step ({rtf:.1f}x real time at 240 Hz)")


def test_the_wheel_ramps_at_the_acceleration_the_kinematic_engine_slews_at(
    bare_world: BareWorld,
) -> None:
    """From rest to full speed, the torque-limited wheel gains a steady step per 1/240 s physics
    step: its median rise, times 240, is the kinematic engine's MAX_WHEEL_ACCEL (150 rad/s^2,
    docs/kinematic.md) within 10 %, and it is at full speed within 50 ms."""
    h = robot.spawn_robot(bare_world.client, 0.0, 0.0, 0.0)
    full = np.array([epuck.MAX_WHEEL_SPEED])
    robot.set_wheel_speeds(bare_world.client, [h], full, full)
    speeds = [0.0]
    for _ in range(round(0.05 * PHYSICS_HZ)):
        bare_world.step(1)
        speeds.append(
            pb.getJointState(h.body_id, h.left_wheel_joint, physicsClientId=bare_world.client)[1]
        )
    rising = np.diff(speeds)[np.asarray(speeds[1:]) < 0.9 * epuck.MAX_WHEEL_SPEED]
    assert float(np.median(rising)) * PHYSICS_HZ == pytest.approx(epuck.MAX_WHEEL_ACCEL, rel=0.1)
    assert speeds[-1] == pytest.approx(epuck.MAX_WHEEL_SPEED, rel=0.02)
