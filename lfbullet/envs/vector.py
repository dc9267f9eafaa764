"""``lfbullet.envs.vector_env(world, num_envs)``: a ``gymnasium.vector.VectorEnv`` of ``num_envs``
copies of a one-robot world, stepped in one batch.

The copies are tiles of one Simulation on the kinematic engine: each copy's arena (its walls as
boxes) and obstacles are laid side by side, far enough apart that no sensor reaches the next
tile, with one robot per tile. One control tick then senses, moves and collides every copy's
robot in the engine's and sensors' array passes over robots (``lfbullet/sim/kinematic.py``),
and each robot's observation is encoded in its tile's own frame, so a copy sees exactly what
the single env (``lfbullet/World-v0``) sees of the same world on the kinematic engine (the
layout and spaces are the same; a test checks it).

A copy whose episode ended is reset on the next step (Gymnasium's default ``NEXT_STEP``
autoreset): that step returns its reset observation with reward 0, terminated and truncated
False, and ignores its action. Its robot is put back on its start pose (with
``random_start_goal``, on a newly drawn start toward a newly drawn goal:
:mod:`lfbullet.envs.episodes`); its encoders, estimator and reward restart from there. The
copies' sensor noise (and draws) come from one root seed (``reset(seed=...)``); the same seed
gives the same rollouts.

Worlds with several robots, moving obstacles or faults are refused: their robots would hear
and meet the other copies' (use ``gymnasium.vector.SyncVectorEnv`` over ``lfbullet/World-v0``).
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode

from lfbullet.agents.batched import BatchEstimator, BatchObservation
from lfbullet.control.wheels import twist_to_wheels
from lfbullet.core.rng import RngBank
from lfbullet.core.robot_model import EPUCK
from lfbullet.core.types import AgentOutput, Observation, Pose2D, Twist
from lfbullet.envs.core import env_world, rl_spec
from lfbullet.envs.episodes import draw_start_goal
from lfbullet.envs.errors import EnvClosedError, EnvNotResetError, NonFiniteActionError
from lfbullet.envs.observation import (
    ACCEL_SCALE,
    AGE_HORIZON_S,
    ObservationOptions,
    layout_of,
)
from lfbullet.envs.rewards import MissionReward, contacts_by_robot
from lfbullet.sim.plan import wall_specs
from lfbullet.simulation.loop import Simulation
from lfbullet.simulation.outcome import RunOptions
from lfbullet.world import WorldSpec

MAX_COPIES = 4096


def tiled_world(world: WorldSpec, n: int) -> tuple[WorldSpec, np.ndarray]:
    """``world`` (one robot, static obstacles) laid out ``n`` times side by side in one
    kinematic world, and each tile's offset (n, 2) from the original frame."""
    if len(world.robots) != 1:
        raise ValueError(
            f"vector_env needs a one-robot world; {world.source} has {len(world.robots)} "
            "(use gymnasium.vector.SyncVectorEnv over lfbullet/World-v0)"
        )
    if world.robots[0].drive != "velocity":
        raise ValueError(
            f"robot {world.robots[0].name!r} has drive: torque; the envs command (v, omega)"
        )
    if any(o.motion is not None for o in world.obstacles) or world.faults:
        raise ValueError(f"vector_env needs static obstacles and no faults ({world.source})")
    suite = world.sensors_for(world.robots[0].role)
    reach = max(
        [0.3]
        + [s.range_m for s in (suite.ring, suite.ir) if s is not None]
        + ([suite.range_bearing.range_m] if suite.range_bearing is not None else [])
    )
    size = np.asarray(world.arena.size, float)
    pitch = size + 2.0 * (reach + world.arena.wall_thickness + 0.1)
    cols = math.ceil(math.sqrt(n))
    rows = math.ceil(n / cols)
    k = np.arange(n)
    offsets = np.column_stack(
        [(k % cols - 0.5 * (cols - 1)) * pitch[0], (k // cols - 0.5 * (rows - 1)) * pitch[1]]
    )
    shapes = list(wall_specs(world)) + list(world.obstacles)
    centres = [o.center for o in shapes]
    if any(c is None for c in centres):
        raise ValueError(f"vector_env needs every obstacle's centre ({world.source})")
    obstacles = tuple(
        dataclasses.replace(o, center=(c[0] + dx, c[1] + dy))
        for dx, dy in offsets
        for o, c in zip(shapes, centres, strict=True)
        if c is not None
    )
    robot = world.robots[0]
    robots = tuple(
        dataclasses.replace(
            robot,
            name=f"{robot.name}_{i}",
            pose=Pose2D(robot.pose.x + dx, robot.pose.y + dy, robot.pose.yaw),
        )
        for i, (dx, dy) in enumerate(offsets)
    )
    goal = world.goal
    if goal is not None:
        goal = dataclasses.replace(
            goal, position=(goal.position[0] + offsets[0, 0], goal.position[1] + offsets[0, 1])
        )
    hz = world.sim.control_hz
    tiled = dataclasses.replace(
        world,
        name=f"{world.name}_x{n}",
        arena=dataclasses.replace(
            world.arena, size=(float(cols * pitch[0]), float(rows * pitch[1])), walls=False
        ),
        robots=robots,
        obstacles=obstacles,
        goal=goal,
        formation=None,
        # One episode's length: the env truncates each copy at it and steps the Simulation
        # itself (never to its stop), and the load-time estimate sizes one episode of every
        # copy (MAX_DURATION_S here made 64 copies of rl_goal "need" 25.6 GB and refused them).
        sim=dataclasses.replace(world.sim, engine="kinematic", physics_hz=hz, stop="duration"),
    )
    return tiled, offsets


class WorldVectorEnv(gym.vector.VectorEnv):
    """``num_envs`` copies of a one-robot world in one kinematic Simulation (module docstring).
    Spaces, rewards and episode ends are those of ``lfbullet/World-v0`` for the same world."""

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        world: WorldSpec | str | os.PathLike[str],
        num_envs: int,
        pose_estimate: bool = True,
        range_bearing: bool = False,
        reward_weights: dict[str, float] | None = None,
        terminate_on_goal: bool | None = None,
        terminate_on_collision: bool | None = None,
        random_start_goal: bool | None = None,
    ) -> None:
        if not (isinstance(num_envs, int) and 1 <= num_envs <= MAX_COPIES):
            raise ValueError(
                f"num_envs must be an integer from 1 to {MAX_COPIES}, got {num_envs!r}"
            )
        self.world = env_world(world)
        self.tiled, self.offsets = tiled_world(self.world, num_envs)
        self.num_envs = num_envs
        self.robot = self.world.robots[0].name
        options = ObservationOptions(pose_estimate=pose_estimate, range_bearing=range_bearing)
        self.rl = rl_spec(
            self.world,
            {
                "reward_weights": reward_weights,
                "terminate_on_goal": terminate_on_goal,
                "terminate_on_collision": terminate_on_collision,
                "random_start_goal": random_start_goal,
            },
        )
        if self.rl.random_start_goal and self.world.goal is None:
            raise ValueError(f"random_start_goal needs a goal; {self.world.source} has none")
        self._drawn = dataclasses.replace(self.world, rl=self.rl)
        layout = layout_of(self.world, self.robot, options)
        self._options = options
        self._suite = self.world.sensors_for(self.world.robots[0].role)
        ring = self._suite.ring
        self._rays = 0 if ring is None else (len(ring.angles) if ring.angles else ring.rays)
        self._low, self._high = layout.low, layout.high
        self.single_observation_space = spaces.Box(layout.low, layout.high, dtype=np.float32)
        self.single_action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self.observation_space = spaces.Box(
            np.tile(layout.low, (num_envs, 1)),
            np.tile(layout.high, (num_envs, 1)),
            dtype=np.float32,
        )
        self.action_space = spaces.Box(-1.0, 1.0, shape=(num_envs, 2), dtype=np.float32)
        self._scorers = [
            MissionReward(self.world, self.robot, self.rl.reward) for _ in range(num_envs)
        ]
        self._limit = round(self.world.sim.duration_s * self.world.sim.control_hz)
        self.sim: Simulation | None = None
        self.closed = False
        start = self.world.robots[0].pose
        self._starts = np.tile([start.x, start.y, start.yaw], (num_envs, 1))
        goal = (0.0, 0.0) if self.world.goal is None else self.world.goal.position
        self._goals = np.tile(np.asarray(goal, float), (num_envs, 1))
        self._draws: np.random.Generator | None = None

    def _draw(self, rows: np.ndarray) -> None:
        """New start poses and goals (each copy's own frame) for copies ``rows``, in row order,
        when the world draws them (``rl.random_start_goal``)."""
        if not self.rl.random_start_goal:
            return
        assert self._draws is not None
        for k in rows:
            poses, goal = draw_start_goal(self._drawn, [self.robot], self._draws)
            pose = poses[self.robot]
            self._starts[k] = pose.x, pose.y, pose.yaw
            self._goals[k] = goal

    def _restart(self, rows: np.ndarray, observations: Sequence[Observation | None]) -> None:
        """Restart copies ``rows`` (their robots already on their start poses): estimator,
        encoder baseline, last scan, reward and tick count."""
        sim = self.sim
        assert sim is not None
        if not len(rows):
            return
        starts = [self._tile_pose(int(k)) for k in rows]
        self._estimator.reset_rows(list(rows), starts)
        for k in rows:
            obs = observations[k]
            assert obs is not None  # no faults in a vector env's world
            enc = obs.encoders
            self._baseline[k] = enc.left_ticks, enc.right_ticks
            self._scorers[k].reset(sim.truth.xy[k : k + 1] - self.offsets[k], tuple(self._goals[k]))
        self._prev_ticks[rows] = 0
        self._ring[rows] = 1.0
        self._gps_t[rows] = -np.inf
        self._ticks[rows] = 0

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        if self.closed:
            raise EnvClosedError("the environment is closed; make a new one")
        seed = self.world.seed if seed is None else seed
        n = self.num_envs
        # Copy 0's first draw is the single env's draw for the same seed.
        self._draws = RngBank(seed).get("rl/start_goal")
        self._draw(np.arange(n))
        tiled = dataclasses.replace(
            self.tiled,
            robots=tuple(
                dataclasses.replace(r, pose=self._tile_pose(k))
                for k, r in enumerate(self.tiled.robots)
            ),
        )
        if self.sim is None:
            self.sim = Simulation(tiled, RunOptions(record=False))
        self.sim.world = tiled
        self.sim.reset(seed)
        sim = self.sim
        self._estimator = BatchEstimator([a.context for a in sim.agents])
        self._baseline = np.zeros((n, 2), np.int64)
        self._prev_ticks = np.zeros((n, 2), np.int64)
        self._ring = np.ones((n, self._rays))
        self._gps = np.zeros((n, 2))
        self._gps_t = np.full(n, -np.inf)
        self._ticks = np.zeros(n, int)
        self._estimates = np.zeros((n, 3))
        self._reset_next = np.zeros(n, bool)
        self._restart(np.arange(n), sim.observe())
        return self._observe(), {}

    def _observe(self) -> np.ndarray:
        """Every copy's observation vector, the layout of :mod:`lfbullet.envs.observation`
        computed for all rows at once (a one-robot world has no mates to encode)."""
        sim = self.sim
        assert sim is not None
        observations = [o for o in sim.observe() if o is not None]  # no faults: all there
        n, suite, options = self.num_envs, self._suite, self._options
        batch = BatchObservation.of(observations, self._rays)
        ticks = batch.ticks - self._baseline  # each copy's ticks since its reset
        each = None
        if not BatchEstimator.batched(self._estimator.name):  # one estimator per copy
            each = tuple(
                dataclasses.replace(
                    o,
                    encoders=dataclasses.replace(
                        o.encoders, left_ticks=int(t[0]), right_ticks=int(t[1])
                    ),
                )
                for o, t in zip(observations, ticks, strict=True)
            )
        batch = dataclasses.replace(batch, ticks=ticks, observations=each)
        self._estimates = self._estimator.update(batch)
        hx, hy = 0.5 * np.asarray(self.world.arena.size)
        cols: list[np.ndarray] = []
        if suite.ring is not None:
            due = batch.ring_due
            self._ring[due] = batch.ring_ranges[due] / suite.ring.range_m
            cols.append(self._ring)
        if suite.ir is not None:
            cols.append(
                np.array([o.ir.ranges if o.ir else [suite.ir.range_m] * 8 for o in observations])
                / suite.ir.range_m
            )
        scale = 2.0 * math.pi / batch.ticks_per_rev[:, None] / batch.dt / EPUCK.max_wheel_speed
        cols.append((ticks - self._prev_ticks) * scale)
        self._prev_ticks = ticks
        if suite.accelerometer is not None:
            cols.append(
                np.array(
                    [
                        [o.accel.forward, o.accel.lateral] if o.accel else [0.0, 0.0]
                        for o in observations
                    ]
                )
                / ACCEL_SCALE
            )
        if suite.gps is not None:
            fix = ~np.isnan(batch.gps[:, 0])
            self._gps[fix] = batch.gps[fix] - self.offsets[fix]
            self._gps_t[fix] = batch.t
            valid = np.isfinite(self._gps_t)
            age = np.where(valid, (batch.t - self._gps_t) / AGE_HORIZON_S, 1.0)
            cols.append(np.column_stack([valid, self._gps / [hx, hy] * valid[:, None], age]))
        est = self._estimates - np.column_stack([self.offsets, np.zeros(n)])
        if options.pose_estimate:
            cols.append(
                np.column_stack(
                    [est[:, 0] / hx, est[:, 1] / hy, np.cos(est[:, 2]), np.sin(est[:, 2])]
                )
            )
        if self.world.goal is not None:
            gx, gy = self._goals[:, 0], self._goals[:, 1]
            cols.append(np.column_stack([gx / hx, gy / hy]))
            if options.pose_estimate:
                dx, dy = gx - est[:, 0], gy - est[:, 1]
                bearing = np.arctan2(dy, dx) - est[:, 2]
                diag = float(np.hypot(*self.world.arena.size))
                cols.append(
                    np.column_stack([np.hypot(dx, dy) / diag, np.cos(bearing), np.sin(bearing)])
                )
        vector = np.nan_to_num(np.column_stack(cols), nan=0.0, posinf=1.0, neginf=-1.0)
        return np.clip(vector, self._low, self._high).astype(np.float32)

    def step(
        self, actions: Any
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        if self.closed:
            raise EnvClosedError("the environment is closed; make a new one")
        sim = self.sim
        if sim is None:
            raise EnvNotResetError("call reset() before step()")
        actions = np.asarray(actions, dtype=np.float64)
        if actions.shape != (self.num_envs, 2):
            raise ValueError(f"actions must have shape ({self.num_envs}, 2), got {actions.shape}")
        if not np.isfinite(actions).all():
            rows = sorted({int(r) for r in np.argwhere(~np.isfinite(actions))[:, 0]})
            raise NonFiniteActionError(
                f"actions of copies {rows[:10]} are not finite (NaN or infinity); "
                "actions are in [-1, 1]"
            )
        restart = np.flatnonzero(self._reset_next)
        engine = sim.engine
        assert engine is not None
        self._draw(restart)
        for row in restart:
            engine.place_robot(int(row), self._tile_pose(int(row)))
        a = np.clip(actions, -1.0, 1.0)
        a[restart] = 0.0
        v, w = a[:, 0] * EPUCK.max_speed_mps, a[:, 1] * EPUCK.max_turn_rate
        observations = sim.observe()
        external = {
            name: AgentOutput(twist_to_wheels(Twist(float(v[k]), float(w[k]))), mode="program")
            for k, name in enumerate(sim.names)
        }
        sim.act(sim.decide(observations, external))
        log = sim.recorder.contact_log
        counts = contacts_by_robot(log, self.num_envs)
        log.clear()
        truth = sim.truth
        local = truth.xy - self.offsets
        rewards = np.zeros(self.num_envs)
        terminated = np.zeros(self.num_envs, bool)
        success = np.zeros(self.num_envs, bool)
        self._ticks += 1
        for k in range(self.num_envs):
            if self._reset_next[k]:
                continue
            outcome = self._scorers[k].tick(local[k : k + 1], truth.yaw[k : k + 1], int(counts[k]))
            rewards[k] = outcome.reward
            success[k] = outcome.at_goal
            terminated[k] = (outcome.at_goal and self.rl.terminate_on_goal) or (
                outcome.collided and self.rl.terminate_on_collision
            )
        truncated = (self._ticks >= self._limit) & ~terminated & ~self._reset_next
        self._restart(restart, sim.observe())
        obs = self._observe()
        self._reset_next = terminated | truncated
        return obs, rewards, terminated, truncated, {"is_success": success}

    def _tile_pose(self, k: int) -> Pose2D:
        """Copy ``k``'s start pose in the tiled world's frame."""
        x, y, yaw = self._starts[k]
        dx, dy = self.offsets[k]
        return Pose2D(float(x + dx), float(y + dy), float(yaw))

    def close_extras(self, **kwargs: Any) -> None:
        if self.sim is not None:
            self.sim.close()
            self.sim = None
        self.closed = True
