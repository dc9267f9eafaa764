"""Scale: N go-to-goal robots on both engines beside IR-SIM, interleaved in one run.

Every robot runs the ``go_to_goal`` stack on wheel odometry (IR-SIM's robots read their true
state, so the cheapest on-board pose source is the fair match) with a 16-ray, 0.5 m ranging
ring at 20 Hz control. They start on a 0.3 m grid (one ``groups:`` entry of the world file) in
one corner of an arena large enough that nobody reaches the far goal within the run, so every
robot drives (and senses its neighbours) for the whole run at every N. IR-SIM (Han et al.,
ir-sim 2.x, the ``bench`` extra) runs the same robots at the same start poses: circles of the
e-puck's radius, differential drive with the e-puck's top speed, its ``dash`` go-to-goal
behaviour and a 16-beam 360° lidar of 0.5 m at the same 0.05 s step.

What differs (the work is matched where both have it): lfbullet also simulates the encoders,
GPS and accelerometer, runs the odometry estimator, steers round what its ring sees (``dash``
ignores the lidar), and records every tick; IR-SIM spreads its 16 beams over
``linspace(-pi, pi, 16)``, so its first and last beam coincide (15 directions).

For N in :data:`COUNTS` the three sides run in turn, :data:`REPEATS` times (interleaved, so
load from other processes falls on all of them alike), and the median counts. The large
kinematic runs (:data:`LARGE`) each run in a fresh process that loads the world from a file,
so its peak resident set size is that run's alone (:func:`large_run`).
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from pathlib import Path

from lfbullet.bench import installed
from lfbullet.simulation.loop import Simulation
from lfbullet.world import load_world, parse_world
from lfbullet.world.spec import WorldSpec

COUNTS = (5, 10, 50, 100, 1000, 5000)
LARGE = (5000, 10000)
REPEATS = 3
CONTROL_HZ = 20
RING_RAYS = 16
RING_RANGE_M = 0.5
SPACING_M = 0.3
MARGIN_M = 6.0  # between the robots' grid and the goal: more than a run's drive


def _arena(n: int) -> tuple[float, int, tuple[float, float]]:
    """(arena side, grid columns, grid centre): a square grid in the arena's lower-left corner."""
    columns = math.ceil(math.sqrt(n))
    rows = math.ceil(n / columns)
    size = SPACING_M * columns + MARGIN_M
    start = -0.5 * size + 0.3
    centre = (start + 0.5 * SPACING_M * (columns - 1), start + 0.5 * SPACING_M * (rows - 1))
    return size, columns, centre


def scale_world_text(n: int, duration_s: float, engine: str) -> str:
    """The world file of N go-to-goal robots on odometry with a 16-ray ring (one group)."""
    size, columns, (cx, cy) = _arena(n)
    return (
        f"name: scale_{n}\n"
        f"sim: {{physics_hz: 240, control_hz: {CONTROL_HZ}, duration_s: {duration_s}, "
        f"stop: duration, engine: {engine}}}\n"
        f"arena: {{size: [{size}, {size}]}}\n"
        f"goal: {{position: [{0.5 * size - 0.2}, {0.5 * size - 0.2}]}}\n"
        f"groups:\n  - {{name: r, role: solo, count: {n}, layout: grid, columns: {columns}, "
        f"spacing_m: {SPACING_M}, center: [{cx:.6f}, {cy:.6f}]}}\n"
        "agents: {solo: {stack: go_to_goal, estimator: odometry}}\n"
        f"sensors: {{solo: {{ring: {{rays: {RING_RAYS}, range_m: {RING_RANGE_M}}}, ir: null}}}}\n"
    )


def scale_world(n: int, duration_s: float, engine: str) -> WorldSpec:
    """:func:`scale_world_text` loaded."""
    return parse_world(scale_world_text(n, duration_s, engine), f"<scale {n}>")


def _timed(step: Callable[[], object], steps: int, duration_s: float) -> tuple[float, float]:
    """(wall-clock RTF, CPU-time RTF) of ``steps`` calls of ``step`` covering ``duration_s``.

    The CPU-time figure is what one idle core would give: on a loaded machine the wall clock
    also counts the time other processes held the cores.
    """
    wall, cpu = time.perf_counter(), time.process_time()
    for _ in range(steps):
        step()
    return duration_s / (time.perf_counter() - wall), duration_s / (time.process_time() - cpu)


def lfbullet_rtf(n: int, duration_s: float, engine: str) -> tuple[float, float]:
    """(wall, CPU) real-time factors of the full loop (sensing, agents, radio, recording)."""
    sim = Simulation(scale_world(n, duration_s, engine))
    try:
        return _timed(sim.run, 1, duration_s)
    finally:
        sim.close()


@contextlib.contextmanager
def _in_temporary_directory() -> Iterator[Path]:
    """Run the block in a fresh temporary working directory (IR-SIM writes report.log into
    the working directory)."""
    here = os.getcwd()
    with tempfile.TemporaryDirectory() as tmp:
        os.chdir(tmp)
        try:
            yield Path(tmp)
        finally:
            os.chdir(here)


def irsim_rtf(n: int, duration_s: float) -> tuple[float, float]:
    """(wall, CPU) real-time factors of IR-SIM with the same robots, sensor and control rate."""
    world = scale_world(n, duration_s, "kinematic")  # the same start poses
    size = world.arena.size[0]
    step = 1.0 / CONTROL_HZ
    top_speed = 6.28 * 0.0205
    lidar = {
        "name": "lidar2d",
        "range_min": 0.0,
        "range_max": RING_RANGE_M,
        "angle_range": 2.0 * math.pi,
        "number": RING_RAYS,
    }
    robots = {
        "number": n,
        "distribution": {"name": "manual"},
        "kinematics": {"name": "diff"},
        "shape": {"name": "circle", "radius": 0.037},
        "state": [[r.pose.x + 0.5 * size, r.pose.y + 0.5 * size, 0.0] for r in world.robots],
        "goal": [[size - 0.2, size - 0.2, 0.0]] * n,
        "vel_max": [top_speed, 2.0 * top_speed / 0.052],
        "behavior": {"name": "dash"},
        "sensors": [lidar],
    }
    config = {
        "world": {"height": size, "width": size, "step_time": step, "sample_time": step},
        "robot": [robots],
    }
    with _in_temporary_directory() as tmp:
        import irsim  # the bench extra
        import yaml

        path = tmp / "scale.yaml"
        path.write_text(yaml.safe_dump(config))
        env = irsim.make(str(path), headless=True, log_level="ERROR")
        return _timed(env.step, round(duration_s / step), duration_s)


def large_run(n: int, duration_s: float) -> dict[str, float]:
    """One kinematic N-robot run loaded from a world file, in this process: CPU seconds to
    load and build it, the run's CPU-time and wall real-time factors, and the process's peak
    resident set size (MB). Meant for a fresh process (:func:`large_run_in_child`)."""
    import resource

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"scale_{n}.yaml"
        path.write_text(scale_world_text(n, duration_s, "kinematic"))
        start = time.process_time()
        world = load_world(path)
        loaded = time.process_time()
        sim = Simulation(world)
        built = time.process_time()
    wall, cpu = _timed(sim.run, 1, duration_s)
    sim.close()
    return {
        "load_s": loaded - start,
        "build_s": built - loaded,
        "rtf_wall": wall,
        "rtf_cpu": cpu,
        "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,  # Linux: kB
    }


def large_run_in_child(n: int, duration_s: float) -> dict[str, float]:
    """:func:`large_run` in a fresh Python process (nothing of this one counted)."""
    code = (
        "import json\n"
        "from lfbullet.bench.scale import large_run\n"
        f"print(json.dumps(large_run({n}, {duration_s})))\n"
    )
    root = Path(__file__).resolve().parents[2]
    env = {**os.environ, "PYTHONPATH": str(root)}
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env
    )
    return json.loads(out.stdout.splitlines()[-1])


def peak_rss_mb(n: int, duration_s: float) -> float:
    """Peak resident memory (MB) of one kinematic N-robot run of ``duration_s``."""
    return large_run_in_child(n, duration_s)["rss_mb"]


def _duration(n: int, side: str, quick: bool) -> float:
    """Sim seconds to time ``side`` at N robots: 20 s at N <= 100 for lfbullet, less as N grows
    (at least one second); IR-SIM gets fewer steps at large N (its lidar costs O(N²))."""
    base = 1.0 if quick else 20.0
    if side == "irsim":
        return max(0.1, min(base, 2.0 * (100.0 / n) ** 2))
    return max(1.0, base * min(1.0, 100.0 / n))


def run(quick: bool) -> str:
    counts = (10, 100) if quick else COUNTS
    repeats = 1 if quick else REPEATS
    have_irsim = installed("irsim")
    rows = [
        "## Scale: kinematic and dynamic engines beside IR-SIM",
        "",
        f"Go-to-goal robots on wheel odometry, {RING_RAYS}-ray {RING_RANGE_M} m ring, "
        f"{CONTROL_HZ} Hz control, full loop (sensing, agents, radio, recording); IR-SIM: the "
        "same robots with `dash` go-to-goal and a 16-beam lidar (what differs: "
        "`lfbullet/bench/scale.py`). RTF = sim time / time, on the wall clock and on this "
        "process's CPU time (what an idle core gives), the median of "
        f"{repeats} interleaved runs (kinematic, dynamic, IR-SIM in turn); ms per robot-second "
        "= CPU ms / (N x sim s). Dynamic and IR-SIM are skipped at N = 5000 (tens of minutes "
        "per run); IR-SIM runs fewer steps at large N (its lidar costs O(N²))."
        + ("" if have_irsim else " IR-SIM is not installed (the bench extra): no peer column."),
        "",
        "| N | sim s (kin / dyn / IR-SIM) | RTF wall: kin / dyn / IR-SIM "
        "| RTF CPU: kin / dyn / IR-SIM | kin / IR-SIM (CPU) "
        "| ms per robot-s: kin / dyn / IR-SIM |",
        "|---:|---:|---:|---:|---:|---:|",
    ]
    nan = (math.nan, math.nan)
    for n in counts:
        big = n >= 5000
        seconds = [_duration(n, side, quick) for side in ("kinematic", "dynamic", "irsim")]
        samples: list[list[tuple[float, float]]] = [[], [], []]
        for _ in range(repeats):
            samples[0].append(lfbullet_rtf(n, seconds[0], "kinematic"))
            samples[1].append(nan if big else lfbullet_rtf(n, seconds[1], "dynamic"))
            samples[2].append(nan if big or not have_irsim else irsim_rtf(n, seconds[2]))
        sides = [
            (statistics.median(w for w, _ in s), statistics.median(c for _, c in s))
            for s in samples
        ]
        kinematic, _, yardstick = sides
        rows.append(
            f"| {n} | {' / '.join(f'{x:g}' for x in seconds)} | "
            + " / ".join(_num(w, 2) for w, _ in sides)
            + " | "
            + " / ".join(_num(c, 2) for _, c in sides)
            + f" | {_num(kinematic[1] / yardstick[1], 1)}x | "
            + " / ".join(_num(1e3 / (c * n), 3) for _, c in sides)
            + " |"
        )
    large, large_s = ((100,), 1.0) if quick else (LARGE, 10.0)
    rows += [
        "",
        f"Kinematic alone, {large_s:g} s sim, each run in a fresh process that loads the world "
        "from its file (one `groups:` grid): CPU seconds to load the file and build the "
        "simulation, real-time factors of the run, the process's peak resident set size.",
        "",
        "| N | load s | build s | RTF wall | RTF CPU | ms per robot-s | peak RSS MB |",
        "|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for n in large:
        got = large_run_in_child(n, large_s)
        rows.append(
            f"| {n} | {got['load_s']:.2f} | {got['build_s']:.2f} | {got['rtf_wall']:.2f} "
            f"| {got['rtf_cpu']:.2f} | {1e3 / (got['rtf_cpu'] * n):.3f} | {got['rss_mb']:.0f} |"
        )
    rss_n, rss_s = (10, 2.0) if quick else (1000, 600.0)
    rows += [
        "",
        f"Peak RSS of one {rss_n}-robot, {rss_s:g} s kinematic run (child process): "
        f"{peak_rss_mb(rss_n, rss_s):.0f} MB.",
    ]
    return "\n".join(rows) + "\n"


def _num(value: float, digits: int) -> str:
    return "—" if math.isnan(value) else f"{value:.{digits}f}"
