"""The agents of a world: one per robot, built from the stack its role names, with the context it
may use (its own geometry, start pose, goal, slot, team view, known map — never ground truth)."""

from __future__ import annotations

from lfbullet.agents.base import Agent, AgentContext, KnownMap
from lfbullet.core.registry import stacks
from lfbullet.core.rng import RngBank
from lfbullet.world.spec import WorldSpec
from lfbullet.world.teams import team_view


def build_agents(world: WorldSpec, rngs: RngBank) -> list[Agent]:
    """One agent per robot, from the stack its role names in the world's agents block."""
    registry = stacks()
    leader = next((r.name for r in world.robots if r.role == "leader"), None)
    offsets = world.formation.offsets if world.formation else {}
    static = tuple(o for o in world.obstacles if o.motion is None)
    agents = []
    for robot in world.robots:
        spec = world.agents[robot.role]
        suite = world.sensors_for(robot.role)
        context = AgentContext(
            name=robot.name,
            role=robot.role,
            control_dt=world.sim.control_dt,
            start_pose=robot.pose,
            rng=rngs.get(f"agents/{robot.name}"),
            goal=world.goal.position if world.goal else None,
            goal_tolerance=world.goal.tolerance if world.goal else 0.05,
            formation_offset=offsets.get(robot.name),
            team=team_view(world, robot.name),
            formation_rank=list(offsets).index(robot.name) + 1 if robot.name in offsets else None,
            leader_name=leader,
            ticks_per_rev=suite.encoders.ticks_per_rev,
            ring=suite.ring,
            estimator=spec.estimator,
            estimator_params=spec.estimator_params,
            known_map=KnownMap(world.arena, static)
            if getattr(spec.params, "map_known", False)
            else None,
        )
        agents.append(registry[spec.stack].build(context, spec.params))
    return agents
