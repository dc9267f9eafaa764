"""What the route-planner studies share: the planner variants, the cost modes, where the bundled
worlds are, and a world with one leader planner configured (Tutuko et al. 2019 reproduction)."""

from __future__ import annotations

import dataclasses
from typing import Any

from lfbullet.system.files import DATA_ROOT
from lfbullet.world.spec import WorldSpec

REPO = DATA_ROOT  # the checkout (or the installed package) holding worlds/
PLANNERS = ("opso", "gpso", "gpso_inertia", "dpso")
COSTS = ("geodesic", "paper", "global")
"""The three readings of the paper's planner: ours (geodesic), per-step (paper), whole route
(global, on the known static map)."""
GLOBAL_SENSED = "global_sensed"
"""``cost: global`` on the obstacle memory the ring has sensed (no known map)."""
PAPER_PARTICLES = 50  # "about 50 particles and 1000 maximum iterations" (Tutuko et al. 2019 §IV)
GLOBAL_ITERATIONS_PER_TICK = 25  # 1000 iterations of one planning event in 40 ticks (2 s)


def configured(
    world: WorldSpec, planner: str, cost: str = "geodesic", particles: int | None = None
) -> WorldSpec:
    """The world with the leader's planner variant, cost mode (and swarm size) set.

    ``cost`` is a cost mode or ``global_sensed``. ``global`` also hands the leader the world's
    static map (``map_known``) and both global modes run GLOBAL_ITERATIONS_PER_TICK iterations a
    tick; the swarm size is the world's unless ``particles`` is given.
    """
    agents = dict(world.agents)
    for role, spec in agents.items():
        if hasattr(spec.params, "planner"):
            changes: dict[str, Any] = {"planner": planner, "cost": cost}
            if cost in ("global", GLOBAL_SENSED):
                changes.update(
                    cost="global",
                    map_known=cost == "global",
                    iterations_per_tick=GLOBAL_ITERATIONS_PER_TICK,
                )
            if particles is not None:
                changes["particles"] = particles
            agents[role] = dataclasses.replace(
                spec, params=dataclasses.replace(spec.params, **changes)
            )
    return dataclasses.replace(world, agents=agents)


WORLDS = (
    "static_simple",
    "rectangular_room",
    "cluttered_1",
    "cluttered_2",
    "u_trap",
    "moving_1",
    "moving_2",
    "moving_3",
    "moving_4",
    "static_and_moving",
    "dense_clutter",
    "deep_u",
)


STATIC = (*WORLDS[:5], "dense_clutter", "deep_u")


SWEEP_SIZES = (10, 20, 30, 40, 50)


SWEEP_WORLDS = ("cluttered_2", "u_trap")
