"""The swarm study's runs: :class:`SwarmRun` (a world file, a seed and what an experiment
changes in it) and :func:`configured`, the world it runs — the follower stack, the Mataric
controller, the course code's Laplacian normalisation and edge sets, the leader's speed, the
group's avoidance (Cosson, Mermoud, Portela & Schlyter 2021; the course code in
LaviSchlyter/Distributed-Intelligent-Sytems) and the paper's laws without our robustness rules.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from lfbullet.agents.flocker import FlockerParams
from lfbullet.agents.swarm_base import SubsumedParams
from lfbullet.agents.swarm_followers import LaplacianFollowerParams, MataricFollowerParams
from lfbullet.agents.swarm_leader import SwarmLeaderParams
from lfbullet.control.arbitration import FRONT_IR
from lfbullet.control.formation_feedback import FeedbackParams
from lfbullet.control.mataric import COURSE_K_I
from lfbullet.studies.swarm_crossings import GENERATED, generated_world
from lfbullet.studies.swarm_scenes import is_scene, scene_world
from lfbullet.world import load_world
from lfbullet.world.spec import AgentSpec, WorldSpec

REPO = Path(__file__).resolve().parents[2]
WORLDS = REPO / "worlds"
FOLLOWER_PARAMS = {
    "laplacian_follower": LaplacianFollowerParams,
    "mataric_follower": MataricFollowerParams,
}
# the course leader's top speed: 800 of its 1000 units at 6.28 rad/s per 1000, wheel 0.0205 m
COURSE_LEADER_SPEED_MPS = 0.8 * 6.28 * 0.0205
OUR_LEADER_SPEED_MPS = 0.06  # swarm_leader's default cap (the corridor worlds' speed)
# the group's E = 4 / 8 / 10 edge sets (obstacle_follower_laplacian.c: the first 4, 8 or 10
# columns of its 5-node incidence matrix; robot k is our r<k>)
COURSE_EDGES = {
    "e4": ((1, 3), (0, 1), (0, 2), (2, 4)),
    "e8": ((1, 3), (0, 1), (0, 2), (2, 4), (3, 4), (2, 3), (1, 2), (0, 4)),
    "e10": ((1, 3), (0, 1), (0, 2), (2, 4), (3, 4), (2, 3), (1, 2), (0, 4), (1, 4), (0, 3)),
}
# The group's avoidance (obstacle_leader.c, obstacle_follower_mataric.c): enter above 1800 on
# the front sensors ps0, ps1, ps6, ps7, leave once every sensor reads below 70, and wheel speed
# units of 6.28 / 1000 rad/s (leader) and 6.28 / 801 rad/s (followers): the Braitenberg bias
# 66 / 72 then creeps at about 0.009 m/s where our default mapping (0.045 rad/s) cruises at 0.06.
COURSE_AVOID_ENTER = 1800.0
COURSE_LEADER_UNIT_RAD_S = 6.28 / 1000.0
COURSE_FOLLOWER_UNIT_RAD_S = 6.28 / 801.0
AVOIDANCE_VARIANTS = ("course", "course-speed")
SCENE = "swarm/test_obstacles_n"  # + N: the group's test_obstacles scene
UNTIL_GOAL_S = 150.0  # the scene's acceptance runs: until the leader is at its goal, at most this


@dataclass(frozen=True)
class SwarmRun:
    """One run of the study: a world file, a seed and what the experiment changes in it."""

    world: str  # path relative to worlds/, without .yaml
    seed: int
    follower: str | None = None  # swap the follower role's stack (keeps its avoidance settings)
    controller: str | None = None  # Mataric forward command: P, PI or NPI
    duration_s: float | None = None  # run exactly this long (stop: duration)
    integrand: str | None = None  # Mataric: "bearing" is the course code's PI / NPI
    leader_speed_mps: float | None = None  # the leader's speed limit
    edges: str | None = None  # one of COURSE_EDGES: the team's Laplacian graph
    laplacian: str | None = None  # "course": ÷(|N_i| + 1), u = K_u Δr (obstacle code)
    until_goal_s: float | None = None  # stop: leader_at_goal, at most this long
    # "course": the group's avoidance (thresholds, front sensors, speed units); "course-speed":
    # only its speed units (the world's thresholds and sensors)
    avoidance: str | None = None
    # "paper": the paper's laws, without the worlds' robustness rules of ours (the leader's
    # formation feedback, the followers' hold rule); None: the world as it is
    laws: str | None = None


def configured(task: SwarmRun) -> WorldSpec:
    """The task's world with its follower stack, controller and duration applied."""
    if task.world.startswith(GENERATED):
        world = generated_world(task.world, task.seed)
    elif is_scene(task.world):
        world = scene_world(task.world, task.seed)
    else:
        world = load_world(WORLDS / f"{task.world}.yaml", seed_override=task.seed)
    agents = dict(world.agents)
    follower = agents.get("follower")
    if follower is not None and task.follower and task.follower != follower.stack:
        shared = {
            f.name: getattr(follower.params, f.name) for f in dataclasses.fields(SubsumedParams)
        }
        agents["follower"] = AgentSpec(task.follower, FOLLOWER_PARAMS[task.follower](**shared))
    gains_change: dict[str, Any] = {}
    if task.controller:
        gains_change["controller"] = task.controller
    if task.integrand == "bearing":
        gains_change.update(integrand="bearing", k_i=COURSE_K_I)
    if task.laplacian == "course":
        gains_change.update(normalise=True, cos_factor=False)
    if gains_change:
        spec = agents["follower"]
        gains = dataclasses.replace(spec.params.gains, **gains_change)
        agents["follower"] = dataclasses.replace(
            spec, params=dataclasses.replace(spec.params, gains=gains)
        )
    if task.leader_speed_mps is not None:
        spec = agents["leader"]
        params = dataclasses.replace(spec.params, max_speed_mps=task.leader_speed_mps)
        agents["leader"] = dataclasses.replace(spec, params=params)
    if task.avoidance is not None:
        agents = _course_avoidance(agents, task.avoidance)
    if task.laws == "paper":
        agents = _paper_laws(agents)
    world = dataclasses.replace(world, agents=agents)
    if task.edges is not None:
        assert world.formation is not None
        edges = tuple((f"r{a}", f"r{b}") for a, b in COURSE_EDGES[task.edges])
        teams = tuple(dataclasses.replace(t, edges=edges) for t in world.formation.teams)
        world = dataclasses.replace(
            world, formation=dataclasses.replace(world.formation, teams=teams)
        )
    if task.duration_s is not None:
        sim = dataclasses.replace(world.sim, duration_s=task.duration_s, stop="duration")
        world = dataclasses.replace(world, sim=sim)
    if task.until_goal_s is not None:
        sim = dataclasses.replace(world.sim, duration_s=task.until_goal_s, stop="leader_at_goal")
        world = dataclasses.replace(world, sim=sim)
    return world


def _paper_laws(agents: dict[str, AgentSpec]) -> dict[str, AgentSpec]:
    """The agents without our robustness rules (on by default in the stacks): no formation
    feedback, no hold rule, no tangent escape; the crossing rule is left as the world has it."""
    out = dict(agents)
    for role, spec in agents.items():
        params = spec.params
        if isinstance(params, SwarmLeaderParams):
            params = dataclasses.replace(params, feedback=FeedbackParams(slack_m=0.0))
        elif isinstance(params, MataricFollowerParams):
            params = dataclasses.replace(
                params, gains=dataclasses.replace(params.gains, hold_margin_m=0.0)
            )
        elif isinstance(params, FlockerParams):
            params = dataclasses.replace(params, escape_intensity=0.0)
        out[role] = dataclasses.replace(spec, params=params)
    return out


def _course_avoidance(agents: dict[str, AgentSpec], variant: str) -> dict[str, AgentSpec]:
    """The leader's and followers' avoidance as the group's code has it (``variant`` "course")
    or only its wheel speed units ("course-speed")."""
    if variant not in AVOIDANCE_VARIANTS:
        raise ValueError(f"avoidance: one of {', '.join(AVOIDANCE_VARIANTS)}, got {variant!r}")
    out = dict(agents)
    for role, unit in (
        ("leader", COURSE_LEADER_UNIT_RAD_S),
        ("follower", COURSE_FOLLOWER_UNIT_RAD_S),
    ):
        spec = out.get(role)
        if spec is None or not isinstance(spec.params, SubsumedParams):
            continue
        change: dict[str, Any] = {
            "avoidance": dataclasses.replace(spec.params.avoidance, unit_rad_s=unit)
        }
        if variant == "course":
            change.update(avoid_enter=COURSE_AVOID_ENTER, avoid_leave=70.0, avoid_sensors=FRONT_IR)
        out[role] = dataclasses.replace(spec, params=dataclasses.replace(spec.params, **change))
    return out
