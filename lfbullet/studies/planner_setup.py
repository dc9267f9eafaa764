"""What the route-planner studies share: the planner variants, the cost modes, where the bundled
worlds are, and a world with one leader planner configured (Tutuko et al. 2019 reproduction)."""

from __future__ import annotations

import dataclasses
from typing import Any

from lfbullet.system.files import DATA_ROOT
from lfbullet.world.spec import WorldSpec

REPO = DATA_ROOT  # the checkout (or the installed package) holding worlds/
PLANNERS = ("opso", "gpso", "gpso_inertia", "dpso")
COSTS = ("geodesic", "paper")


def configured(
    world: WorldSpec, planner: str, cost: str = "geodesic", particles: int | None = None
) -> WorldSpec:
    """The world with the leader's planner variant, cost mode (and swarm size) set."""
    agents = dict(world.agents)
    for role, spec in agents.items():
        if hasattr(spec.params, "planner"):
            changes: dict[str, Any] = {"planner": planner, "cost": cost}
            if particles is not None:
                changes["particles"] = particles
            agents[role] = dataclasses.replace(
                spec, params=dataclasses.replace(spec.params, **changes)
            )
    return dataclasses.replace(world, agents=agents)
