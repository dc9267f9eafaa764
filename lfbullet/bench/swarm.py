"""Per robot-tick cost of the swarm stacks and the range-and-bearing sensor, beside go_to_goal.

Each stack runs a five-robot world for a fixed sim time while every observation is recorded;
the same observations are then fed to fresh agents and the CPU time (``time.process_time``, so
a loaded machine does not inflate it) of their ticks is averaged over robots and ticks. The
baseline is go_to_goal on the same five robots with its 16-ray ring (its usual fit), measured the
same way in the same run. The range-and-bearing sensor's cost per robot and tick is timed alone.
"""

from __future__ import annotations

import dataclasses
import math
import time
from pathlib import Path

import numpy as np

from lfbullet.core.registry import stacks
from lfbullet.core.rng import RngBank
from lfbullet.core.types import Observation
from lfbullet.sim.interface import TruthState
from lfbullet.sim.range_bearing import RangeBearingSensor
from lfbullet.simulation.agents_setup import build_agents
from lfbullet.simulation.loop import Simulation
from lfbullet.simulation.outcome import RunOptions
from lfbullet.world import load_world
from lfbullet.world.sensor_spec import SensorSuiteSpec
from lfbullet.world.spec import AgentSpec, WorldSpec

REPEATS = 3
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


def agent_us_per_robot_tick(world: WorldSpec, repeats: int = REPEATS) -> float:
    """CPU time (µs) of one agent tick, mean over robots: the run's observations are recorded,
    then fed to fresh agents under ``time.process_time`` (robust to a loaded machine), fastest of
    ``repeats`` replays."""
    sim = Simulation(world, RunOptions(batch=False))  # each agent's own tick is recorded
    seen: list[list[Observation]] = [[] for _ in sim.agents]
    for agent, log in zip(sim.agents, seen, strict=True):
        agent.tick = _recording(agent.tick, log)  # type: ignore[method-assign]
    try:
        sim.run()
    finally:
        sim.close()
    ticks = min(len(log) for log in seen)
    best = math.inf
    for _ in range(repeats):  # the fastest replay: the least disturbed by other processes
        agents = build_agents(world, RngBank(world.seed))
        start = time.process_time()
        for k in range(ticks):
            for agent, log in zip(agents, seen, strict=True):
                agent.tick(log[k])
        best = min(best, time.process_time() - start)
    return 1e6 * best / (ticks * len(agents))


def _recording(tick, log: list[Observation]):  # noqa: ANN001, ANN202 - a bound Agent.tick
    def record(obs: Observation):  # noqa: ANN202
        log.append(obs)
        return tick(obs)

    return record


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
    start = time.process_time()
    for _ in range(calls):
        sensor.read(truth)
    return 1e6 * (time.process_time() - start) / (calls * n)


def run(quick: bool) -> str:
    duration = 1.0 if quick else 10.0
    repeats = 1 if quick else REPEATS
    rows = [
        "## Swarm stacks: on-board cost per robot-tick",
        "",
        f"Five robots, {duration:g} s sim, 20 Hz control; CPU time of the agents' ticks replayed "
        "on the run's observations (mean over robots). Baseline: go_to_goal on the same robots "
        "with a 16-ray ring.",
        "",
        "| stack | world | µs per robot-tick | go_to_goal µs | added µs |",
        "|---|---|---:|---:|---:|",
    ]
    for label, name in CASES:
        world = _shortened(load_world(WORLDS / f"{name}.yaml"), duration)
        ours = agent_us_per_robot_tick(world, repeats)
        base = agent_us_per_robot_tick(go_to_goal_twin(world), repeats)
        rows.append(f"| {label} | {name} | {ours:.1f} | {base:.1f} | {ours - base:+.1f} |")
    rows += ["", "| range-and-bearing sensor, robots | µs per robot-tick |", "|---:|---:|"]
    for n in (5, 20, 100):
        rows.append(f"| {n} | {sensor_us_per_robot_tick(n, 50 if quick else 1000):.1f} |")
    return "\n".join(rows) + "\n"
