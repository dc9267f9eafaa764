"""``lfbullet/World-v0``: a Gymnasium env in which a program drives one robot of a world (the
leader by default) while the other robots run their stacks."""

from __future__ import annotations

import os
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from lfbullet.envs.core import Driver, RewardFn, TerminationFn
from lfbullet.envs.frames import Frames
from lfbullet.world import WorldSpec, as_world


class WorldEnv(gym.Env):
    """Observation: the learned robot's on-board vector (:mod:`lfbullet.envs.core`); action:
    its (v, ω) Twist in m/s and rad/s; reward and termination pluggable (formation keeping and
    the world's stop condition by default). ``reset(seed=...)`` reruns the world with that root
    seed: the same seed gives the same episode, as run_world does; without a seed the first
    episode uses the world's seed and later ones the next seeds in turn."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}

    def __init__(
        self,
        world: WorldSpec | str | os.PathLike[str],
        robot: str | None = None,
        reward: RewardFn | None = None,
        termination: TerminationFn | None = None,
        render_mode: str | None = None,
        render_size: tuple[int, int] = (320, 240),
    ) -> None:
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        spec = as_world(world)
        if robot is None:
            robot = next((r.name for r in spec.robots if r.role == "leader"), spec.robots[0].name)
        self.robot = robot
        self.driver = Driver(spec, [robot], reward, termination)
        layout = self.driver.layouts[robot]
        self.observation_space = spaces.Box(layout.low, layout.high, dtype=np.float32)
        self.action_space = spaces.Box(
            self.driver.action_low, self.driver.action_high, dtype=np.float32
        )
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": spec.sim.control_hz}
        self._frames = Frames(render_size)
        self._seed: int | None = None

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        if seed is None:
            seed = self.driver.world.seed if self._seed is None else self._seed + 1
        self._seed = seed
        return self.driver.reset(seed)[self.robot], {"seed": seed}

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        rewards, terminated, truncated = self.driver.step({self.robot: action})
        sim = self.driver.sim
        assert sim is not None
        observation = self.driver.observations()[self.robot]
        info = {"t": sim.t, "stop_reason": sim.stop_reason()}
        return observation, rewards[self.robot], terminated, truncated, info

    def render(self) -> np.ndarray | None:
        if self.render_mode is None or self.driver.sim is None:
            return None
        return self._frames.frame(self.driver.sim)

    def close(self) -> None:
        self._frames.close()
        self.driver.close()
