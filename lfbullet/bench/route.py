"""Per-tick cost of the on-board route planner (Tutuko et al. 2019), against one bare swarm
iteration.

A planner is driven with synthetic ring scans of a wall (no pybullet) for each variant and swarm
size; the table gives mean CPU time (``time.process_time``) per control tick, split into the
part with a fresh scan (map integration + geodesic relaxation) and without, and the
tracemalloc peak working memory of a tick. The baseline is the same variant's bare
``Swarm.step(iterations_per_tick)`` on a quadratic, measured in the same run.
"""

from __future__ import annotations

import math
import time
import tracemalloc

import numpy as np

from lfbullet.core.types import Pose2D, RangeScan
from lfbullet.planning.route import RoutePlanner
from lfbullet.planning.route_params import RouteParams
from lfbullet.pso.swarm import Swarm
from lfbullet.pso.variants import VARIANTS

RAYS = np.linspace(-math.pi, math.pi, 24, endpoint=False)


def _scans(n: int) -> tuple[list[Pose2D], list[RangeScan]]:
    """Poses wandering in front of a wall x = 0 and the 24-ray, 0.6 m ring scans seen there."""
    rng = np.random.default_rng(0)
    poses = [
        Pose2D(-0.3 + 0.1 * math.sin(0.1 * k), 0.2 * math.cos(0.13 * k), 0.0) for k in range(n)
    ]
    scans: list[RangeScan] = []
    for q in poses:
        c = np.cos(RAYS + q.yaw)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (0.05 * math.sin(len(scans)) - q.x - 0.038 * c) / c
        y = q.y + (0.038 + t) * np.sin(RAYS + q.yaw)
        hits = (t > 0) & (t < 0.6) & (np.abs(y) < 0.4)
        ranges = np.where(hits, t + rng.normal(0.0, 0.005, t.shape), 0.6)
        scans.append(RangeScan(RAYS, ranges, hits, 0.6, 0.038))
    return poses, scans


def measure(variant: str, particles: int, ticks: int) -> tuple[float, float, float, float]:
    """(ms/tick with scan, ms/tick without, peak kB/tick, bare swarm ms per tick budget)."""
    params = RouteParams(planner=variant, particles=particles)
    planner = RoutePlanner(params, Pose2D(-0.8, 0, 0), (0.8, 0.0), 0.05, np.random.default_rng(0))
    poses, scans = _scans(50)
    timed = {True: 0.0, False: 0.0}
    for k in range(ticks):
        with_scan = k % 2 == 0
        start = time.process_time()
        planner.step(poses[k % 50], scans[k % 50] if with_scan else None)
        timed[with_scan] += time.process_time() - start
    tracemalloc.start()
    peak = 0
    for k in range(min(100, ticks)):
        tracemalloc.reset_peak()
        before = tracemalloc.get_traced_memory()[0]
        planner.step(poses[k % 50], scans[k % 50])
        peak = max(peak, tracemalloc.get_traced_memory()[1] - before)
    tracemalloc.stop()
    swarm = Swarm(VARIANTS[variant](), -np.ones(2), np.ones(2), particles, np.random.default_rng(0))
    sphere = lambda x: np.einsum("ij,ij->i", x, x)  # noqa: E731
    start = time.process_time()
    for _ in range(ticks):
        swarm.step(params.iterations_per_tick, sphere)
    bare = time.process_time() - start
    half = ticks / 2
    return 1e3 * timed[True] / half, 1e3 * timed[False] / half, peak / 1024, 1e3 * bare / ticks


def run(quick: bool) -> str:
    ticks = 50 if quick else 2000
    sizes = (30,) if quick else (10, 30, 50)
    rows = [
        "## Route planner per control tick (Tutuko et al. 2019)",
        "",
        f"Synthetic 24-ray wall scans, 5 iterations per tick, {ticks} ticks (half with a scan).",
        "",
        "| variant | particles | ms/tick (scan) | ms/tick (no scan) | peak kB/tick "
        "| bare Swarm.step(5) ms |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for variant in ("opso", "gpso", "dpso"):
        for n in sizes:
            scan, no_scan, kb, bare = measure(variant, n, ticks)
            rows.append(f"| {variant} | {n} | {scan:.2f} | {no_scan:.2f} | {kb:.1f} | {bare:.3f} |")
    return "\n".join(rows) + "\n"
