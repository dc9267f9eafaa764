"""Per robot-tick cost of the swarm stacks and the range-and-bearing sensor, beside go_to_goal.

Each stack runs the five-robot corridor world for a fixed sim time; the on-board cost is the
agents' own tick time (the runner's per-agent budget), averaged over robots and ticks. The
baseline is go_to_goal driving the same five robots with its 16-ray ring (its usual fit), in the
same run. The range-and-bearing sensor's cost per robot and tick is timed on its own.
"""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path

import numpy as np

from lfbullet.registry import stacks
from lfbullet.rng import RngBank
from lfbullet.sim.interface import TruthState
from lfbullet.sim.range_bearing import RangeBearingSensor
from lfbullet.simulation import Simulation
from lfbullet.world import load_world
from lfbullet.world.spec import AgentSpec, SensorSuiteSpec, WorldSpec

WORLDS = Path(__file__).resolve().parents[2] / "worlds"
CASES = (
    ("laplacian_follower + swarm_leader", "swarm_obstacles"),
    ("mataric_follower (PI) + swarm_leader", "swarm/mataric_n5"),
    ("flocking", "swarm_flocking"),
)


def _shortened(world: WorldSpec, duration_s: float) -> WorldSpec:
    sim = dataclasses.replace(world.sim, duration_s=duration_s, stop="duration")
    return dataclasses.replace(world, sim=sim)


def go_to_goal_twin(world: WorldSpec) -> WorldSpec:
    """The same robots, every role on go_to_goal with the default sensor suite (16-ray ring)."""
    roles = {r.role for r in world.robots}
    params = stacks()["go_to_goal"].params()
    return dataclasses.replace(
        world,
        agents={role: AgentSpec("go_to_goal", params) for role in roles},
        sensors={role: SensorSuiteSpec() for role in roles},
    )


def agent_us_per_robot_tick(world: WorldSpec) -> float:
    sim = Simulation(world)
    try:
        result = sim.run()
    finally:
        sim.close()
    return 1e3 * float(np.mean([b["cpu_ms_per_tick"] for b in result.budgets.values()]))


def sensor_us_per_robot_tick(n: int, calls: int) -> float:
    world = load_world(WORLDS / "swarm_obstacles.yaml")
    robot = world.robots[1]
    robots = tuple(
        dataclasses.replace(robot, name=f"r{k}", pose=dataclasses.replace(robot.pose, x=0.2 * k))
        for k in range(n)
    )
    sensor = RangeBearingSensor(dataclasses.replace(world, robots=robots), RngBank(0))
    rng = np.random.default_rng(0)
    truth = TruthState(
        xy=rng.uniform(-1, 1, (n, 2)), yaw=rng.uniform(-3, 3, n), velocity=np.zeros((n, 2)),
        yaw_rate=np.zeros(n), wheel_angles=np.zeros((n, 2)),
    )  # fmt: skip
    start = time.perf_counter()
    for _ in range(calls):
        sensor.read(truth)
    return 1e6 * (time.perf_counter() - start) / (calls * n)


def run(quick: bool) -> str:
    duration = 3.0 if quick else 10.0
    rows = [
        "## Swarm stacks: on-board cost per robot-tick",
        "",
        f"Five robots, {duration:g} s sim, 20 Hz control; agent tick time from the runner's budget "
        "(mean over robots). Baseline: go_to_goal on the same robots with a 16-ray ring.",
        "",
        "| stack | world | µs per robot-tick | go_to_goal µs | added µs |",
        "|---|---|---:|---:|---:|",
    ]
    for label, name in CASES:
        world = _shortened(load_world(WORLDS / f"{name}.yaml"), duration)
        ours = agent_us_per_robot_tick(world)
        base = agent_us_per_robot_tick(go_to_goal_twin(world))
        rows.append(f"| {label} | {name} | {ours:.1f} | {base:.1f} | {ours - base:+.1f} |")
    rows += ["", "| range-and-bearing sensor, robots | µs per robot-tick |", "|---:|---:|"]
    for n in (5, 20, 100):
        rows.append(f"| {n} | {sensor_us_per_robot_tick(n, 200 if quick else 1000):.1f} |")
    return "\n".join(rows) + "\n"
