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
from lfbullet.envs.errors import AgentNamesError, EnvClosedError
from lfbullet.envs.frames import Frames
from lfbullet.envs.observation import ObservationOptions
from lfbullet.world import WorldSpec


class WorldParallelEnv(ParallelEnv):
    """Every controlled robot acts with (forward speed, turn rate) in [-1, 1] (shares of its
    limits) and observes its own normalised on-board data (docs/envs.md); robots not in
    ``agents`` run their world's stacks. An agent whose robot reached the goal or collided
    (as the world's ``rl`` block or the keywords say) leaves ``agents`` and its robot stands
    still; the episode ends for all at the world's mission end or duration. ``state()`` is the
    normalised ground truth of every robot. ``uniform_observations=True`` pads every agent's
    observation to the longest (one size across roles). ``reset(seed=...)`` reruns the world
    with that root seed, so an episode is as deterministic as ``run_world`` with that seed."""

    metadata = {
        "name": "lfbullet_world_v0",
        "render_modes": ["rgb_array", "human"],
        "render_fps": 20,
    }

    def __init__(
        self,
        world: WorldSpec | str | os.PathLike[str],
        agents: Sequence[str] | None = None,
        reward: RewardFn | None = None,
        termination: TerminationFn | None = None,
        render_mode: str | None = None,
        render_size: tuple[int, int] = (320, 240),
        pose_estimate: bool = True,
        range_bearing: bool = False,
        uniform_observations: bool = False,
        reward_weights: dict[str, float] | None = None,
        terminate_on_goal: bool | None = None,
        terminate_on_collision: bool | None = None,
        random_start_goal: bool | None = None,
    ) -> None:
        if render_mode not in (None, "rgb_array", "human"):
            raise ValueError(
                f"render_mode must be None, 'rgb_array' or 'human', got {render_mode!r}"
            )
        self.driver = Driver(
            world,
            agents,
            reward,
            termination,
            ObservationOptions(pose_estimate=pose_estimate, range_bearing=range_bearing),
            uniform=uniform_observations,
            reward_weights=reward_weights,
            terminate_on_goal=terminate_on_goal,
            terminate_on_collision=terminate_on_collision,
            random_start_goal=random_start_goal,
        )
        self.possible_agents = list(self.driver.controlled)
        self.agents: list[str] = []
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": self.driver.world.sim.control_hz}
        self.state_space = spaces.Box(-1.0, 1.0, (6 * len(self.driver.world.robots),), np.float32)
        self._frames = Frames(render_size)
        self._seed: int | None = None

    @functools.cache  # noqa: B019 (one env, a handful of agents: the spaces must be the same objects)
    def observation_space(self, agent: str) -> spaces.Box:
        layout = self.driver.layouts[agent]
        return spaces.Box(layout.low, layout.high, dtype=np.float32)

    @functools.cache  # noqa: B019
    def action_space(self, agent: str) -> spaces.Box:
        return spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]:
        if seed is None:  # the world's seed first, then the next one each episode
            seed = self.driver.world.seed if self._seed is None else self._seed + 1
        self._seed = seed
        observations = self.driver.reset(seed)
        self.agents = list(self.possible_agents)
        if self.driver.rl.random_start_goal:
            self._frames.new_episode()  # the goal marker moved
        if self.render_mode == "human":
            self.render()
        return observations, {a: {"seed": seed} for a in self.agents}

    def step(self, actions: dict[str, Any]) -> tuple[dict, dict, dict, dict, dict]:
        if self.driver.closed:
            raise EnvClosedError("the environment is closed; make a new one")
        live = set(self.agents)
        missing, unknown = live - set(actions), set(actions) - live
        if missing or unknown:
            parts = []
            if missing:
                parts.append(f"no action for live agent(s) {sorted(missing)}")
            if unknown:
                what = "not live (done or not in this env)"
                parts.append(f"actions for agent(s) {sorted(map(str, unknown))} that are {what}")
            raise AgentNamesError("; ".join(parts) + f"; live agents: {self.agents}")
        observations = self.driver.step(actions)
        agents = self.agents
        ends = {a: self.driver.ends(a) for a in agents}
        self.agents = [a for a in agents if not any(ends[a])]
        if self.render_mode == "human":
            self.render()
        return (
            {a: observations[a] for a in agents},
            {a: self.driver.outcomes[a].reward for a in agents},
            {a: ends[a][0] for a in agents},
            {a: ends[a][1] for a in agents},
            {a: self.driver.info(a) for a in agents},
        )

    def state(self) -> np.ndarray:
        return self.driver.state()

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
