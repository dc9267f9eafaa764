"""Route planner on synthetic scans (no pybullet): fixed iterations per tick, bounded memory."""

from __future__ import annotations

import math
import tracemalloc

import numpy as np
import pytest

from lfbullet.core.types import Pose2D, RangeScan
from lfbullet.planning.grid import GridParams
from lfbullet.planning.route import RoutePlanner
from lfbullet.planning.route_params import RouteParams
from lfbullet.planning.scan_cost import ScanCost, ScanCostParams

RAYS = np.linspace(-math.pi, math.pi, 24, endpoint=False)


def wall_scan(pose: Pose2D, wall_x: float, rng: np.random.Generator) -> RangeScan:
    """A 24-ray, 0.6 m ring seeing a wall x = wall_x (|y| < 0.4) from ``pose``, with noise."""
    heading = RAYS + pose.yaw
    c = np.cos(heading)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (wall_x - pose.x - 0.038 * c) / c
    y = pose.y + (0.038 + t) * np.sin(heading)
    hits = (t > 0) & (t < 0.6) & (np.abs(y) < 0.4)
    ranges = np.where(hits, t + rng.normal(0.0, 0.005, t.shape), 0.6)
    return RangeScan(RAYS, ranges, hits, 0.6, 0.038)


def planner(planner: str = "dpso", **kw) -> RoutePlanner:
    params = RouteParams(planner=planner, **kw)
    return RoutePlanner(params, Pose2D(-0.8, 0.0, 0.0), (0.8, 0.0), 0.05, np.random.default_rng(1))


@pytest.mark.parametrize("variant", ["opso", "gpso", "dpso"])
@pytest.mark.parametrize("k", [1, 5, 9])
def test_exactly_the_configured_iterations_per_tick(variant, k):
    p = planner(variant, iterations_per_tick=k, particles=12)
    rng = np.random.default_rng(0)
    pose = Pose2D(-0.8, 0.0, 0.0)
    for tick in range(20):
        rounds = p.swarm.rounds
        step = p.step(pose, wall_scan(pose, 0.0, rng) if tick % 2 else None)
        assert p.swarm.rounds - rounds == k
        assert step.iterations == k
        pose = Pose2D(*step.waypoint, pose.yaw)


def test_waypoint_stays_in_the_step_disc_and_leads_round_a_sensed_wall():
    p = planner()
    rng = np.random.default_rng(0)
    pose = Pose2D(-0.3, 0.0, 0.0)
    for _ in range(30):
        step = p.step(pose, wall_scan(pose, 0.0, rng))
        assert math.dist(step.waypoint, (pose.x, pose.y)) <= p.params.step_radius_m + 1e-9
    # In front of a wall that blocks the straight line, the waypoint is not straight ahead.
    assert abs(step.waypoint[1]) > 0.05 or step.waypoint[0] < pose.x


def _moving_scans() -> tuple[list[Pose2D], list[RangeScan]]:
    rng = np.random.default_rng(0)
    poses = [
        Pose2D(-0.3 + 0.1 * math.sin(0.1 * k), 0.2 * math.cos(0.13 * k), 0.0) for k in range(50)
    ]
    return poses, [wall_scan(q, 0.05 * math.sin(k), rng) for k, q in enumerate(poses)]


def test_working_memory_per_tick_is_at_most_16_kb():
    p = planner()  # the default budget: 30 particles, 5 iterations per tick
    poses, scans = _moving_scans()
    for k in range(100):  # warm up caches (views, numpy internals)
        p.step(poses[k % 50], scans[k % 50])
    tracemalloc.start()
    peak_tick = 0
    for k in range(200):  # a fresh scan every tick: the map keeps changing
        tracemalloc.reset_peak()
        before = tracemalloc.get_traced_memory()[0]
        p.step(poses[k % 50], scans[k % 50])
        peak_tick = max(peak_tick, tracemalloc.get_traced_memory()[1] - before)
    tracemalloc.stop()
    assert peak_tick <= 16 * 1024


def test_memory_does_not_grow_over_10000_ticks():
    p = planner(grid=GridParams(size_m=2.0), particles=6, iterations_per_tick=1)
    poses, scans = _moving_scans()
    for k in range(200):
        p.step(poses[k % 50], scans[k % 50])
    tracemalloc.start()
    base = tracemalloc.get_traced_memory()[0]
    for k in range(10_000):  # a ring at a quarter of the control rate
        p.step(poses[k % 50], scans[k % 50] if k % 4 == 0 else None)
    grown = tracemalloc.get_traced_memory()[0] - base
    tracemalloc.stop()
    assert grown < 4096


def test_reports_failure_when_the_goal_is_walled_off():
    p = planner(stall_s=2.0)
    rng = np.random.default_rng(0)
    pose = Pose2D(-0.3, 0.0, 0.0)
    failed = False
    for _ in range(200):  # the robot is held in place: no progress is possible
        failed = p.step(pose, wall_scan(pose, -0.1, rng)).failed or failed
    assert failed


def test_reports_failure_when_held_in_place_while_obstacles_come_and_go():
    """A mate passing a stuck robot raises and lowers the cost-to-goal; that is not progress."""
    p = planner(stall_s=2.0)
    rng = np.random.default_rng(0)
    pose = Pose2D(-0.3, 0.0, 0.0)
    failed = []
    for tick in range(200):
        # One tick in ten sees a wall right in front; the next scans clear it again.
        wall_x = -0.2 if tick % 10 == 0 else 5.0
        failed.append(p.step(pose, wall_scan(pose, wall_x, rng)).failed)
    assert any(failed)
    assert not any(failed[: int(2.0 / 0.05) - 1])  # not before stall_s has passed


def test_a_moving_robot_is_not_reported_stuck():
    p = planner(stall_s=2.0)
    for tick in range(200):  # drives 4 mm per tick along an open line
        assert not p.step(Pose2D(-0.8 + 0.004 * tick, 0.0, 0.0), None).failed


def test_paper_cost_is_distance_gain_plus_scan_penalty():
    """Closed form of the per-step fitness at hand-placed candidates (one obstacle point)."""
    params = ScanCostParams(obstacle_weight=50.0, safe_m=0.1, pass_m=0.06, step_weight=10.0)
    cost = ScanCost(params, rays=1, rows=2)  # fewer than the rows: its buffers grow
    pose = Pose2D(0.0, 0.0, 0.0)
    # One ray straight ahead hitting at 0.3 m from the centre (origin radius 0.05).
    scan = RangeScan(np.array([0.0]), np.array([0.25]), np.array([True]), 0.6, 0.05)
    assert cost.update(pose, scan)
    x = np.array([[0.25, 0.0], [0.0, 0.2], [0.1, 0.0], [0.4, 0.04]])
    f = cost(x, pose, (1.0, 0.0), 0.15)
    # The move (0, 0) → (0.4, 0.04) passes the point (0.3, 0) at 0.3 · 0.04 / |(0.4, 0.04)|.
    beside = 0.3 * 0.04 / np.hypot(0.4, 0.04)
    expected = [
        # 5 cm inside r_safe, its move ends 5 cm from the point (1 cm inside r_pass), 10 cm
        # past the step
        (0.75 - 1.0) + 50.0 * (0.05**2 + 0.01**2) + 10.0 * 0.1**2,
        (np.hypot(1.0, 0.2) - 1.0) + 10.0 * 0.05**2,  # clear of the point, 5 cm past the step
        -0.1,
        # past the point: the end is clear of r_safe, the move is not clear of r_pass
        (np.hypot(0.6, 0.04) - 1.0)
        + 50.0 * (0.06 - beside) ** 2
        + 10.0 * (np.hypot(0.4, 0.04) - 0.15) ** 2,
    ]
    assert f == pytest.approx(expected)
    assert cost(x, pose, (1.0, 0.0), 0.15) == pytest.approx(expected)  # reused buffers
    # No memory: a scan without hits removes the penalty.
    empty = RangeScan(np.array([0.0]), np.array([0.6]), np.array([False]), 0.6, 0.05)
    assert cost.update(pose, empty)
    assert cost(x[:1], pose, (1.0, 0.0), 0.15)[0] == pytest.approx(-0.25 + 10.0 * 0.1**2)


def test_paper_cost_drives_into_a_wall_across_the_way_and_reports_failure():
    """Without memory a wall across the straight line is a local minimum: the robot stops in
    front of it (it neither goes round nor through it) and the stall test reports failure; the
    geodesic planner on the same scans gets round the wall's end."""
    rng = np.random.default_rng(0)
    outcome = {}
    for cost in ("paper", "geodesic"):
        p = planner(cost=cost, stall_s=5.0)
        pose, failed, xs = Pose2D(-0.4, 0.0, 0.0), False, []
        for _ in range(600):
            step = p.step(pose, wall_scan(pose, 0.0, rng))
            failed |= step.failed
            if failed or math.dist((pose.x, pose.y), (0.8, 0.0)) < 0.05:
                break
            wx, wy = step.waypoint
            heading = math.atan2(wy - pose.y, wx - pose.x)
            pose = Pose2D(pose.x + 0.3 * (wx - pose.x), pose.y + 0.3 * (wy - pose.y), heading)
            xs.append(pose.x)
        outcome[cost] = (failed, max(xs), abs(pose.y))
    failed, furthest, side = outcome["paper"]
    assert failed and -0.2 < furthest < 0.0 and side < 0.4
    failed, furthest, _ = outcome["geodesic"]
    assert not failed and furthest > 0.1


def _corner_scan(pose: Pose2D) -> tuple[RangeScan, np.ndarray]:
    """Rays from ``pose`` at 16 points of a thin wall x = 0, y in [0.1, 0.4] (its end at 0.4)."""
    points = np.stack([np.zeros(16), np.linspace(0.1, 0.4, 16)], axis=1)
    dx, dy = points[:, 0] - pose.x, points[:, 1] - pose.y
    ranges = np.hypot(dx, dy) - 0.038
    return RangeScan(np.arctan2(dy, dx) - pose.yaw, ranges, np.ones(16, bool), 0.6, 0.038), points


@pytest.mark.parametrize("variant", ["opso", "dpso"])
def test_paper_cost_keeps_the_move_clear_of_a_wall_end(variant):
    """Beside the end of a thin wall with the goal past it, the best waypoint's straight move
    keeps about r_pass from the wall's end (with only the end point checked it cuts the corner,
    which halts a real robot on its front stop)."""
    pose = Pose2D(-0.06, 0.43, 0.0)
    scan, points = _corner_scan(pose)
    clearance = {}
    for pass_m in (0.06, 0.0):
        params = RouteParams(planner=variant, cost="paper", paper=ScanCostParams(pass_m=pass_m))
        p = RoutePlanner(params, pose, (0.8, 0.43), 0.05, np.random.default_rng(0))
        for _ in range(20):
            step = p.step(pose, scan)
        move = np.subtract(step.waypoint, (pose.x, pose.y))
        rel = points - (pose.x, pose.y)
        t = np.clip(rel @ move / (move @ move), 0.0, 1.0)
        clearance[pass_m] = float(np.min(np.hypot(*(t[:, None] * move - rel).T)))
    assert clearance[0.06] > 0.05
    assert clearance[0.0] < 0.048
