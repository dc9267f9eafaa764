"""Gymnasium and PettingZoo environments over a world (the ``rl`` extra: gymnasium, pettingzoo).

``lfbullet.envs.parallel_env(world, **options)`` is a PettingZoo ParallelEnv (one agent per
robot); ``gymnasium.make("lfbullet/World-v0", world=...)`` a single-agent Gymnasium env (one robot
learned, the rest run their stacks), registered when this package is imported (and through the
``gymnasium.envs`` entry point of an installed lfbullet).
"""

from __future__ import annotations

import os
from typing import Any

import gymnasium

from lfbullet.envs.core import formation_reward, slot_distance, stop_condition
from lfbullet.envs.gym_env import WorldEnv
from lfbullet.envs.parallel import WorldParallelEnv
from lfbullet.world import WorldSpec

ENV_ID = "lfbullet/World-v0"

__all__ = [
    "ENV_ID",
    "WorldEnv",
    "WorldParallelEnv",
    "slot_distance",
    "formation_reward",
    "parallel_env",
    "register_envs",
    "stop_condition",
]


def parallel_env(world: WorldSpec | str | os.PathLike[str], **options: Any) -> WorldParallelEnv:
    """The PettingZoo ParallelEnv of ``world`` (a WorldSpec or a world file); ``options`` are
    :class:`WorldParallelEnv`'s (agents, reward, termination, render_mode, render_size)."""
    return WorldParallelEnv(world, **options)


def register_envs() -> None:
    """Register ``lfbullet/World-v0`` with Gymnasium (idempotent)."""
    if ENV_ID not in gymnasium.registry:
        gymnasium.register(id=ENV_ID, entry_point="lfbullet.envs.gym_env:WorldEnv")


register_envs()
