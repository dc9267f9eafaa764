"""A* yardstick on known maps: straight line in the open, detour round a wall, no path."""

from __future__ import annotations

import math

import pytest

from lfbullet.core.robot_model import EPUCK
from lfbullet.planning.astar import astar, free_map, path_length, shortest_path_length
from tests.helpers import world

BASE = """
name: a
arena: {{size: [1.0, 1.0], walls: true}}
goal: {{position: [0.3, 0.0], tolerance: 0.05}}
obstacles: [{obstacles}]
robots: [{{name: l, role: leader, pose: [-0.3, 0.0, 0.0]}}]
agents: {{leader: {{stack: go_to_goal}}}}
"""


def shortest(w):
    return shortest_path_length(w.arena, w.obstacles, (-0.3, 0.0), w.goal.position, 0.05)


def test_open_arena_gives_the_straight_line_minus_the_tolerance():
    assert shortest(world(BASE.format(obstacles=""))) == pytest.approx(0.55, abs=0.005)


def test_wall_detour_matches_the_geometric_shortest_path():
    w = world(BASE.format(obstacles="{shape: box, center: [0.0, 0.0], size: [0.02, 0.4]}"))
    path = astar(free_map(w.arena, w.obstacles), (-0.3, 0.0), (0.3, 0.0))
    assert path is not None
    # Round the inflated wall end: via (±(0.01 + r), 0.2 + r), straight segments between.
    r = EPUCK.body_radius_m
    corner = (0.01 + r, 0.2 + r)
    expected = 2 * math.hypot(0.3 - corner[0], corner[1]) + 2 * corner[0]
    assert path_length(path) == pytest.approx(expected, rel=0.02)
    fmap = free_map(w.arena, w.obstacles)
    assert all(fmap.segment_free(a, b) for a, b in zip(path[:-1], path[1:], strict=True))


def test_goal_walled_off_has_no_path():
    wall = "{shape: box, center: [0.1, 0.0], size: [0.02, 1.0]}"
    assert shortest(world(BASE.format(obstacles=wall))) is None
