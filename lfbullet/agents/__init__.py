"""On-board stacks that world files name in their ``agents`` block.

Importing this package registers every bundled stack in :mod:`lfbullet.core.registry` (each stack
module registers itself with ``@register_stack``); add a new stack module to the list below.
"""

from lfbullet.agents import (
    batched_braitenberg,
    braitenberg,
    flocker,
    formation_follower,
    go_to_goal,
    hybrid,
    path_follower,
    route_driver,
    route_planner,
    step_probe,
    swarm_followers,
    swarm_leader,
    torque_tracker,
)

__all__ = [
    "batched_braitenberg",
    "braitenberg",
    "flocker",
    "formation_follower",
    "go_to_goal",
    "hybrid",
    "path_follower",
    "route_driver",
    "route_planner",
    "step_probe",
    "swarm_followers",
    "swarm_leader",
    "torque_tracker",
]
