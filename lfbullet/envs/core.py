"""What the Gymnasium and PettingZoo environments share: one Simulation driven tick by tick,
each controlled robot's normalised on-board observation (:mod:`lfbullet.envs.observation`), its
normalised action, and the reward (:mod:`lfbullet.envs.rewards`) and episode ends.

Actions are two numbers in [-1, 1]: the forward speed and the turn rate as shares of the robot's
limits (``EPUCK.max_speed_mps`` = 0.129 m/s, ``EPUCK.max_turn_rate`` = 4.95 rad/s); values
outside are clipped, NaN or infinite ones refused (:class:`NonFiniteActionError`). The twist
goes through the one Twist → wheels mapping (``control/wheels.py``), which keeps the curvature
when a wheel would saturate. A program-driven robot keeps its on-board estimator and broadcasts
its pose estimate and twist as the bundled leaders do, so its followers can keep formation.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from lfbullet.agents.messages import StateMessage
from lfbullet.control.wheels import twist_to_wheels
from lfbullet.core.robot_model import EPUCK
from lfbullet.core.types import AgentOutput, Observation, Pose2D, Twist
from lfbullet.envs.episodes import episode_world
from lfbullet.envs.errors import (
    ActionShapeError,
    EnvClosedError,
    EnvNotResetError,
    NonFiniteActionError,
)
from lfbullet.envs.observation import ObservationEncoder, ObservationLayout, ObservationOptions
from lfbullet.envs.rewards import MissionReward, Outcome, contacts_by_robot, slot_distance_at
from lfbullet.estimation import Estimator
from lfbullet.simulation.loop import Simulation
from lfbullet.simulation.outcome import RunOptions
from lfbullet.system.files import bundled_worlds
from lfbullet.world import WorldSpec, load_world
from lfbullet.world.spec import RewardSpec, RlSpec

# reward(sim, robot_name) -> float; termination(sim) -> (terminated, truncated)
RewardFn = Callable[[Simulation, str], float]
TerminationFn = Callable[[Simulation], tuple[bool, bool]]

MISSION_ENDS = ("leader_at_goal", "all_at_goal", "any_at_goal")

__all__ = [
    "Driver",
    "ObservationLayout",
    "env_world",
    "formation_reward",
    "slot_distance",
    "stop_condition",
    "to_twist",
]


def env_world(world: WorldSpec | str | os.PathLike[str]) -> WorldSpec:
    """``world`` itself, the world file at that path, or the bundled world of that name
    (``"static_simple"`` -> worlds/static_simple.yaml) when no such file exists."""
    if isinstance(world, WorldSpec):
        return world
    text = os.fspath(world)
    if not os.path.exists(text):
        bundled = bundled_worlds()
        if text in bundled:
            return load_world(bundled[text])
    return load_world(text)


def slot_distance(sim: Simulation, name: str) -> float | None:
    """How far (m, ground truth) follower ``name`` is from its slot, None if it has none: the
    slot is the world's ``formation.offsets[name]`` in the leader's frame."""
    truth = sim.truth
    return slot_distance_at(sim.world, truth.xy, truth.yaw, name)


def formation_reward(sim: Simulation, name: str) -> float:
    """A formation-keeping reward (the default before the mission reward): minus the robot's
    distance to its slot (m) for a follower, minus the followers' mean distance for the leader,
    else 0. Pass it as ``reward=`` to score formation keeping alone."""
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


def to_twist(action: Any) -> Twist:
    """The Twist of a normalised action (forward speed, turn rate as shares of the limits)."""
    try:
        a = np.asarray(action, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise ActionShapeError(f"an action must be two numbers, got {action!r} ({exc})") from None
    if a.shape != (2,):
        raise ActionShapeError(f"an action must be two numbers, got shape {np.shape(action)}")
    if not np.isfinite(a).all():
        raise NonFiniteActionError(
            f"action {a.tolist()} is not finite (NaN or infinity); actions are in [-1, 1]"
        )
    v, w = np.clip(a, -1.0, 1.0)
    return Twist(float(v) * EPUCK.max_speed_mps, float(w) * EPUCK.max_turn_rate)


def rl_spec(world: WorldSpec, overrides: Mapping[str, Any]) -> RlSpec:
    """The world's ``rl`` block with make()'s keywords applied: ``reward_weights`` (a dict of
    :class:`RewardSpec` fields), ``terminate_on_goal``, ``terminate_on_collision``,
    ``random_start_goal``."""
    spec = world.rl
    weights = dict(overrides.get("reward_weights") or {})
    unknown = set(weights) - {f.name for f in dataclasses.fields(RewardSpec)}
    if unknown:
        known = ", ".join(f.name for f in dataclasses.fields(RewardSpec))
        raise ValueError(f"reward_weights: unknown term(s) {sorted(unknown)}; the terms: {known}")
    for key, value in weights.items():
        if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0.0):
            raise ValueError(f"reward_weights[{key!r}] must be a finite number >= 0, got {value!r}")
    reward = dataclasses.replace(spec.reward, **{k: float(v) for k, v in weights.items()})
    ends = {
        k: bool(overrides[k])
        for k in ("terminate_on_goal", "terminate_on_collision", "random_start_goal")
        if overrides.get(k) is not None
    }
    return dataclasses.replace(spec, reward=reward, **ends)


class Driver:
    """One world's Simulation, stepped with the programs' actions for the ``controlled`` robots
    (the others run the stacks their world names)."""

    def __init__(
        self,
        world: WorldSpec | str | os.PathLike[str],
        controlled: Sequence[str] | None,
        reward: RewardFn | None = None,
        termination: TerminationFn | None = None,
        options: ObservationOptions | None = None,
        uniform: bool = False,
        record: bool = True,
        **rl: Any,
    ) -> None:
        self.world = env_world(world)
        names = [r.name for r in self.world.robots]
        self.controlled = list(names if controlled is None else controlled)
        if not self.controlled:
            raise ValueError("no robot to control: name at least one")
        if len(set(self.controlled)) != len(self.controlled):
            raise ValueError(f"robots named twice in {self.controlled}")
        for name in self.controlled:
            if name not in names:
                raise ValueError(f"no robot {name!r} in {self.world.source} (robots: {names})")
            if self.world.robot(name).drive != "velocity":
                raise ValueError(f"robot {name!r} has drive: torque; the envs command (v, omega)")
        self.rl = rl_spec(self.world, rl)
        if self.rl.random_start_goal and self.world.goal is None:
            raise ValueError(f"random_start_goal needs a goal; {self.world.source} has none")
        self.custom_reward = reward
        self.termination = termination
        self.record = record
        options = options or ObservationOptions()
        if uniform:
            size = max(
                len(ObservationEncoder(self.world, n, options).layout) for n in self.controlled
            )
            options = dataclasses.replace(options, pad_to=size)
        self.encoders = {n: ObservationEncoder(self.world, n, options) for n in self.controlled}
        self.layouts = {n: e.layout for n, e in self.encoders.items()}
        self.sim: Simulation | None = None
        self.closed = False
        self._estimators: dict[str, Estimator] = {}
        self._estimates: dict[str, Pose2D] = {}
        self._rewards = {n: MissionReward(self.world, n, self.rl.reward) for n in self.controlled}
        self._contacts_seen = 0
        self.done: dict[str, bool] = {}
        self.outcomes: dict[str, Outcome] = {}

    def _live_sim(self) -> Simulation:
        if self.closed:
            raise EnvClosedError("the environment is closed; make a new one")
        if self.sim is None:
            raise EnvNotResetError("call reset() before step()")
        return self.sim

    def reset(self, seed: int) -> dict[str, np.ndarray]:
        """A fresh run of the world with root seed ``seed``; the controlled robots' observations."""
        if self.closed:
            raise EnvClosedError("the environment is closed; make a new one")
        episode = self.episode_world(seed)
        if self.sim is None:
            self.sim = Simulation(episode, RunOptions(record=self.record))
        self.sim.world = episode
        self.sim.reset(seed)
        for encoder in self.encoders.values():
            encoder.world = episode  # its goal entries
        agents = dict(zip(self.sim.names, self.sim.agents, strict=True))
        self._estimators = {n: agents[n].context.new_estimator() for n in self.controlled}
        for encoder in self.encoders.values():
            encoder.reset()
        goal = episode.goal.position if episode.goal is not None else None
        for r in self._rewards.values():
            r.reset(self.sim.truth.xy, goal)
        self._contacts_seen = len(self.sim.recorder.contact_log)
        self.done = {n: False for n in self.controlled}
        self.outcomes = {}
        return self._observe()

    def episode_world(self, seed: int) -> WorldSpec:
        """The world an episode with root seed ``seed`` runs: the world itself, or with
        ``rl.random_start_goal`` the controlled robots' starts and the goal drawn from the seed
        (:mod:`lfbullet.envs.episodes`)."""
        if not self.rl.random_start_goal:
            return self.world
        return episode_world(dataclasses.replace(self.world, rl=self.rl), self.controlled, seed)

    def _observe(self) -> dict[str, np.ndarray]:
        """This tick's observations: each estimator folds in this tick's readings once."""
        sim = self.sim
        assert sim is not None
        seen = {o.name: o for o in sim.observe() if o is not None}
        out = {}
        for name in self.controlled:
            obs = seen.get(name)
            if obs is not None:
                self._estimates[name] = self._estimators[name].update(obs)
            out[name] = self.encoders[name].encode(obs, self._estimates.get(name))
        return out

    def step(self, actions: Mapping[str, Any]) -> dict[str, np.ndarray]:
        """Apply the controlled robots' normalised actions (robots whose episode ended, or
        not in ``actions``, stand still), let the others' stacks think, step one control tick;
        the next observations. :attr:`outcomes` and :attr:`done` then hold each robot's tick."""
        sim = self._live_sim()
        twists = {n: to_twist(a) for n, a in actions.items()}
        seen = {o.name: o for o in sim.observe() if o is not None}
        external = {
            n: self._output(seen.get(n), twists.get(n, Twist(0.0, 0.0)), self._estimates.get(n))
            for n in self.controlled
        }
        sim.act(sim.decide(sim.observe(), external))
        log = sim.recorder.contact_log
        counts = contacts_by_robot(log[self._contacts_seen :], len(sim.names))
        self._contacts_seen = len(log)
        truth = sim.truth
        for name, scorer in self._rewards.items():
            outcome = scorer.tick(truth.xy, truth.yaw, int(counts[scorer.index]))
            if self.custom_reward is not None:
                outcome.reward = float(self.custom_reward(sim, name))
            self.outcomes[name] = outcome
        return self._observe()

    def ends(self, name: str) -> tuple[bool, bool]:
        """(terminated, truncated) of robot ``name`` after the last step."""
        sim = self.sim
        assert sim is not None
        reason = sim.stop_reason()
        outcome = self.outcomes[name]
        terminated = reason is not None and reason != "duration"
        terminated |= outcome.at_goal and self.rl.terminate_on_goal
        terminated |= outcome.collided and self.rl.terminate_on_collision
        truncated = reason == "duration"
        if self.termination is not None:
            t, tr = self.termination(sim)
            terminated, truncated = terminated or t, truncated or tr
        return bool(terminated), bool(truncated and not terminated)

    def info(self, name: str) -> dict[str, Any]:
        """What happened to robot ``name`` in the last step (``is_success``: it reached the
        goal, or for a follower its team's mission ended at the goal)."""
        sim = self.sim
        assert sim is not None
        reason = sim.stop_reason()
        outcome = self.outcomes[name]
        success = outcome.at_goal or reason in MISSION_ENDS
        return {
            "t": sim.t,
            "stop_reason": reason,
            "is_success": bool(success),
            "collided": outcome.collided,
            "reward_terms": dict(outcome.terms),
        }

    def state(self) -> np.ndarray:
        """Ground truth of every robot, normalised: x / half width, y / half depth, cos and sin
        of the heading, speed / max speed, turn rate / max turn rate (world order)."""
        sim = self._live_sim()
        truth = sim.truth
        half = 0.5 * np.asarray(self.world.arena.size)
        speed = np.einsum(
            "ij,ij->i", truth.velocity, np.column_stack([np.cos(truth.yaw), np.sin(truth.yaw)])
        )
        state = np.column_stack(
            [
                truth.xy / half,
                np.cos(truth.yaw),
                np.sin(truth.yaw),
                speed / EPUCK.max_speed_mps,
                truth.yaw_rate / EPUCK.max_turn_rate,
            ]
        )
        state = np.nan_to_num(state, nan=0.0, posinf=1.0, neginf=-1.0)
        return np.clip(state, -1.0, 1.0).astype(np.float32).reshape(-1)

    def _output(self, obs: Observation | None, twist: Twist, pose: Pose2D | None) -> AgentOutput:
        """The program's twist as the robot's firmware would send it: wheel speeds through the
        one Twist -> wheels mapping, and its own pose estimate broadcast to the team as the
        bundled leaders do, so followers can keep formation."""
        if obs is None or pose is None:  # removed by a fault
            return AgentOutput(twist_to_wheels(Twist(0.0, 0.0)), mode="program")
        return AgentOutput(
            twist_to_wheels(twist),
            broadcast=StateMessage(pose, twist),
            mode="program",
            estimate=pose,
        )

    def close(self) -> None:
        if self.sim is not None:
            self.sim.recorder.close()  # its spool files (a run's caller may still read them)
            self.sim.close()
            self.sim = None
        self.closed = True
