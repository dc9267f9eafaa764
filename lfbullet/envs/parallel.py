"""A PettingZoo ParallelEnv over a world: one agent per controlled robot (all by default)."""

from __future__ import annotations

import functools
import os
from collections.abc import Sequence
from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from lfbullet.envs.core import Driver, RewardFn, TerminationFn
from lfbullet.envs.frames import Frames
from lfbullet.world import WorldSpec


class WorldParallelEnv(ParallelEnv):
    """Every controlled robot acts with a (v, ω) Twist (m/s, rad/s; clipped to its limits) and
    observes its own on-board data (:mod:`lfbullet.envs.core`); robots not in ``agents`` run
    their world's stacks. ``reset(seed=...)`` reruns the world with that root seed, so an
    episode is as deterministic as ``run_world`` with the same seed."""

    metadata = {"name": "lfbullet_world_v0", "render_modes": ["rgb_array"], "render_fps": 20}

    def __init__(
        self,
        world: WorldSpec | str | os.PathLike[str],
        agents: Sequence[str] | None = None,
        reward: RewardFn | None = None,
        termination: TerminationFn | None = None,
        render_mode: str | None = None,
        render_size: tuple[int, int] = (320, 240),
    ) -> None:
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.driver = Driver(world, agents, reward, termination)
        self.possible_agents = list(self.driver.controlled)
        self.agents: list[str] = []
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": self.driver.world.sim.control_hz}
        self._frames = Frames(render_size)
        self._seed: int | None = None

    @functools.cache  # noqa: B019 (one env, a handful of agents: the spaces must be the same objects)
    def observation_space(self, agent: str) -> spaces.Box:
        layout = self.driver.layouts[agent]
        return spaces.Box(layout.low, layout.high, dtype=np.float32)

    @functools.cache  # noqa: B019
    def action_space(self, agent: str) -> spaces.Box:
        return spaces.Box(self.driver.action_low, self.driver.action_high, dtype=np.float32)

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]:
        if seed is None:  # the world's seed first, then the next one each episode
            seed = self.driver.world.seed if self._seed is None else self._seed + 1
        self._seed = seed
        observations = self.driver.reset(seed)
        self.agents = list(self.possible_agents)
        return observations, {a: {"seed": seed} for a in self.agents}

    def step(self, actions: dict[str, Any]) -> tuple[dict, dict, dict, dict, dict]:
        rewards, terminated, truncated = self.driver.step(actions)
        observations = self.driver.observations()
        sim = self.driver.sim
        assert sim is not None
        info = {"t": sim.t, "stop_reason": sim.stop_reason()}
        agents = self.agents
        if terminated or truncated:
            self.agents = []
        return (
            {a: observations[a] for a in agents},
            {a: rewards[a] for a in agents},
            {a: terminated for a in agents},
            {a: truncated for a in agents},
            {a: dict(info) for a in agents},
        )

    def render(self) -> np.ndarray | None:
        if self.render_mode is None or self.driver.sim is None:
            return None
        return self._frames.frame(self.driver.sim)

    def close(self) -> None:
        self._frames.close()
        self.driver.close()
