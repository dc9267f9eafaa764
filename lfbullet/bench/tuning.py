"""Tuning throughput: evaluations per second of one small PSO tuning on each backend.

The same tuning (the bundled avoidance setup with a smaller budget) runs serially
(the baseline), on the process pool with 2 workers and on a local Ray instance with 2 CPUs
(started before timing): once cold (the workers' first imports of lfbullet, pybullet and scipy
inside the timing, as a user meets them once per worker), then warm. The warm runs repeat
interleaved and the fastest counts, and the CPU time the serial and pool runs obtained is
shown: on a shared machine the CPU other jobs leave, not the backend, bounds a wall-clock
speed-up, so the share of the speed-up its cores allow (:func:`cpu_efficiency`) is the figure
that says whether the pool itself parallelises. Every run must end in
the identical swarm state; the load average before and after is printed because the machine
may be shared. The simulations keep the setup's 20 s length: a parallel backend pays a fixed
cost per batch of simulations (starting the pool, about 0.1 s), which simulations of a fraction
of a second, unlike a real tuning's, would let dominate. ``--quick`` is a smoke check of the
serial and pool rows only (4 particles, 2 s simulations, no Ray: starting a Ray instance costs
more CPU than the whole quick check; tests/unit/test_parallel.py runs the Ray backend).
"""

from __future__ import annotations

import dataclasses
import json
import os
import resource
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from lfbullet.system.ray_cluster import start_local_ray
from lfbullet.tuning.checkpoint import CHECKPOINT
from lfbullet.tuning.run import run_tuning
from lfbullet.tuning.spec import Tuning, load_tuning, short_world

ROOT = Path(__file__).resolve().parents[2]
SETUP = ROOT / "worlds" / "tuning" / "avoidance.yaml"
REPEATS = 2


def small_tuning(quick: bool) -> Tuning:
    """The avoidance setup cut down: 8 (quick: 4) particles, 2 (quick: 1) iterations, no final
    selection, its 20 s world (quick: 2 s)."""
    tuning = load_tuning(SETUP)
    world = short_world(tuning.world, 2.0) if quick else tuning.world
    spec = dataclasses.replace(
        tuning.spec, particles=4 if quick else tuning.spec.particles,
        iterations=1 if quick else 2, final_runs=0,
    )  # fmt: skip
    return dataclasses.replace(tuning, spec=spec, world=world)


@dataclass(frozen=True)
class Timing:
    wall: float
    cpu: float | None
    """CPU seconds of this process and its finished child processes (None for Ray, whose
    workers are the raylet's children, not ours)."""
    evaluations: int
    simulations: int
    state: dict


def _cpu_seconds() -> float:
    own, children = (
        resource.getrusage(resource.RUSAGE_SELF),
        resource.getrusage(resource.RUSAGE_CHILDREN),
    )
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def _timed(tuning: Tuning, backend: str, workers: int) -> Timing:
    with tempfile.TemporaryDirectory() as out:
        cpu, start = _cpu_seconds(), time.perf_counter()
        outcome = run_tuning(tuning, Path(out), backend=backend, workers=workers)  # type: ignore[arg-type]
        wall, cpu = time.perf_counter() - start, _cpu_seconds() - cpu
        state = json.loads((Path(out) / CHECKPOINT).read_text(encoding="utf-8"))
    used = None if backend == "ray" else cpu
    return Timing(wall, used, outcome.state.evaluations, outcome.state.simulations, state)


@dataclass(frozen=True)
class Throughput:
    """One run of the suite: the tuning timed, its rows (label, fastest timing), whether every
    backend ended in the same swarm state, and the 1-minute load average before and after."""

    tuning: Tuning
    rows: list[tuple[str, Timing]]
    identical: bool
    load: tuple[float, float]


def measure(quick: bool) -> Throughput:
    tuning = small_tuning(quick)
    load_before = os.getloadavg()
    backends: tuple[tuple[str, int], ...] = (("serial", 1), ("process", 2))
    states = []
    cold = None
    if not quick:
        import ray

        start_local_ray(2)
        cold = _timed(tuning, "ray", 2)  # the Ray workers' first tasks: their imports included
        states.append(cold.state)
        backends += (("ray", 2),)
    best: dict[str, Timing] = {}
    for _ in range(1 if quick else REPEATS):  # interleaved, so a change of load hits all
        for backend, workers in backends:
            timing = _timed(tuning, backend, workers)
            states.append(timing.state)
            if backend not in best or timing.wall < best[backend].wall:
                best[backend] = timing
    if cold is not None:
        ray.shutdown()
    load_after = os.getloadavg()
    rows = [("serial", best["serial"]), ("process pool, 2 workers", best["process"])]
    if cold is not None:
        rows += [
            ("Ray, local, 2 CPUs (cold: workers import lfbullet)", cold),
            ("Ray, local, 2 CPUs (warm workers)", best["ray"]),
        ]
    identical = all(s == states[0] for s in states[1:])
    return Throughput(tuning, rows, identical, (load_before[0], load_after[0]))


def cpu_efficiency(serial: Timing, other: Timing) -> float:
    """The share of the speed-up its CPU allows that a run reaches: its speed-up over serial
    divided by (its cores obtained / serial's). That is serial's CPU seconds per evaluation over
    its own (1.0: the pool spends no CPU on top of the work), which the machine's load moves far
    less than the wall clock; times the cores a run obtains it gives the wall speed-up (on 2 free
    cores, 0.85 or more gives 1.7×). ``other.cpu`` must be measured (not Ray's)."""
    if serial.cpu is None or other.cpu is None:
        raise ValueError("cpu_efficiency: a run without its CPU time (Ray's workers)")
    return (other.evaluations / other.cpu) / (serial.evaluations / serial.cpu)


def run(quick: bool) -> str:
    figures = measure(quick)
    tuning, rows = figures.tuning, figures.rows
    base = rows[0][1].evaluations / rows[0][1].wall
    lines = [
        "## Tuning throughput (serial vs process pool vs Ray)",
        "",
        f"`worlds/tuning/avoidance.yaml` cut to {tuning.spec.particles} particles, "
        f"{tuning.spec.iterations} noise-resistant iteration(s), a "
        f"{tuning.world.sim.duration_s:g} s "
        f"world with 4 robots (one simulation scores 4 candidates). Load average (1 min) "
        f"{figures.load[0]:.1f} before, {figures.load[1]:.1f} after, on {os.cpu_count()} cores.",
        "",
        f"Fastest of {1 if quick else REPEATS} interleaved runs per backend (Ray cold: its first). "
        "CPU cores obtained = CPU seconds of the run's own processes / wall, and evaluations per "
        "CPU s = evaluations / those CPU seconds, the figure the load moves least (neither is "
        "measurable for Ray's workers).",
        "",
        "| backend | wall [s] | evaluations | simulations | evaluations/s | speed-up vs serial "
        "| CPU cores obtained | evaluations per CPU s | of the speed-up its cores allow |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for label, t in rows:
        rate = t.evaluations / t.wall
        cores = "–" if t.cpu is None else f"{t.cpu / t.wall:.2f}"
        per_cpu = "–" if t.cpu is None else f"{t.evaluations / t.cpu:.2f}"
        reached = "–" if t.cpu is None else f"{cpu_efficiency(rows[0][1], t):.2f}"
        lines.append(
            f"| {label} | {t.wall:.1f} | {t.evaluations} | {t.simulations} | {rate:.2f} | "
            f"{rate / base:.2f}× | {cores} | {per_cpu} | {reached} |"
        )
    lines += [
        "",
        f"Identical final swarm state on every backend: {'yes' if figures.identical else 'NO'}.",
        "",
    ]
    return "\n".join(lines)
