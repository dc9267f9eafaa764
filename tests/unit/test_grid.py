"""Obstacle memory (no pybullet): unseen-cell cost and the frontier it makes the geodesic prefer."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lfbullet.core.types import Pose2D, RangeScan
from lfbullet.planning.grid import GridParams, SensedGrid
from lfbullet.planning.route import RoutePlanner
from lfbullet.planning.route_params import RouteParams

RAYS = np.linspace(-math.pi, math.pi, 24, endpoint=False)
RANGE_M, ORIGIN_M = 0.3, 0.038


def open_scan() -> RangeScan:
    """A 24-ray ring that hits nothing: it only clears (sees) the disc around the robot."""
    return RangeScan(RAYS, np.full(24, RANGE_M), np.zeros(24, bool), RANGE_M, ORIGIN_M)


def wall_scan(pose: Pose2D, wall_x: float, half_length: float) -> RangeScan:
    """The ring at ``pose`` (yaw 0) seeing the segment x = wall_x, |y| < half_length (no noise)."""
    c, s = np.cos(RAYS), np.sin(RAYS)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (wall_x - pose.x - ORIGIN_M * c) / c
    y = pose.y + (ORIGIN_M + t) * s
    hits = (t > 0) & (t < RANGE_M) & (np.abs(y) < half_length)
    return RangeScan(RAYS, np.where(hits, t, RANGE_M), hits, RANGE_M, ORIGIN_M)


@pytest.mark.parametrize("unknown_cost", [1.0, 3.0])
def test_an_unseen_cell_costs_unknown_cost_times_a_seen_free_one(unknown_cost):
    grid = SensedGrid(GridParams(size_m=1.0, unknown_cost=unknown_cost), (0.0, 0.0), (0.4, 0.0))
    assert not grid.integrate(Pose2D(0.0, 0.0, 0.0), open_scan())  # nothing occupied
    seen, unseen = np.array([0.1]), np.array([-0.45])  # inside / outside the 0.34 m disc
    assert grid.lookup(grid.seen, seen, np.zeros(1))[0]
    assert not grid.lookup(grid.seen, unseen, np.zeros(1))[0]
    assert grid.lookup(grid.cost, seen, np.zeros(1))[0] == pytest.approx(1.0)
    assert grid.lookup(grid.cost, unseen, np.zeros(1))[0] == pytest.approx(unknown_cost)


def test_cost_to_goal_over_unseen_space_is_unknown_cost_times_the_distance():
    """Before any scan every cell is unseen: D along a grid row is c_u · distance (exact for axis
    moves; the goal's own cell costs 1, so its first half cell costs 1 and not c_u); a scan that
    sees the robot's surroundings then lowers D there, never raises it."""
    c_u = 2.5
    grid = SensedGrid(GridParams(size_m=1.6, unknown_cost=c_u), (0.0, 0.0), (0.6, 0.0))
    gx = grid.origin[0] + (grid.goal_cell[1] - 0.5) * grid.cell  # the goal cell's centre
    x = gx - 0.04 * np.arange(1, 20)
    d = grid.distance_at(x, np.full(x.shape, grid.origin[1] + (grid.goal_cell[0] - 0.5) * 0.04))
    assert d == pytest.approx(c_u * (gx - x) - (c_u - 1.0) * 0.02, rel=1e-5)
    before = d.copy()
    grid.integrate(Pose2D(float(x[-1]), 0.0, 0.0), open_scan())
    grid.relax(400)
    after = grid.distance_at(x, np.full(x.shape, grid.origin[1] + (grid.goal_cell[0] - 0.5) * 0.04))
    assert np.all(after <= before + 1e-6)
    assert after[-1] < before[-1] - (c_u - 1.0) * 0.25  # ≥ 0.25 m of the way is seen now


def _wall_ahead_seen_above(unknown_cost: float, seed: int) -> tuple[RoutePlanner, float, float]:
    """A wall across the way, the ground above it seen (an earlier scan from above), below not:
    the planner's waypoint after 20 ticks and D just past the wall's upper / lower end."""
    # 49 cells of 4 cm: y = 0 is a cell centre, so the scene is mirror-symmetric on the grid.
    params = RouteParams(grid=GridParams(size_m=1.96, unknown_cost=unknown_cost))
    pose = Pose2D(-0.4, 0.0, 0.0)
    p = RoutePlanner(params, pose, (0.5, 0.0), 0.05, np.random.default_rng(seed))
    p.grid.integrate(Pose2D(-0.25, 0.35, 0.0), open_scan())
    for _ in range(20):
        step = p.step(pose, wall_scan(pose, -0.2, 0.2))
    ends = p.grid.distance_at(np.array([-0.2, -0.2]), np.array([0.32, -0.32]))
    return p, step.waypoint[1], float(ends[0] - ends[1])


def test_the_waypoint_heads_for_the_frontier_with_less_unseen_ground_to_the_goal():
    """Goal-directed frontier choice (Yamauchi 1997 with a cost on the unseen remainder): round
    a wall symmetric about the way, the side already seen is cheaper by about (c_u − 1) × its
    seen length, and the swarm's waypoint turns that way; with c_u = 1 the two ends are equal."""
    _, _, gap = _wall_ahead_seen_above(1.0, 0)
    assert gap == pytest.approx(0.0, abs=1e-4)
    for seed in (0, 1):
        _, waypoint_y, gap = _wall_ahead_seen_above(3.0, seed)
        assert gap < -0.2
        assert waypoint_y > 0.03
