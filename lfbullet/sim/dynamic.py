"""The ``dynamic`` engine: pybullet client, bodies, stepping, ray casts, contacts.

It implements :class:`lfbullet.sim.interface.Engine` (truth, rays, wheels, stepping, contacts);
the ``kinematic`` engine (:mod:`lfbullet.sim.kinematic`) is the other implementation.
"""

from __future__ import annotations

import numpy as np

from lfbullet.core.rng import RngBank
from lfbullet.core.types import DriveCommand, TorqueCommand
from lfbullet.sim import bodies, robot
from lfbullet.sim.disturbance import TorqueDisturbance
from lfbullet.sim.interface import (
    KIND_FLOOR,
    KIND_MOVING,
    KIND_OBSTACLE,
    KIND_ROBOT,
    KIND_WALL,
    ContactEvent,
    TruthState,
)
from lfbullet.sim.plan import PlanViewSensing
from lfbullet.sim.pybullet_quiet import pb
from lfbullet.world.spec import WorldSpec


class PhysicsEngine(PlanViewSensing):
    """Dynamic pybullet simulation of one world: wheels, contacts and friction."""

    def __init__(self, world: WorldSpec, gui: bool = False, rngs: RngBank | None = None) -> None:
        self.world = world
        self.client = pb.connect(pb.GUI if gui else pb.DIRECT)
        self.physics_dt = 1.0 / world.sim.physics_hz
        self.substeps = world.sim.physics_hz // world.sim.control_hz
        self.time_s = 0.0
        c = self.client
        pb.setGravity(0.0, 0.0, -9.81, physicsClientId=c)
        pb.setPhysicsEngineParameter(fixedTimeStep=self.physics_dt, physicsClientId=c)
        if gui:
            pb.configureDebugVisualizer(pb.COV_ENABLE_GUI, 0, physicsClientId=c)
        self.floor = bodies.build_floor(c, world)
        self.walls = bodies.build_walls(c, world)
        self.static_obstacles, self.moving = bodies.build_obstacles(c, world)
        self.robots = [
            robot.spawn_robot(c, r.pose.x, r.pose.y, r.pose.yaw, floor_id=self.floor)
            for r in world.robots
        ]
        self._kind_of: dict[int, tuple[str, int]] = {self.floor: (KIND_FLOOR, -1)}
        for wall in self.walls:
            self._kind_of[wall] = (KIND_WALL, -1)
        static_indices = [i for i, o in enumerate(world.obstacles) if o.motion is None]
        for body, index in zip(self.static_obstacles, static_indices, strict=True):
            self._kind_of[body] = (KIND_OBSTACLE, index)
        for m in self.moving:
            self._kind_of[m.body_id] = (KIND_MOVING, m.index)
        for i, handle in enumerate(self.robots):
            self._kind_of[handle.body_id] = (KIND_ROBOT, i)
        self._robot_ids = [h.body_id for h in self.robots]
        self._last_truth: TruthState | None = None
        self._setup_drives(world, rngs or RngBank(world.seed))
        self._init_sensing(world)
        self._touching: set[tuple[int, int]] = set()
        # Settle the robots onto the floor before the run's clock starts.
        for _ in range(max(1, int(0.1 / self.physics_dt))):
            pb.stepSimulation(physicsClientId=c)

    @property
    def n_robots(self) -> int:
        return len(self.robots)

    def truth(self) -> TruthState:
        """Read every robot's state once (positions, yaw, velocities, wheel angles).

        A removed robot keeps the pose it was removed at, at rest (see :meth:`remove_robot`).
        """
        last = self._last_truth
        if not self._removed.any():
            states = robot.plan_states(self.client, self.robots)
            xy, yaw, vel, rate, wheels = (
                states[:, 0:2].copy(),
                states[:, 2].copy(),
                states[:, 3:5].copy(),
                states[:, 5].copy(),
                states[:, 6:8].copy(),
            )
        else:
            assert last is not None
            present = np.flatnonzero(~self._removed)
            states = robot.plan_states(self.client, [self.robots[i] for i in present])
            xy, yaw, wheels = last.xy.copy(), last.yaw.copy(), last.wheel_angles.copy()
            vel, rate = np.zeros((self.n_robots, 2)), np.zeros(self.n_robots)
            xy[present], yaw[present], wheels[present] = (
                states[:, 0:2],
                states[:, 2],
                states[:, 6:8],
            )
            vel[present], rate[present] = states[:, 3:5], states[:, 5]
        self._last_truth = TruthState(xy, yaw, vel, rate, wheels)
        return self._last_truth

    def remove_robot(self, index: int) -> None:
        """Take robot ``index`` out of the world (a failed robot lifted off the floor).

        Its body is deleted, so nothing collides with it and no ray sees it; :meth:`truth`
        keeps reporting the pose it had, at rest, so logs and metrics stay aligned.
        """
        if self._removed[index]:
            return
        if self._last_truth is None:
            self.truth()
        pb.removeBody(self._robot_ids[index], physicsClientId=self.client)
        self._removed[index] = True
        self._touching = {pair for pair in self._touching if pair[0] != index}

    def _setup_drives(self, world: WorldSpec, rngs: RngBank) -> None:
        """Payloads, free wheels for the robots with ``drive: torque``, and disturbances."""
        for spec, handle in zip(world.robots, self.robots, strict=True):
            if spec.payload is not None:
                robot.add_payload(
                    self.client, handle, spec.payload.mass_kg, spec.payload.inertia_kgm2
                )
            if spec.drive == "torque":
                robot.release_motors(self.client, handle)
        self._torque = np.array([r.drive == "torque" for r in world.robots], dtype=bool)
        self._torques = np.zeros((len(self.robots), 2))  # commanded, clipped; torque robots only
        self._disturbances = [
            (i, TorqueDisturbance(term, rngs.get(f"disturbance/{r.name}/{j}")))
            for i, r in enumerate(world.robots)
            for j, term in enumerate(r.disturbance)
        ]

    def set_wheel_speeds(self, left: np.ndarray, right: np.ndarray) -> None:
        keep = ~self._removed
        robots = [h for h, k in zip(self.robots, keep, strict=True) if k]
        robot.set_wheel_speeds(self.client, robots, np.asarray(left)[keep], np.asarray(right)[keep])

    def apply_commands(self, commands: list[DriveCommand]) -> None:
        """Hand every robot its tick's command: speeds to velocity motors, torques to free wheels.

        A command of the wrong kind for the robot's drive is an error (the world loader already
        refuses a stack whose commands do not match the drive). Torques are clipped to the motor
        bound and held for the whole control period.
        """
        kinds = np.array([isinstance(c, TorqueCommand) for c in commands], dtype=bool)
        wrong = np.flatnonzero((kinds != self._torque) & ~self._removed)
        if wrong.size:
            i = int(wrong[0])
            spec = self.world.robots[i]
            raise TypeError(
                f"robot '{spec.name}' has drive: {spec.drive} but its stack sent a "
                f"{type(commands[i]).__name__}"
            )
        pairs = np.array([[c.left, c.right] for c in commands], dtype=float).reshape(-1, 2)
        velocity = ~self._torque & ~self._removed
        if velocity.any():
            robot.set_wheel_speeds(
                self.client,
                [h for h, v in zip(self.robots, velocity, strict=True) if v],
                pairs[velocity, 0],
                pairs[velocity, 1],
            )
        limit = robot.MOTOR_TORQUE_NM
        self._torques = np.where(self._torque[:, None], np.clip(pairs, -limit, limit), 0.0)

    def step_control_period(self) -> None:
        """Advance one control period: move obstacles and step physics ``substeps`` times.

        Each substep re-applies the torque-driven robots' wheel torques and the disturbances
        (pybullet clears both after every step).
        """
        c = self.client
        driven = np.flatnonzero(self._torque & ~self._removed)
        handles = [self.robots[i] for i in driven]
        for _ in range(self.substeps):
            if handles:
                robot.set_wheel_torques(c, handles, self._torques[driven])
            for i, disturbance in self._disturbances:
                if not self._removed[i]:
                    robot.resist_wheels(c, self.robots[i], disturbance.at(self.time_s))
            self.time_s += self.physics_dt
            if self.moving:
                bodies.move_obstacles(c, self.moving, self.time_s)
            pb.stepSimulation(physicsClientId=c)

    def new_contacts(self) -> list[ContactEvent]:
        """Contact episodes that began since the last call; each episode is reported once."""
        touching: set[tuple[int, int]] = set()
        c = self.client
        for i, body in enumerate(self._robot_ids):
            if self._removed[i]:
                continue
            for point in pb.getContactPoints(bodyA=body, physicsClientId=c):
                other = point[2]
                if other != self.floor:
                    touching.add((i, other))
        events = []
        for i, other in sorted(touching - self._touching):
            kind, index = self._kind_of.get(other, (KIND_OBSTACLE, -1))
            if kind == KIND_ROBOT and index < i and (index, self._robot_ids[i]) in touching:
                continue  # the same robot-robot episode, already reported from the other side
            events.append(ContactEvent(robot=i, kind=kind, other=index))
        self._touching = touching
        return events

    def moving_obstacle_positions(self) -> np.ndarray:
        """(M, 2) centres of the moving obstacles, in world-file order."""
        return np.array([m.path.position(self.time_s) for m in self.moving]).reshape(-1, 2)

    def close(self) -> None:
        if pb.isConnected(self.client):
            pb.disconnect(self.client)
