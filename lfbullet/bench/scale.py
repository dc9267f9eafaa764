"""Scale: N = 10 .. 5000 go-to-goal robots on both engines, beside IR-SIM in the same run.

Every robot runs the ``go_to_goal`` stack on wheel odometry (IR-SIM's robots read their true
state, so the cheapest on-board pose source is the fair match) with a 16-ray, 0.5 m ranging
ring at 20 Hz control. They start on a 0.3 m grid in one corner of an arena large enough that
nobody reaches the far goal within the run, so every robot drives (and senses its neighbours)
for the whole run at every N. IR-SIM (Han et al., ir-sim 2.x, the ``bench`` extra) runs the
same robots: circles of the e-puck's radius, differential drive with the e-puck's top speed,
its ``dash`` go-to-goal behaviour and a 16-beam 360° lidar of 0.5 m at the same 0.05 s step.

The peak-memory check (:func:`peak_rss_mb`) runs one long kinematic run in a child process and
reads its peak resident set size, so nothing of the benchmark process is counted.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from lfbullet.bench import installed
from lfbullet.simulation.loop import Simulation
from lfbullet.world import parse_world
from lfbullet.world.spec import WorldSpec

COUNTS = (10, 100, 1000, 5000)
CONTROL_HZ = 20
RING_RAYS = 16
RING_RANGE_M = 0.5
SPACING_M = 0.3
MARGIN_M = 6.0  # between the robots' grid and the goal: more than a run's drive


def _layout(n: int) -> tuple[float, list[tuple[float, float]]]:
    """(arena side, robot positions): a square grid in the arena's lower-left corner."""
    side = math.ceil(math.sqrt(n))
    size = SPACING_M * side + MARGIN_M
    start = -0.5 * size + 0.3
    return size, [
        (start + SPACING_M * (k % side), start + SPACING_M * (k // side)) for k in range(n)
    ]


def scale_world(n: int, duration_s: float, engine: str) -> WorldSpec:
    """N go-to-goal robots on odometry with a 16-ray ring, all of one role."""
    size, positions = _layout(n)
    robots = "\n".join(
        f"  - {{name: r{k}, role: solo, pose: [{x:.3f}, {y:.3f}, 0.0]}}"
        for k, (x, y) in enumerate(positions)
    )
    text = (
        f"name: scale_{n}\n"
        f"sim: {{physics_hz: 240, control_hz: {CONTROL_HZ}, duration_s: {duration_s}, "
        f"stop: duration, engine: {engine}}}\n"
        f"arena: {{size: [{size}, {size}]}}\n"
        f"goal: {{position: [{0.5 * size - 0.2}, {0.5 * size - 0.2}]}}\n"
        f"robots:\n{robots}\n"
        "agents: {solo: {stack: go_to_goal, estimator: odometry}}\n"
        f"sensors: {{solo: {{ring: {{rays: {RING_RAYS}, range_m: {RING_RANGE_M}}}, ir: null}}}}\n"
    )
    return parse_world(text, f"<scale {n}>")


def _timed(step, steps: int, duration_s: float) -> tuple[float, float]:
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


def irsim_rtf(n: int, duration_s: float) -> tuple[float, float]:
    """(wall, CPU) real-time factors of IR-SIM with the same robots, sensor and control rate."""
    import irsim  # the bench extra
    import yaml

    size, positions = _layout(n)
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
        "state": [[x + 0.5 * size, y + 0.5 * size, 0.0] for x, y in positions],
        "goal": [[size - 0.2, size - 0.2, 0.0]] * n,
        "vel_max": [top_speed, 2.0 * top_speed / 0.052],
        "behavior": {"name": "dash"},
        "sensors": [lidar],
    }
    config = {
        "world": {"height": size, "width": size, "step_time": step, "sample_time": step},
        "robot": [robots],
    }
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "scale.yaml"
        path.write_text(yaml.safe_dump(config))
        env = irsim.make(str(path), headless=True, log_level="ERROR")
        return _timed(env.step, round(duration_s / step), duration_s)


def peak_rss_mb(n: int, duration_s: float, engine: str = "kinematic") -> float:
    """Peak resident memory (MB) of one N-robot run of ``duration_s`` in a fresh process."""
    code = (
        "import resource, sys\n"
        "from lfbullet.bench.scale import scale_world\n"
        "from lfbullet.simulation.loop import Simulation\n"
        f"sim = Simulation(scale_world({n}, {duration_s}, {engine!r}))\n"
        "result = sim.run()\n"
        "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)\n"
    )
    root = Path(__file__).resolve().parents[2]
    env = {**os.environ, "PYTHONPATH": str(root)}
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env
    )
    return int(out.stdout.split()[-1]) / 1024.0  # Linux reports kB


def _duration(n: int, side: str, quick: bool) -> float:
    """Sim seconds to time ``side`` at N robots: 20 s at N <= 100 for lfbullet, less as N grows
    (at least one second); IR-SIM gets fewer steps at large N (minutes per second there)."""
    base = 1.0 if quick else 20.0
    if side == "irsim":
        return max(0.1, min(base, 2.0 * (100.0 / n) ** 2))
    return max(1.0, base * min(1.0, 100.0 / n))


def run(quick: bool) -> str:
    counts = COUNTS[:2] if quick else COUNTS
    have_irsim = installed("irsim")
    rows = [
        "## Scale: kinematic and dynamic engines beside IR-SIM",
        "",
        f"Go-to-goal robots on wheel odometry, {RING_RAYS}-ray {RING_RANGE_M} m ring, "
        f"{CONTROL_HZ} Hz control, full loop (sensing, agents, radio, recording); IR-SIM: the "
        "same robots with `dash` go-to-goal and a 16-beam lidar. RTF = sim time / time, on the "
        "wall clock and on this process's CPU time (what an idle core gives); ms per robot-second "
        "= CPU ms / (N x sim s). Dynamic and IR-SIM are skipped at N = 5000 (tens of minutes per "
        "run); IR-SIM runs fewer steps at large N (its lidar costs O(N²))."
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
        kinematic = lfbullet_rtf(n, seconds[0], "kinematic")
        dynamic = nan if big else lfbullet_rtf(n, seconds[1], "dynamic")
        yardstick = nan if big or not have_irsim else irsim_rtf(n, seconds[2])
        sides = (kinematic, dynamic, yardstick)
        rows.append(
            f"| {n} | {' / '.join(f'{x:g}' for x in seconds)} | "
            + " / ".join(_num(w, 2) for w, _ in sides)
            + " | "
            + " / ".join(_num(c, 2) for _, c in sides)
            + f" | {_num(kinematic[1] / yardstick[1], 0)}x | "
            + " / ".join(_num(1e3 / (c * n), 3) for _, c in sides)
            + " |"
        )
    rows.append("")
    rss_n, rss_s = (10, 2.0) if quick else (1000, 600.0)
    rows.append(
        f"Peak RSS of one {rss_n}-robot, {rss_s:g} s kinematic run (child process): "
        f"{peak_rss_mb(rss_n, rss_s):.0f} MB."
    )
    return "\n".join(rows) + "\n"


def _num(value: float, digits: int) -> str:
    return "—" if math.isnan(value) else f"{value:.{digits}f}"
