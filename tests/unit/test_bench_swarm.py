"""The swarm bench times each robot's own agent tick, also for stacks that run as a batch
(go_to_goal, its baseline): the recording run keeps every robot on its own agent."""

from __future__ import annotations

import math

from lfbullet.bench.swarm import WORLDS, _shortened, agent_us_per_robot_tick, go_to_goal_twin
from lfbullet.world import load_world


def test_the_go_to_goal_baseline_is_timed_though_go_to_goal_runs_batched():
    world = go_to_goal_twin(_shortened(load_world(WORLDS / "swarm_obstacles.yaml"), 0.5))
    cost = agent_us_per_robot_tick(world)
    assert math.isfinite(cost) and cost > 0
