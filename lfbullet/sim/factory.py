"""Builds the engine a world names (``sim: {engine: dynamic | kinematic}``), and nothing else.

The dynamic engine is imported only when a world asks for it, so a kinematic run never loads
pybullet.
"""

from __future__ import annotations

from lfbullet.core.rng import RngBank
from lfbullet.sim.interface import Engine
from lfbullet.world.spec import WorldSpec


def make_engine(world: WorldSpec, gui: bool = False, rngs: RngBank | None = None) -> Engine:
    """The engine ``world.sim.engine`` names, built for ``world`` (the GUI needs ``dynamic``).

    ``rngs`` seeds the dynamic engine's torque disturbances (the kinematic engine draws nothing).
    """
    if world.sim.engine == "kinematic":
        if gui:
            raise ValueError("the pybullet GUI needs sim.engine: dynamic (this world is kinematic)")
        from lfbullet.sim.kinematic import KinematicEngine

        return KinematicEngine(world)
    from lfbullet.sim.dynamic import PhysicsEngine

    return PhysicsEngine(world, gui=gui, rngs=rngs)
