"""map_known: the leader's obstacle memory starts from the world's static layout, else empty."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from lfbullet.core.layout import ArenaSpec, ObstacleSpec
from lfbullet.core.rng import RngBank
from lfbullet.core.types import Pose2D
from lfbullet.planning.route import RoutePlanner
from lfbullet.planning.route_params import RouteParams
from lfbullet.simulation.agents_setup import build_agents
from lfbullet.world.load import load_world

WALL = ObstacleSpec(shape="box", center=(0.0, 0.0), size=(0.04, 0.8))
ARENA = ArenaSpec(size=(2.0, 1.2))


def planner(known) -> RoutePlanner:  # noqa: ANN001
    params = RouteParams(map_known=known is not None)
    return RoutePlanner(
        params, Pose2D(-0.8, 0.0, 0.0), (0.8, 0.0), 0.05, np.random.default_rng(1), known
    )


def test_known_wall_blocks_the_straight_line_and_raises_the_cost_to_goal():
    blind, known = planner(None), planner((ARENA, (WALL,)))
    x, y = np.array([0.0, -0.8]), np.array([0.0, 0.0])
    d_blind, d_known = blind.grid.distance_at(x, y), known.grid.distance_at(x, y)
    assert not blind.grid.occupied.any()
    assert math.isinf(d_known[0])  # the wall itself is blocked
    # From the start the way round the wall's end is longer than the straight line.
    assert d_known[1] > d_blind[1] + 0.2
    # The arena walls are known too: a cell just inside the wall at x = 1.0 is occupied.
    row, col = known.grid.cell_of(np.array([0.99, 0.0]))
    assert known.grid.occupied[row, col]


def test_simulation_hands_the_static_map_only_to_roles_that_ask():
    world = load_world("worlds/static_and_moving.yaml")
    spec = world.agents["leader"]
    asked = replace(
        world,
        agents={
            **world.agents,
            "leader": replace(spec, params=replace(spec.params, map_known=True)),
        },
    )
    static = sum(o.motion is None for o in world.obstacles)
    assert 0 < static < len(world.obstacles)  # the world has both kinds
    for w, expect in ((world, False), (asked, True)):
        for agent in build_agents(w, RngBank(0)):
            known = agent.context.known_map
            if agent.context.role == "leader" and expect:
                assert known is not None and len(known.obstacles) == static
                assert all(o.motion is None for o in known.obstacles)
                assert agent.planner.grid.occupied.any()
            else:
                assert known is None
