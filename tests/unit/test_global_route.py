"""cost: global — whole routes of via-points over the map, planned in events (no pybullet)."""

from __future__ import annotations

import math
import tracemalloc
import warnings

import numpy as np
import pytest

from lfbullet.core.layout import ArenaSpec, ObstacleSpec
from lfbullet.core.types import Pose2D, RangeScan
from lfbullet.planning.astar import free_map, shortest_path_length
from lfbullet.planning.global_route import GlobalRouteParams, RouteCost, along, project
from lfbullet.planning.grid import GridParams, SensedGrid
from lfbullet.planning.route import RoutePlanner
from lfbullet.planning.route_params import RouteParams

ARENA = ArenaSpec(size=(2.4, 2.0))
U_TRAP = (  # worlds/u_trap.yaml's pocket, opening towards the start
    ObstacleSpec(shape="box", center=(0.3, 0.0), size=(0.04, 0.7)),
    ObstacleSpec(shape="box", center=(0.0, 0.33), size=(0.6, 0.04)),
    ObstacleSpec(shape="box", center=(0.0, -0.33), size=(0.6, 0.04)),
)
START, GOAL = (-0.9, 0.0), (0.9, 0.0)


def known_planner(variant: str, seed: int, obstacles=U_TRAP, **kw) -> RoutePlanner:  # noqa: ANN001
    kw = {"particles": 50, "iterations_per_tick": 50, **kw}
    params = RouteParams(planner=variant, cost="global", map_known=True, **kw)
    return RoutePlanner(
        params, Pose2D(*START, 0.0), GOAL, 0.05, np.random.default_rng(seed), (ARENA, obstacles)
    )


def plan(p: RoutePlanner, pose: Pose2D | None = None) -> int:
    """Tick a robot standing at ``pose`` (the start) until the planning event ends; returns the
    ticks."""
    pose = pose or Pose2D(*START, 0.0)
    for tick in range(1, 200):
        p.step(pose, None)
        if not p._planning:
            return tick
    raise AssertionError("the planning event never ended")


def oracle_cost(grid: SensedGrid, vertices: list[tuple[float, float]], s: int, block: float):
    """The module's J, written as a plain loop over segments and samples."""
    total = 0.0
    for a, b in zip(vertices[:-1], vertices[1:], strict=True):
        length = math.dist(a, b)
        acc = 0.0
        for j in range(s):
            f = (j + 0.5) / s
            x, y = a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])
            col = min(max(math.floor((x - grid.origin[0]) / grid.cell) + 1, 0), grid.n + 1)
            row = min(max(math.floor((y - grid.origin[1]) / grid.cell) + 1, 0), grid.n + 1)
            acc += min(float(grid.cost[row, col]), block)
        total += length * acc / s
    return total


def test_route_cost_matches_a_plain_loop_and_is_the_length_in_the_open():
    grid = SensedGrid(GridParams(), (0.0, 0.0), GOAL)
    grid.preload(ARENA, U_TRAP)
    params = GlobalRouteParams(via_points=2, samples=16)
    rc = RouteCost(params, grid, 40)
    rng = np.random.default_rng(3)
    x = rng.uniform(-1.1, 1.1, (40, 4))
    got = rc(x, np.array(START), np.array(GOAL))
    for row, value in zip(x, got, strict=True):
        route = [START, tuple(row[:2]), tuple(row[2:]), GOAL]
        assert value == pytest.approx(oracle_cost(grid, route, 16, 100.0), rel=1e-4)
    # Far from every obstacle the cost per metre is 1: J is the route's length.
    open_route = np.array([[-0.9, -0.8], [0.9, -0.8]])
    length = math.dist(START, (-0.9, -0.8)) + 1.8 + math.dist((0.9, -0.8), GOAL)
    assert rc(open_route.reshape(1, 4), np.array(START), np.array(GOAL))[0] == pytest.approx(
        length, rel=0.02
    )
    # Straight through the pocket's back wall: the blocked band costs c_block per metre.
    straight = rc.route_cost(np.array([START, GOAL]))
    assert straight > 1.8 + 100.0 * 0.1


@pytest.mark.parametrize("variant", ["opso", "gpso", "gpso_inertia", "dpso"])
def test_one_planning_event_finds_a_free_route_round_the_u_near_the_shortest(variant):
    """The route of one event (known map, 50 particles, up to 1000 iterations): blocked nowhere
    on A*'s 1 cm free map and within 1.25 x A*'s shortest path (the independent yardstick)."""
    fmap = free_map(ARENA, U_TRAP)
    shortest = shortest_path_length(ARENA, U_TRAP, START, GOAL, 0.0)
    assert shortest is not None
    for seed in range(3):
        p = known_planner(variant, seed)
        ticks = plan(p)
        route = [tuple(v) for v in p._route]
        length = sum(math.dist(a, b) for a, b in zip(route[:-1], route[1:], strict=True))
        assert all(fmap.segment_free(a, b) for a, b in zip(route[:-1], route[1:], strict=True))
        assert length <= 1.25 * shortest
        assert p.events.started == p.events.ended == 1
        iterations, converged = p.events.per_event()
        assert converged <= iterations <= 1000
        assert ticks == math.ceil(iterations / 50)


def test_iterations_per_tick_are_bounded_and_following_costs_none():
    p = known_planner("dpso", 0, iterations_per_tick=7)
    pose = Pose2D(*START, 0.0)
    counts = [p.step(pose, None).iterations for _ in range(400)]
    assert max(counts) == 7
    total = sum(counts)
    assert total == p.events.iterations <= 1000
    assert counts[-1] == 0  # the event ended: the leader follows its route, no swarm work


def test_the_leader_follows_the_route_from_wherever_it_is_on_it():
    vertices = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    segment, t = project(vertices, 0, (0.95, 0.3))
    assert (segment, t) == (1, pytest.approx(0.3))
    assert along(vertices, 0, 0.5, 0.7) == pytest.approx((1.0, 0.2))
    assert along(vertices, 1, 0.9, 0.5) == pytest.approx((1.0, 1.0))  # no further than the end


def scan_of_wall(pose: Pose2D, wall_x: float, half_y: float) -> RangeScan:
    """A 120-ray, 0.8 m ring seeing the segment x = wall_x, |y| < half_y, exactly."""
    angles = np.linspace(-math.pi, math.pi, 120, endpoint=False)
    c, s = np.cos(angles + pose.yaw), np.sin(angles + pose.yaw)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (wall_x - pose.x) / c
    y = pose.y + t * s
    hits = (t > 0) & (t < 0.8) & (np.abs(y) < half_y)
    return RangeScan(angles, np.where(hits, t, 0.8), hits, 0.8, 0.0)


def test_a_sensed_wall_across_the_route_starts_a_new_event_whose_route_goes_round_it():
    """Sensed memory (no known map): the first route is the straight line; once the ring sees
    a wall across it, the planner re-plans from where it stands, round the wall."""
    params = RouteParams(cost="global", particles=50, iterations_per_tick=50)
    p = RoutePlanner(params, Pose2D(*START, 0.0), GOAL, 0.05, np.random.default_rng(0))
    plan(p)
    assert p.events.started == 1
    assert p._rest_cost(START) == pytest.approx(1.8, rel=0.02)  # straight, all unseen = free
    pose = Pose2D(-0.3, 0.0, 0.0)
    p.step(pose, scan_of_wall(pose, 0.2, 0.4))
    assert p.events.started == 2  # the wall made the rest of the route dearer: re-plan
    plan(p, pose)
    fmap = free_map(ARENA, (ObstacleSpec(shape="box", center=(0.2, 0.0), size=(0.02, 0.8)),))
    route = [tuple(v) for v in p._route]
    assert route[0] == pytest.approx((pose.x, pose.y))
    assert all(fmap.segment_free(a, b) for a, b in zip(route[:-1], route[1:], strict=True))


def test_memory_is_fixed_and_a_tick_allocates_little():
    p = known_planner("dpso", 0, iterations_per_tick=50)
    pose = Pose2D(*START, 0.0)
    p.step(pose, scan_of_wall(pose, -0.5, 0.2))  # the first scan sizes the scan buffers
    state = p.state_bytes()
    tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        base = tracemalloc.get_traced_memory()[0]
        for _ in range(5):
            p.step(pose, None)
        peak = tracemalloc.get_traced_memory()[1] - base
        for _ in range(300):
            p.step(pose, scan_of_wall(pose, -0.5, 0.2))
        grown = tracemalloc.get_traced_memory()[0] - base
    finally:
        tracemalloc.stop()
    assert p.state_bytes() == state
    assert peak < 48 * 1024  # per-particle vectors only, never a rows x segments x samples array
    assert grown < 16 * 1024


def test_no_array_is_read_before_it_is_written(monkeypatch):
    """Arrays from np.empty hold whatever the allocator hands back — in a study worker that has
    run before, stale NaNs and infs (the "invalid value encountered" warnings of the study's
    workers). Fill every float np.empty of the planner with NaN and run the first ticks, the
    first with a map change, with numpy's invalid-value warnings as errors: nothing unwritten is
    read (the first tick used to cost the route the first event had not written yet)."""
    real = np.empty

    def poisoned(shape, dtype=float, *args, **kwargs):  # noqa: ANN001, ANN002, ANN003, ANN202
        out = real(shape, dtype, *args, **kwargs)
        if np.dtype(dtype).kind == "f":
            out.fill(np.nan)
        return out

    monkeypatch.setattr(np, "empty", poisoned)
    p = known_planner("dpso", 0, iterations_per_tick=10)
    monkeypatch.undo()
    pose = Pose2D(*START, 0.0)
    with warnings.catch_warnings(), np.errstate(invalid="raise"):
        warnings.simplefilter("error", RuntimeWarning)
        step = p.step(pose, scan_of_wall(pose, -0.5, 0.2))  # a wall the map lacks: a change
        assert step.map_changed
        for _ in range(5):
            step = p.step(pose, scan_of_wall(pose, -0.5, 0.2))
    assert np.isfinite(p._route).all() and math.isfinite(step.cost)


def test_the_known_layout_seen_by_the_ring_is_no_map_change():
    """With the map known, the ring seeing a known wall changes nothing: no cell of the layout
    is cleared by rays, hits within a cell of it are it, so the first route is the only one."""
    p = known_planner("dpso", 0)
    plan(p)
    pose = Pose2D(-0.1, 0.05, 0.0)  # inside the pocket, the back wall (face x = 0.28) ahead
    occupied = p.grid.occupied.copy()
    # 25 scans, ranges up to 1.5 cm short (ring noise): the hits fall in the cells in front of
    # the known face, and the rays to the arms (this scan does not see them) cross their cells.
    for k in range(25):
        shifted = Pose2D(pose.x, pose.y + 0.004 * (k % 3), 0.0)
        face = 0.28 - 0.015 * (k % 2)
        assert not p.step(shifted, scan_of_wall(shifted, face, 0.3)).map_changed
    assert np.array_equal(p.grid.occupied, occupied)
    assert p.events.started == 1
    # A wall the map lacks is still sensed.
    assert p.step(pose, scan_of_wall(pose, 0.15, 0.1)).map_changed


def test_global_mode_keeps_no_geodesic():
    """cost: global reads only the memory's cost field: no cost-to-goal arrays are kept."""
    glob = known_planner("dpso", 0)
    params = RouteParams(planner="dpso", cost="geodesic", map_known=True, particles=50)
    geo = RoutePlanner(
        params, Pose2D(*START, 0.0), GOAL, 0.05, np.random.default_rng(0), (ARENA, U_TRAP)
    )
    assert glob.grid.dist.size == 0 and geo.grid.dist.size > 0
    assert glob.grid.relax() == 0
    with pytest.raises(RuntimeError):
        glob.grid.distance_at(np.zeros(1), np.zeros(1))
    saved = geo.grid.dist.nbytes * 2 + sum(e.nbytes for e in geo.grid._edge)
    assert saved > 300 * 1024
    assert glob.grid.cost.shape == geo.grid.cost.shape


def test_an_event_that_ends_on_a_blocked_route_plans_again():
    """A search that stops on a route through a wall (a local minimum of J: here 3 particles
    and a 1-iteration budget, across the U) is not the end: a new event starts at once from
    where the robot is, until an event ends on a free route."""
    params = RouteParams(
        planner="dpso",
        cost="global",
        map_known=True,
        particles=3,
        iterations_per_tick=1,
        global_route=GlobalRouteParams(iterations=1),
    )
    p = RoutePlanner(
        params, Pose2D(*START, 0.0), GOAL, 0.05, np.random.default_rng(0), (ARENA, U_TRAP)
    )
    pose = Pose2D(*START, 0.0)
    p.step(pose, None)
    assert p.events.ended == 1 and p.route_cost.crosses_blocked(p._route)  # this seed's first
    assert p.events.started == 2 and p._planning  # ... so it plans again at once
    for _ in range(400):
        p.step(pose, None)
        if not p._planning:
            break
    assert not p._planning and not p.route_cost.crosses_blocked(p._route)
    assert p.events.started == p.events.ended > 2
