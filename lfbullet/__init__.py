"""lfbullet: leader-follower and swarm robotics in pybullet with on-board-style controllers.

The public API: :func:`load_world` (a world file -> a validated WorldSpec), :class:`Simulation`
(the steppable loop: ``observe()`` / ``act()`` / ``step()`` / ``run()``, a context manager) and
:func:`run` (one world, one seed -> the results document, written to ``out`` when given).
``import lfbullet`` registers the bundled stacks but does not load pybullet: ``Simulation`` and
``run`` are imported on first use. When gymnasium is installed, ``import lfbullet`` also
registers the ``lfbullet/World-v0`` environment (by name: ``lfbullet.envs`` is imported by
``gymnasium.make``), so ``gymnasium.make("lfbullet/World-v0", world="empty")`` works after it.
"""

from __future__ import annotations

from importlib.util import find_spec
from typing import Any

from lfbullet import agents  # registers the bundled stacks with lfbullet.core.registry
from lfbullet.version import __version__
from lfbullet.world import load_world

# The Gymnasium env's id and entry point (lfbullet/envs/registration.py has the same; a test
# checks): registered by name, so lfbullet.envs (and pybullet) load only on gymnasium.make.
GYM_ENV_ID, GYM_ENTRY_POINT = "lfbullet/World-v0", "lfbullet.envs.gym_env:WorldEnv"
if find_spec("gymnasium") is not None:  # the rl extra is installed
    import gymnasium

    if GYM_ENV_ID not in gymnasium.registry:
        gymnasium.register(id=GYM_ENV_ID, entry_point=GYM_ENTRY_POINT)

__all__ = ["Simulation", "__version__", "agents", "load_world", "run"]


def __getattr__(name: str) -> Any:
    """``Simulation`` and ``run`` load pybullet, so they are imported when first used."""
    if name == "Simulation":
        from lfbullet.simulation.loop import Simulation

        return Simulation
    if name == "run":
        from lfbullet.results.runner import run

        return run
    raise AttributeError(f"module 'lfbullet' has no attribute {name!r}")
