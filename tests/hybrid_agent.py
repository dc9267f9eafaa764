"""A hybrid_formation agent built without a simulation, for unit tests of its parts."""

from __future__ import annotations

import numpy as np

from lfbullet.core.types import Pose2D


def hybrid_agent(name: str = "r3", slot: tuple[float, float] = (-0.2, 0.0)):  # noqa: ANN201
    from lfbullet.agents.base import AgentContext
    from lfbullet.agents.hybrid import HybridFormation
    from lfbullet.agents.hybrid_params import HybridParams

    context = AgentContext(
        name,
        "member",
        0.05,
        Pose2D(0.0, 0.0, 0.0),
        np.random.default_rng(0),
        goal=(2.0, 0.0),
        formation_offset=slot,
    )
    return HybridFormation(context, HybridParams())
