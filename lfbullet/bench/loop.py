"""Real-time factor of the full control loop against bare pybullet stepping.

N go-to-goal robots with a 16-ray ring each drive across an empty arena for a fixed sim time.
The baseline ("bare") rebuilds the same world and replays the full run's recorded wheel commands
tick by tick, with no sensing, agents or recording: the same bodies in the same motion, so the
ratio is the cost of the on-board loop alone.
"""

from __future__ import annotations

import math
import time

from lfbullet.sim.dynamic import PhysicsEngine
from lfbullet.simulation.loop import Simulation
from lfbullet.world import parse_world
from lfbullet.world.spec import WorldSpec

COUNTS = (2, 5, 20, 50, 100)


def bench_world(n: int, duration_s: float) -> WorldSpec:
    """N robots on a grid with 0.3 m spacing, all heading for a far goal."""
    side = math.ceil(math.sqrt(n))
    size = max(2.0, 0.3 * side + 1.0)
    robots = []
    for k in range(n):
        x = -0.5 * size + 0.3 + 0.3 * (k % side)
        y = -0.5 * size + 0.3 + 0.3 * (k // side)
        robots.append(f"  - {{name: r{k}, role: leader{k}, pose: [{x:.3f}, {y:.3f}, 0.0]}}")
    agents = "\n".join(f"  leader{k}: {{stack: go_to_goal}}" for k in range(n))
    sensors = "\n".join(
        f"  leader{k}: {{ring: {{rays: 16, range_m: 0.5}}, ir: null}}" for k in range(n)
    )
    text = (
        f"name: bench_{n}\nsim: {{physics_hz: 240, control_hz: 20, duration_s: {duration_s}, "
        f"stop: duration}}\narena: {{size: [{size}, {size}]}}\n"
        f"goal: {{position: [{0.5 * size - 0.2}, {0.5 * size - 0.2}]}}\n"
        f"robots:\n" + "\n".join(robots) + f"\nagents:\n{agents}\nsensors:\n{sensors}\n"
    )
    return parse_world(text, f"<bench {n}>")


def measure(n: int, duration_s: float) -> tuple[float, float]:
    """(full-loop RTF, bare-stepping RTF) for N robots over ``duration_s`` of sim time.

    Timed on this process's CPU time, so that load from other processes on a shared machine
    (which the wall clock counts) does not enter the ratio.
    """
    world = bench_world(n, duration_s)
    with Simulation(world) as sim:
        start = time.process_time()
        result = sim.run()
        full = duration_s / (time.process_time() - start)
    wheels = result.trajectory.wheels[:-1]  # the last row is the end state, not a command
    engine = PhysicsEngine(world)
    start = time.process_time()
    for command in wheels:
        engine.set_wheel_speeds(command[:, 0], command[:, 1])
        engine.step_control_period()
    bare = duration_s / (time.process_time() - start)
    engine.close()
    return full, bare


def run(quick: bool) -> str:
    duration = 2.0 if quick else 20.0
    counts = COUNTS[:3] if quick else COUNTS
    rows = [
        "## Full loop vs bare pybullet stepping",
        "",
        f"Go-to-goal robots, 16-ray ring, 240 Hz physics, 20 Hz control, {duration:g} s sim. "
        "Bare: the same world with the full run's wheel commands replayed, no sensing or agents. "
        "RTFs on CPU time.",
        "",
        "| robots | full loop RTF | bare RTF | overhead full/bare | ms per robot-second |",
        "|---:|---:|---:|---:|---:|",
    ]
    for n in counts:
        full, bare = measure(n, duration)
        per_robot_s = 1e3 / (full * n)
        rows.append(f"| {n} | {full:.1f} | {bare:.1f} | {bare / full:.2f} | {per_robot_s:.2f} |")
    return "\n".join(rows) + "\n"
