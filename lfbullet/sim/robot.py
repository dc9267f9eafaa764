"""The e-puck model in pybullet: spawn it, drive its wheels, read its wheel angles
(docs/architecture.md §4).

The geometry lives in ``urdf/epuck.urdf`` and agrees with the firmware's
:data:`lfbullet.core.robot_model.EPUCK` (a test checks it). This module adds what a URDF cannot
say: friction per link (grippy wheels, frictionless casters and shell), no velocity damping, and
a velocity-controlled motor with bounded torque and the e-puck's speed limit — or, for a robot
with ``drive: torque``, free wheels driven by the torques its firmware commands, and a payload.

The URDF's sensor and camera frames are fixed, massless links. Loaded as links they double the
physics cost (and pybullet's own link merging drops the base's centre-of-mass offset), so the
physics loads a copy of the URDF without them (:func:`physics_urdf`) and the frames' poses are
read from the URDF instead (:func:`urdf_frames`); sensors place rays from the robot's pose and
those frames.
"""

from __future__ import annotations

import hashlib
import math
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

from lfbullet.core.robot_model import EPUCK
from lfbullet.sim.epuck import MAX_WHEEL_SPEED, WHEEL_RADIUS_M
from lfbullet.sim.pybullet_quiet import pb
from lfbullet.system.files import URDF_DIR

URDF_PATH: Path = URDF_DIR / "epuck.urdf"  # urdf/ of the checkout, or of the installed package

# pybullet's base position is the centre of mass, 8 mm below the axle (see the URDF header).
BASE_COM_HEIGHT_M = WHEEL_RADIUS_M - 0.008

# Peak motor torque per wheel (N m): 0 -> full speed in ~40 ms. While accelerating, the motors'
# reaction torque presses one caster down and unloads the wheels; the tyres slip (and the robot
# veers) above tau = mu m g / 2 / (1 / r + mu / caster_lever) ~ 0.009 N m, so this keeps a margin.
MOTOR_TORQUE_NM = EPUCK.max_wheel_torque_nm
WHEEL_FRICTION = 1.0  # combined with the floor's by product in Bullet
WHEEL_SPINNING_FRICTION = 0.0
WHEEL_ROLLING_FRICTION = 0.0
TORQUE_WHEEL_SPINNING_FRICTION = 0.0001  # tyre scrub of free wheels (see release_motors)


@dataclass(frozen=True)
class RobotHandle:
    """The pybullet ids of one spawned robot: its body and wheel joints."""

    body_id: int
    left_wheel_joint: int
    right_wheel_joint: int


@dataclass(frozen=True)
class Frame:
    """A fixed frame of the robot: position (m, z above the floor) and yaw in the robot frame."""

    xyz: tuple[float, float, float]
    yaw: float


@cache
def urdf_frames() -> dict[str, Frame]:
    """The fixed child frames of the base link in the URDF (ps0..ps7, camera), by link name."""
    frames = {}
    for joint in _frame_joints(ET.parse(URDF_PATH).getroot()):
        origin = _child(joint, "origin")
        xyz = [float(v) for v in origin.get("xyz", "0 0 0").split()]
        rpy = [float(v) for v in origin.get("rpy", "0 0 0").split()]
        # The base link's origin is at axle height; frames are reported above the floor.
        frames[_child(joint, "child").get("link", "")] = Frame(
            xyz=(xyz[0], xyz[1], xyz[2] + WHEEL_RADIUS_M), yaw=rpy[2]
        )
    return frames


def _child(element: ET.Element, tag: str) -> ET.Element:
    """``element``'s child ``tag``; the bundled URDF has every one this module reads."""
    found = element.find(tag)
    if found is None:
        raise ValueError(f"{URDF_PATH}: <{element.tag}> has no <{tag}>")
    return found


def _frame_joints(root: ET.Element) -> list[ET.Element]:
    return [
        j
        for j in root.iter("joint")
        if j.get("type") == "fixed" and _child(j, "parent").get("link") == "base_link"
    ]


@cache
def physics_urdf() -> Path:
    """A copy of the URDF without its fixed frame links, written once per URDF version."""
    text = URDF_PATH.read_bytes()
    root = ET.fromstring(text)
    for joint in _frame_joints(root):
        child = _child(joint, "child").get("link")
        root.remove(joint)
        root.remove(next(link for link in root.iter("link") if link.get("name") == child))
    digest = hashlib.sha256(text).hexdigest()[:12]
    path = Path(tempfile.gettempdir()) / f"lfbullet-epuck-{digest}.urdf"
    if not path.exists():
        staging = path.with_suffix(f".{digest}.tmp")
        ET.ElementTree(root).write(staging)
        staging.replace(path)
    return path


def spawn_robot(
    client_id: int, x: float, y: float, yaw: float, *, floor_id: int | None = None
) -> RobotHandle:
    """Load one e-puck standing on the floor (z = 0) at (x, y) facing ``yaw``, wheels braked.

    The wheel spheres are wider than the real tyres and stick out 10 mm past the shell at the
    sides; given ``floor_id`` they touch only that body (see :func:`wheels_touch_only`), so walls,
    obstacles and other robots meet the shell alone, and ray tests (default mask) miss the wheels.
    Without it the wheels collide with, and are seen by, everything.
    """
    body = pb.loadURDF(
        str(physics_urdf()),
        basePosition=[x, y, WHEEL_RADIUS_M],
        baseOrientation=pb.getQuaternionFromEuler([0.0, 0.0, yaw]),
        flags=pb.URDF_USE_INERTIA_FROM_FILE | pb.URDF_USE_IMPLICIT_CYLINDER,
        physicsClientId=client_id,
    )
    links = {
        pb.getJointInfo(body, j, physicsClientId=client_id)[12].decode(): j
        for j in range(pb.getNumJoints(body, physicsClientId=client_id))
    }
    handle = RobotHandle(
        body_id=body,
        left_wheel_joint=links["left_wheel"],
        right_wheel_joint=links["right_wheel"],
    )
    configure_dynamics(client_id, handle)
    if floor_id is not None:
        wheels_touch_only(client_id, handle, floor_id)
    zeros = np.zeros(1)
    set_wheel_speeds(client_id, [handle], zeros, zeros)
    return handle


def place_robot(client_id: int, handle: RobotHandle, x: float, y: float, yaw: float) -> None:
    """Teleport a robot upright and at rest to (x, y) facing ``yaw`` (resets, kinematic mode).

    Wheel angles are kept, so encoders count on; wheel motor targets are left as they were.
    """
    pb.resetBasePositionAndOrientation(
        handle.body_id,
        [x, y, BASE_COM_HEIGHT_M],
        pb.getQuaternionFromEuler([0.0, 0.0, yaw]),
        physicsClientId=client_id,
    )
    zero = [0.0, 0.0, 0.0]
    pb.resetBaseVelocity(handle.body_id, zero, zero, physicsClientId=client_id)
    for joint in (handle.left_wheel_joint, handle.right_wheel_joint):  # keep the encoder count
        angle = pb.getJointState(handle.body_id, joint, physicsClientId=client_id)[0]
        pb.resetJointState(handle.body_id, joint, angle, 0.0, physicsClientId=client_id)


def configure_dynamics(client_id: int, handle: RobotHandle) -> None:
    """Friction and damping that make the robot drive true.

    The base link carries the shell and both caster spheres; Bullet sets friction per link, so
    the base is frictionless as a whole (casters slide, the shell glances off walls). Only the
    wheel spheres grip. Bullet's default velocity damping on bodies is removed: the motors and
    the contacts alone decide how the robot moves.
    """
    body = handle.body_id
    pb.changeDynamics(
        body,
        -1,
        lateralFriction=0.0,
        spinningFriction=0.0,
        rollingFriction=0.0,
        linearDamping=0.0,
        angularDamping=0.0,
        physicsClientId=client_id,
    )
    for joint in (handle.left_wheel_joint, handle.right_wheel_joint):
        pb.changeDynamics(
            body,
            joint,
            lateralFriction=WHEEL_FRICTION,
            spinningFriction=WHEEL_SPINNING_FRICTION,
            rollingFriction=WHEEL_ROLLING_FRICTION,
            jointDamping=0.0,
            physicsClientId=client_id,
        )


def wheels_touch_only(client_id: int, handle: RobotHandle, floor_id: int) -> None:
    """Make the wheel links collide with the base of ``floor_id`` and with nothing else.

    Clearing a link's collision group and mask removes it from every pair; pybullet's per-pair
    filter then re-enables the one pair, and per-pair rules take precedence over the masks.
    """
    for joint in (handle.left_wheel_joint, handle.right_wheel_joint):
        pb.setCollisionFilterGroupMask(handle.body_id, joint, 0, 0, physicsClientId=client_id)
        pb.setCollisionFilterPair(
            handle.body_id, floor_id, joint, -1, enableCollision=1, physicsClientId=client_id
        )


def set_wheel_speeds(
    client_id: int, robots: Sequence[RobotHandle], left: np.ndarray, right: np.ndarray
) -> None:
    """Command wheel angular velocities (rad/s, positive drives forward) for all robots.

    Speeds are clipped to the motor limit; each motor reaches its target with at most
    :data:`MOTOR_TORQUE_NM`.
    """
    left = np.clip(np.asarray(left, dtype=float), -MAX_WHEEL_SPEED, MAX_WHEEL_SPEED)
    right = np.clip(np.asarray(right, dtype=float), -MAX_WHEEL_SPEED, MAX_WHEEL_SPEED)
    forces = [MOTOR_TORQUE_NM, MOTOR_TORQUE_NM]
    for robot, wl, wr in zip(robots, left.tolist(), right.tolist(), strict=True):
        pb.setJointMotorControlArray(
            robot.body_id,
            [robot.left_wheel_joint, robot.right_wheel_joint],
            pb.VELOCITY_CONTROL,
            targetVelocities=[wl, wr],
            forces=forces,
            physicsClientId=client_id,
        )


def release_motors(client_id: int, handle: RobotHandle) -> None:
    """Switch a robot to torque drive: its velocity motors off, so the wheels turn freely.

    pybullet's default joint motor is a velocity motor; with its force set to zero only the
    torques of :func:`set_wheel_torques` drive the wheels. Free sphere wheels touch the floor
    at points that pivot without resistance, and the body then creeps in yaw in every turn
    (about 2° over the Li & Chen path, invisible to the encoders); the stiff velocity motors
    hide this. A little spinning friction, the tyres' scrub, removes the creep.
    """
    pb.setJointMotorControlArray(
        handle.body_id,
        [handle.left_wheel_joint, handle.right_wheel_joint],
        pb.VELOCITY_CONTROL,
        targetVelocities=[0.0, 0.0],
        forces=[0.0, 0.0],
        physicsClientId=client_id,
    )
    for joint in (handle.left_wheel_joint, handle.right_wheel_joint):
        pb.changeDynamics(
            handle.body_id,
            joint,
            spinningFriction=TORQUE_WHEEL_SPINNING_FRICTION,
            physicsClientId=client_id,
        )


def set_wheel_torques(client_id: int, robots: Sequence[RobotHandle], torques: np.ndarray) -> None:
    """Apply (N, 2) [left, right] wheel torques (N m) for the next physics step only.

    pybullet clears joint torques after each step, so the engine calls this every substep.
    The torques are applied as given: bounding them is the caller's job.
    """
    for robot, (left, right) in zip(robots, np.asarray(torques, dtype=float).tolist(), strict=True):
        pb.setJointMotorControlArray(
            robot.body_id,
            [robot.left_wheel_joint, robot.right_wheel_joint],
            pb.TORQUE_CONTROL,
            forces=[left, right],
            physicsClientId=client_id,
        )


def resist_wheels(client_id: int, handle: RobotHandle, torques: np.ndarray) -> None:
    """Apply [left, right] torques (N m) against each wheel's forward rolling, next step only.

    An external torque about the axle on the wheel link alone: it decelerates the robot as a
    motor torque of the opposite sign would, whichever way the wheels are driven (a velocity
    motor fights it within its torque bound).
    """
    _, quat = pb.getBasePositionAndOrientation(handle.body_id, physicsClientId=client_id)
    axle = np.array(pb.getMatrixFromQuaternion(quat)).reshape(3, 3)[:, 1]  # the body's y axis
    for joint, torque in zip(
        (handle.left_wheel_joint, handle.right_wheel_joint), torques, strict=True
    ):
        pb.applyExternalTorque(
            handle.body_id,
            joint,
            (-float(torque) * axle).tolist(),
            pb.WORLD_FRAME,
            physicsClientId=client_id,
        )


def add_payload(client_id: int, handle: RobotHandle, mass_kg: float, inertia_kgm2: float) -> None:
    """Load the body with extra mass at its centre of mass and extra yaw inertia."""
    info = pb.getDynamicsInfo(handle.body_id, -1, physicsClientId=client_id)
    mass, inertia = info[0], info[2]
    pb.changeDynamics(
        handle.body_id,
        -1,
        mass=mass + mass_kg,
        localInertiaDiagonal=[inertia[0], inertia[1], inertia[2] + inertia_kgm2],
        physicsClientId=client_id,
    )


def plan_states(client_id: int, robots: Sequence[RobotHandle]) -> np.ndarray:
    """(N, 8) rows [x, y, yaw, vx, vy, yaw rate, left wheel angle, right wheel angle]: every
    robot's plan-view state, read in one pass (one array built, no per-element stores)."""
    rows = []
    for robot in robots:
        body = robot.body_id
        pos, quat = pb.getBasePositionAndOrientation(body, physicsClientId=client_id)
        lin, ang = pb.getBaseVelocity(body, physicsClientId=client_id)
        left, right = pb.getJointStates(
            body, [robot.left_wheel_joint, robot.right_wheel_joint], physicsClientId=client_id
        )
        x, y, z, w = quat
        yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
        rows.append((pos[0], pos[1], yaw, lin[0], lin[1], ang[2], left[0], right[0]))
    return np.array(rows, dtype=float).reshape(-1, 8)
