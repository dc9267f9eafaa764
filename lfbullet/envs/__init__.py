"""Gymnasium and PettingZoo environments over a world (the ``rl`` extra: gymnasium, pettingzoo).

``gymnasium.make("lfbullet/World-v0", world=...)`` is a single-agent Gymnasium env (one robot
learned, the rest run their stacks); ``import lfbullet`` registers it when gymnasium is
installed (without importing this package until make). ``gymnasium.make("lfbullet:lfbullet/
World-v0", ...)`` imports lfbullet first, for programs that do not. ``parallel_env(world)`` is a
PettingZoo ParallelEnv (one agent per robot); ``vector_env(world, num_envs)`` a
``gymnasium.vector.VectorEnv`` of many copies of a one-robot world stepped in one batch.
docs/envs.md has the observation layout, the reward terms and a trained example.
"""

from __future__ import annotations

import os
from typing import Any

from lfbullet.envs.core import env_world, formation_reward, slot_distance, stop_condition
from lfbullet.envs.errors import (
    ActionShapeError,
    AgentNamesError,
    EnvClosedError,
    EnvNotResetError,
    NonFiniteActionError,
)
from lfbullet.envs.gym_env import WorldEnv
from lfbullet.envs.observation import ObservationLayout, ObservationOptions, layout_of
from lfbullet.envs.parallel import WorldParallelEnv
from lfbullet.envs.registration import ENV_ID, register_envs
from lfbullet.envs.vector import WorldVectorEnv
from lfbullet.world import WorldSpec

__all__ = [
    "ENV_ID",
    "ActionShapeError",
    "AgentNamesError",
    "EnvClosedError",
    "EnvNotResetError",
    "NonFiniteActionError",
    "ObservationLayout",
    "ObservationOptions",
    "WorldEnv",
    "WorldParallelEnv",
    "WorldVectorEnv",
    "env_world",
    "formation_reward",
    "layout_of",
    "parallel_env",
    "register_envs",
    "slot_distance",
    "stop_condition",
    "vector_env",
]


def parallel_env(world: WorldSpec | str | os.PathLike[str], **options: Any) -> WorldParallelEnv:
    """The PettingZoo ParallelEnv of ``world`` (a WorldSpec, a world file or a bundled world's
    name); ``options`` are :class:`WorldParallelEnv`'s."""
    return WorldParallelEnv(world, **options)


def vector_env(
    world: WorldSpec | str | os.PathLike[str], num_envs: int, **options: Any
) -> WorldVectorEnv:
    """``num_envs`` copies of a one-robot ``world`` stepped in one batch on the kinematic engine
    (a ``gymnasium.vector.VectorEnv`` with autoreset); ``options`` are
    :class:`WorldVectorEnv`'s."""
    return WorldVectorEnv(world, num_envs, **options)


register_envs()
