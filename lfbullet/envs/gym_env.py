"""``lfbullet/World-v0``: a Gymnasium env in which a program drives one robot of a world (the
leader by default) while the other robots run their stacks."""

from __future__ import annotations

import os
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from lfbullet.envs.core import Driver, RewardFn, TerminationFn, env_world
from lfbullet.envs.errors import EnvClosedError
from lfbullet.envs.frames import Frames
from lfbullet.envs.observation import ObservationOptions
from lfbullet.world import WorldSpec


class WorldEnv(gym.Env):
    """Observation: the learned robot's normalised on-board vector (docs/envs.md); action:
    (forward speed, turn rate) in [-1, 1], shares of the robot's limits; reward: progress to
    the goal, time, collision and formation terms weighted by the world's ``rl.reward`` block
    or ``reward_weights`` (docs/envs.md), or a ``reward(sim, name)`` of the caller's; episodes
    end at the goal or a collision (``terminate_on_goal``, ``terminate_on_collision``), at the
    world's own mission end, or are truncated at its ``duration_s``. ``info["is_success"]``
    says whether the robot reached the goal.

    ``world`` is a WorldSpec, a world file or a bundled world's name (``"static_simple"``).
    ``reset(seed=...)`` reruns the world with that root seed: the same seed gives the same
    episode, as run_world does; without a seed the first episode uses the world's seed and
    later ones the next seeds in turn."""

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 20}

    def __init__(
        self,
        world: WorldSpec | str | os.PathLike[str],
        robot: str | None = None,
        reward: RewardFn | None = None,
        termination: TerminationFn | None = None,
        render_mode: str | None = None,
        render_size: tuple[int, int] = (320, 240),
        pose_estimate: bool = True,
        range_bearing: bool = False,
        reward_weights: dict[str, float] | None = None,
        terminate_on_goal: bool | None = None,
        terminate_on_collision: bool | None = None,
        random_start_goal: bool | None = None,
    ) -> None:
        if render_mode not in (None, "rgb_array", "human"):
            raise ValueError(
                f"render_mode must be None, 'rgb_array' or 'human', got {render_mode!r}"
            )
        spec = env_world(world)
        if robot is None:
            robot = next((r.name for r in spec.robots if r.role == "leader"), spec.robots[0].name)
        self.driver = Driver(
            spec,
            [robot],
            reward,
            termination,
            ObservationOptions(pose_estimate=pose_estimate, range_bearing=range_bearing),
            reward_weights=reward_weights,
            terminate_on_goal=terminate_on_goal,
            terminate_on_collision=terminate_on_collision,
            random_start_goal=random_start_goal,
        )
        self.robot = robot
        layout = self.driver.layouts[robot]
        self.observation_space = spaces.Box(layout.low, layout.high, dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": self.driver.world.sim.control_hz}
        self._frames = Frames(render_size)
        self._seed: int | None = None

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        if seed is None:
            seed = self.driver.world.seed if self._seed is None else self._seed + 1
        self._seed = seed
        observation = self.driver.reset(seed)[self.robot]
        if self.driver.rl.random_start_goal:
            self._frames.new_episode()  # the goal marker moved
        if self.render_mode == "human":
            self.render()
        return observation, {"seed": seed}

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        observation = self.driver.step({self.robot: action})[self.robot]
        terminated, truncated = self.driver.ends(self.robot)
        reward = self.driver.outcomes[self.robot].reward
        if self.render_mode == "human":
            self.render()
        return observation, reward, terminated, truncated, self.driver.info(self.robot)

    def render(self) -> np.ndarray | None:
        if self.driver.closed:
            raise EnvClosedError("the environment is closed; make a new one")
        if self.render_mode is None or self.driver.sim is None:
            return None
        if self.render_mode == "human":  # a window where there is a screen, else nothing
            self._frames.show(self.driver.sim)
            return None
        return self._frames.frame(self.driver.sim)

    def close(self) -> None:
        self._frames.close()
        self.driver.close()
