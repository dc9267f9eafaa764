"""What the Gymnasium and PettingZoo environments share: one Simulation driven tick by tick,
each controlled robot's on-board observation as a flat vector, its (v, ω) action, and the
pluggable reward and termination (a formation-keeping reward by default).

Observations hold on-board data only (what the robot's firmware reads: its ring and IR ranges,
wheel speeds from its encoders, accelerometer, last GPS fix and its age, the mission goal, and the
latest pose/twist each team mate broadcast with the message's age); rewards may use ground truth
(they are the experimenter's score, not the robot's knowledge). A program-driven robot keeps
its on-board estimator and broadcasts its pose and twist as the bundled leaders do.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from lfbullet.agents.messages import StateMessage, pose_of, twist_of
from lfbullet.control.wheels import twist_to_wheels
from lfbullet.core.robot_model import EPUCK
from lfbullet.core.se2 import slot_in_world
from lfbullet.core.types import AgentOutput, Observation, Twist
from lfbullet.estimation import Estimator
from lfbullet.simulation.loop import RunOptions, Simulation
from lfbullet.world import WorldSpec, as_world

# reward(sim, robot_name) -> float; termination(sim) -> (terminated, truncated)
RewardFn = Callable[[Simulation, str], float]
TerminationFn = Callable[[Simulation], tuple[bool, bool]]


def slot_distance(sim: Simulation, name: str) -> float | None:
    """How far (m, ground truth) follower ``name`` is from its slot, None if it has none: the
    slot is the world's ``formation.offsets[name]`` in the leader's frame."""
    world = sim.world
    offsets = world.formation.offsets if world.formation else {}
    leader = next((i for i, r in enumerate(world.robots) if r.role == "leader"), None)
    if name not in offsets or leader is None:
        return None
    truth, i = sim.truth, sim.names.index(name)
    leader_pose = (truth.xy[leader][0], truth.xy[leader][1], float(truth.yaw[leader]))
    x, y = slot_in_world(leader_pose, offsets[name])
    return float(np.hypot(truth.xy[i][0] - x, truth.xy[i][1] - y))


def formation_reward(sim: Simulation, name: str) -> float:
    """The default reward: minus the robot's distance to its slot (m) for a follower, minus the
    followers' mean distance for the leader (it is scored on keeping its team), else 0."""
    own = slot_distance(sim, name)
    if own is not None:
        return -own
    if sim.world.robot(name).role != "leader":
        return 0.0
    errors = [e for n in sim.names if (e := slot_distance(sim, n)) is not None]
    return -float(np.mean(errors)) if errors else 0.0


def stop_condition(sim: Simulation) -> tuple[bool, bool]:
    """The world's own stop condition: a mission end terminates, running out of time truncates."""
    reason = sim.stop_reason()
    return reason is not None and reason != "duration", reason == "duration"


@dataclass(frozen=True)
class ObservationLayout:
    """Where each on-board quantity sits in a robot's observation vector, and its bounds."""

    names: tuple[str, ...]
    low: np.ndarray
    high: np.ndarray


class Driver:
    """One world's Simulation, stepped with the programs' actions for the ``controlled`` robots
    (the others run the stacks their world names)."""

    def __init__(
        self,
        world: WorldSpec | str | os.PathLike[str],
        controlled: Sequence[str] | None,
        reward: RewardFn | None = None,
        termination: TerminationFn | None = None,
    ) -> None:
        self.world = as_world(world)
        names = [r.name for r in self.world.robots]
        self.controlled = list(names if controlled is None else controlled)
        for name in self.controlled:
            if name not in names:
                raise ValueError(f"no robot {name!r} in {self.world.source}")
            if self.world.robot(name).drive != "velocity":
                raise ValueError(f"robot {name!r} has drive: torque; the envs command (v, omega)")
        self.reward = reward or formation_reward
        self.termination = termination or stop_condition
        self.sim: Simulation | None = None
        self.layouts = {n: self._layout(n) for n in self.controlled}
        self.action_low = np.array([-EPUCK.max_speed_mps, -EPUCK.max_turn_rate], np.float32)
        self.action_high = -self.action_low
        self._estimators: dict[str, Estimator] = {}
        self._ticks: dict[str, tuple[int, int]] = {}
        self._gps: dict[str, tuple[float, float, float]] = {}
        self._heard: dict[str, dict[str, np.ndarray]] = {}

    def _layout(self, name: str) -> ObservationLayout:
        world, role = self.world, self.world.robot(name).role
        suite = world.sensors_for(role)
        half = 0.5 * np.asarray(world.arena.size) + 1.0
        far, span, wheel = float(max(half)), world.sim.duration_s + 1.0, 2.0 * EPUCK.max_wheel_speed
        parts: list[tuple[str, float, float]] = []
        if suite.ring is not None:
            rays = len(suite.ring.angles) if suite.ring.angles else suite.ring.rays
            parts += [(f"ring{k}", 0.0, suite.ring.range_m) for k in range(rays)]
        if suite.ir is not None:
            parts += [(f"ir{k}", 0.0, suite.ir.range_m) for k in range(8)]
        parts += [("wheel_left", -wheel, wheel), ("wheel_right", -wheel, wheel)]
        if suite.accelerometer is not None:
            parts += [("accel_forward", -50.0, 50.0), ("accel_lateral", -50.0, 50.0)]
        if suite.gps is not None:
            parts += [("gps_x", -far, far), ("gps_y", -far, far), ("gps_age", 0.0, span)]
        if world.goal is not None:
            parts += [("goal_x", -far, far), ("goal_y", -far, far)]
        for mate in (r.name for r in world.robots if r.name != name):
            parts += [
                (f"{mate}_x", -far, far),
                (f"{mate}_y", -far, far),
                (f"{mate}_yaw", -math.pi, math.pi),
                (f"{mate}_v", -1.0, 1.0),
                (f"{mate}_omega", -20.0, 20.0),
                (f"{mate}_age", 0.0, span),
            ]
        return ObservationLayout(
            names=tuple(p[0] for p in parts),
            low=np.array([p[1] for p in parts], np.float32),
            high=np.array([p[2] for p in parts], np.float32),
        )

    def reset(self, seed: int) -> dict[str, np.ndarray]:
        """A fresh run of the world with root seed ``seed``; the controlled robots' observations."""
        if self.sim is None:
            self.sim = Simulation(self.world, RunOptions())
        self.sim.reset(seed)
        agents = dict(zip(self.sim.names, self.sim.agents, strict=True))
        self._estimators = {n: agents[n].context.new_estimator() for n in self.controlled}
        self._ticks, self._gps = {}, {}
        self._heard = {n: {} for n in self.controlled}
        return self.observations()

    def observations(self) -> dict[str, np.ndarray]:
        assert self.sim is not None
        seen = {o.name: o for o in self.sim.observe() if o is not None}
        return {n: self._encode(n, seen.get(n)) for n in self.controlled}

    def _encode(self, name: str, obs: Observation | None) -> np.ndarray:
        layout = self.layouts[name]
        if obs is None:  # removed by a fault: nothing more to read
            return np.clip(np.zeros(len(layout.names), np.float32), layout.low, layout.high)
        values: list[float] = []
        if obs.ring is not None:
            values += list(obs.ring.ranges)
        if obs.ir is not None:
            values += list(obs.ir.ranges)
        ticks = (obs.encoders.left_ticks, obs.encoders.right_ticks)
        before = self._ticks.get(name, ticks)
        self._ticks[name] = ticks
        per_tick = 2.0 * math.pi / obs.encoders.ticks_per_rev / obs.dt
        values += [(ticks[0] - before[0]) * per_tick, (ticks[1] - before[1]) * per_tick]
        if "accel_forward" in layout.names:
            accel = obs.accel
            values += [accel.forward, accel.lateral] if accel is not None else [0.0, 0.0]
        if "gps_x" in layout.names:
            if obs.gps is not None:
                self._gps[name] = (obs.gps.x, obs.gps.y, obs.gps.t)
            x, y, t = self._gps.get(name, (0.0, 0.0, -math.inf))
            values += [x, y, obs.t - t]
        if obs.goal is not None:
            values += list(obs.goal)
        heard = self._heard[name]
        for message in obs.inbox:
            pose, twist = pose_of(message), twist_of(message) or Twist(0.0, 0.0)
            if pose is not None:
                heard[message.sender] = np.array(
                    [pose.x, pose.y, pose.yaw, twist.v, twist.omega, message.sent_t]
                )
        for mate in (r.name for r in self.world.robots if r.name != name):
            x, y, yaw, v, omega, sent = heard.get(mate, (0.0, 0.0, 0.0, 0.0, 0.0, -math.inf))
            values += [x, y, yaw, v, omega, obs.t - sent]
        vector = np.nan_to_num(np.asarray(values, np.float64), posinf=np.inf, neginf=-np.inf)
        return np.clip(vector, layout.low, layout.high).astype(np.float32)

    def step(self, actions: dict[str, Any]) -> tuple[dict[str, float], bool, bool]:
        """Apply the controlled robots' (v, ω) actions (clipped to the robot's limits), let the
        others' stacks think, step one control tick; rewards, terminated, truncated."""
        sim = self.sim
        assert sim is not None
        seen = {o.name: o for o in sim.observe() if o is not None}
        external = {}
        for name in self.controlled:
            v, omega = np.clip(
                np.asarray(actions[name], np.float64), self.action_low, self.action_high
            )
            external[name] = self._output(name, seen.get(name), Twist(float(v), float(omega)))
        sim.act(sim.decide(sim.observe(), external))
        terminated, truncated = self.termination(sim)
        return {n: float(self.reward(sim, n)) for n in self.controlled}, terminated, truncated

    def _output(self, name: str, obs: Observation | None, twist: Twist) -> AgentOutput:
        """The program's twist as the robot's firmware would send it: wheel speeds through the
        one Twist -> wheels mapping, and its own pose estimate (its estimator keeps running)
        broadcast to the team as the bundled leaders do, so followers can keep formation."""
        if obs is None:  # removed by a fault
            return AgentOutput(twist_to_wheels(Twist(0.0, 0.0)), mode="program")
        pose = self._estimators[name].update(obs)
        return AgentOutput(
            twist_to_wheels(twist),
            broadcast=StateMessage(pose, twist),
            mode="program",
            estimate=pose,
        )

    def close(self) -> None:
        if self.sim is not None:
            self.sim.close()
            self.sim = None
