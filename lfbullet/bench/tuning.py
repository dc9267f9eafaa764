"""Tuning throughput: evaluations per second of one small PSO tuning on each backend.

The same tuning (the bundled avoidance setup with a smaller budget) runs serially
(the baseline), on the process pool with 2 workers and on a local Ray instance with 2 CPUs
(started before timing), twice: cold (the workers' first imports of lfbullet, pybullet and
scipy inside the timing, as a user meets them once per worker) and warm. Every run must end in
the identical swarm state; the load average before and after is printed because the machine
may be shared. The simulations keep the setup's 20 s length (``--quick``: 5 s): a parallel
backend pays a fixed cost per batch of simulations (starting the pool, about 0.1 s), which
simulations of a fraction of a second, unlike a real tuning's, would let dominate.
"""

from __future__ import annotations

import dataclasses
import json
import os
import tempfile
import time
from pathlib import Path

from lfbullet.tuner.run import CHECKPOINT, run_tuning
from lfbullet.tuner.spec import Tuning, load_tuning, short_world

ROOT = Path(__file__).resolve().parents[2]
SETUP = ROOT / "worlds" / "tuning" / "avoidance.yaml"


def small_tuning(quick: bool) -> Tuning:
    """The avoidance setup cut down: 8 particles, 2 (quick: 1) iterations, no final
    selection, its 20 s world (quick: 5 s)."""
    tuning = load_tuning(SETUP)
    world = short_world(tuning.world, 5.0) if quick else tuning.world
    spec = dataclasses.replace(tuning.spec, iterations=1 if quick else 2, final_runs=0)
    return dataclasses.replace(tuning, spec=spec, world=world)


def _timed(tuning: Tuning, backend: str, workers: int) -> tuple[float, int, int, dict]:
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        outcome = run_tuning(tuning, Path(out), backend=backend, workers=workers)  # type: ignore[arg-type]
        wall = time.perf_counter() - start
        state = json.loads((Path(out) / CHECKPOINT).read_text(encoding="utf-8"))
    return wall, outcome.state.evaluations, outcome.state.simulations, state


def run(quick: bool) -> str:
    import ray

    tuning = small_tuning(quick)
    load_before = os.getloadavg()
    rows, states = [], []
    for label, backend, workers in (
        ("serial", "serial", 1),
        ("process pool, 2 workers", "process", 2),
        ("Ray, local, 2 CPUs (cold: workers import lfbullet)", "ray", 2),
        ("Ray, local, 2 CPUs (warm workers)", "ray", 2),
    ):
        if backend == "ray" and not ray.is_initialized():
            ray.init(num_cpus=2, log_to_driver=False, include_dashboard=False)
        wall, evaluations, simulations, state = _timed(tuning, backend, workers)
        rows.append((label, wall, evaluations, simulations))
        states.append(state)
    ray.shutdown()
    load_after = os.getloadavg()
    base = rows[0][2] / rows[0][1]
    identical = all(s == states[0] for s in states[1:])
    lines = [
        "## Tuning throughput (serial vs process pool vs Ray)",
        "",
        f"`worlds/tuning/avoidance.yaml` cut to {tuning.spec.particles} particles, "
        f"{tuning.spec.iterations} noise-resistant iteration(s), a "
        f"{tuning.world.sim.duration_s:g} s "
        f"world with 4 robots (one simulation scores 4 candidates). Load average (1 min) "
        f"{load_before[0]:.1f} before, {load_after[0]:.1f} after, on {os.cpu_count()} cores.",
        "",
        "| backend | wall [s] | evaluations | simulations | evaluations/s | speed-up vs serial |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for label, wall, evaluations, simulations in rows:
        rate = evaluations / wall
        lines.append(
            f"| {label} | {wall:.1f} | {evaluations} | {simulations} | {rate:.2f} | "
            f"{rate / base:.2f}× |"
        )
    lines += [
        "",
        f"Identical final swarm state on every backend: {'yes' if identical else 'NO'}.",
        "",
    ]
    return "\n".join(lines)
