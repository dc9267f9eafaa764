"""Load-time checks: what used to fail after pybullet started (or never), refused on loading.

Stacks that lack what they need, nonsense teams and estimator noise, fuzzy vectors of the
wrong length or order, size parameters past their bounds and runs whose estimated memory or
time is absurd: each is a one-line WorldError naming the field, before any simulation work.
"""

from __future__ import annotations

import pytest

from lfbullet.world import WorldError, parse_world
from lfbullet.world.stack_checks import world_warnings

ROBOTS = {
    "leader": "{name: lead, role: leader, pose: [-0.5, 0.0, 0.0]}",
    "follower": "{name: f1, role: follower, pose: [-0.8, 0.0, 0.0]}",
    "follower2": "{name: f2, role: follower, pose: [-0.8, 0.5, 0.0]}",
    "leader2": "{name: lead2, role: leader, pose: [-0.5, 0.5, 0.0]}",
    "wanderer": "{name: w, role: wanderer, pose: [0.5, -0.5, 0.0]}",
}
ORDERED = [-1.0, -0.5, -0.5, 0.0, 0.5, 0.5, 1.0]


def _world(robots=("leader",), goal=True, extra="", sim="{duration_s: 10}") -> str:
    lines = "".join(f"  - {ROBOTS[r]}\n" for r in robots)
    goal_line = "goal: {position: [0.8, 0.0]}\n" if goal else ""
    return (
        f"name: checks\nsim: {sim}\narena: {{size: [2.5, 2.5]}}\n{goal_line}robots:\n{lines}{extra}"
    )


def _leader(entry: str) -> str:
    return f"agents: {{leader: {{{entry}}}}}\n"


def _fuzzy(vector: list[float]) -> str:
    return _leader(f"stack: route_planner, controller: fuzzy, fuzzy: {{params: {vector}}}")


def _crowd(n: int, sim: str) -> str:
    """The one-leader world plus ``n`` wanderers on a 0.1 m grid."""
    rows = "".join(
        f"  - {{name: r{i}, role: wanderer, pose: [{0.1 * (i % 20) - 1.0:.1f}, "
        f"{0.4 + 0.1 * (i // 20):.1f}, 0.0]}}\n"
        for i in range(n)
    )
    return _world(sim=sim).replace("robots:\n", "robots:\n" + rows)


def _refused(text: str) -> str:
    with pytest.raises(WorldError) as caught:
        parse_world(text, "w.yaml")
    message = str(caught.value)
    assert message.startswith("w.yaml: ") and message.isprintable()
    return message


CASES = {
    # class 5: used to fail only once the agents were built, after pybullet started
    "planner_without_goal": (_world(goal=False), "agents.leader.stack", "has none"),
    "fuzzy_27_numbers": (_world(extra=_fuzzy((ORDERED * 4)[:27])), "agents.leader.fuzzy", "28"),
    "encoder_overflow": (
        _world(extra="sensors: {leader: {encoders: {ticks_per_rev: 1000000000000000000}}}\n"),
        "sensors.leader.encoders.ticks_per_rev",
        "at most",
    ),
    "huge_wall": (
        _world().replace("size: [2.5, 2.5]", "size: [2.5, 2.5], wall_thickness: 1e6"),
        "arena.wall_thickness",
        "at most",
    ),
    # class 6: nonsense that used to run silently
    "planner_without_ring": (
        _world(extra="sensors: {leader: {ring: null}}\n"),
        "sensors.leader.ring",
        "reads the ring",
    ),
    "braitenberg_without_ir": (
        _world(("leader", "wanderer"), extra="sensors: {wanderer: {ir: null}}\n"),
        "sensors.wanderer.ir",
        "reads the ir",
    ),
    "follower_without_leader": (_world(("follower",), goal=False), "agents.follower.stack", "none"),
    "two_leaders_no_formation": (
        _world(("leader", "leader2", "follower")),
        "agents.follower.stack",
        "found 2 (lead, lead2)",
    ),
    "negative_estimator_noise": (
        _world(
            extra=_leader(
                "stack: go_to_goal, estimator: ekf_encoders_gps, estimator_params: {k: -1.0}"
            )
        ),
        "agents.leader.estimator_params.k",
        "at least 0",
    ),
    "negative_initial_variance": (
        _world(
            extra=_leader(
                "stack: go_to_goal, estimator: ekf_encoders_gps, "
                "estimator_params: {initial_var: [1.0, -1.0, 0.01]}"
            )
        ),
        "agents.leader.estimator_params.initial_var[1]",
        "at least 0",
    ),
    "unordered_breakpoints": (
        _world(extra=_fuzzy([-0.5, -1.0, *ORDERED[2:], *ORDERED * 3])),
        "agents.leader.fuzzy",
        "e_d are out of order",
    ),
    # class 2: size parameters past their bounds, and absurd products of bounded ones
    "rays": (
        _world(extra="sensors: {leader: {ring: {rays: 1000000}}}\n"),
        "sensors.leader.ring.rays",
        "at most 4096",
    ),
    "grid_points": (
        _world(
            extra=_leader("stack: route_planner, controller: fuzzy, fuzzy: {grid_points: 10000000}")
        ),
        "agents.leader.fuzzy.grid_points",
        "at most",
    ),
    "particles": (
        _world(extra=_leader("stack: route_planner, particles: 1000000")),
        "agents.leader.particles",
        "at most",
    ),
    "path_spacing": (
        _world(extra=_leader("stack: path_follower, spacing_m: 1e-9")),
        "agents.leader.spacing_m",
        "at least",
    ),
    "memory_grid_cells": (
        _world(extra=_leader("stack: route_planner, grid: {size_m: 1000, cell_m: 0.001}")),
        "agents.leader.grid.cell_m",
        "GB of memory",
    ),
    "planner_work_per_tick": (
        _world(extra=_leader("stack: route_planner, particles: 10000, iterations_per_tick: 10000")),
        "agents.leader.iterations_per_tick",
        "per control tick",
    ),
    "robots_times_duration": (
        _crowd(100, "{duration_s: 100000, control_hz: 100, physics_hz: 1000}"),
        "sim.duration_s",
        "GB of memory",
    ),
}


@pytest.mark.parametrize("case", list(CASES))
def test_refused_at_load_naming_the_field(case):
    text, field, words = CASES[case]
    message = _refused(text)
    assert f": {field}: " in message and words in message, message


def test_a_follower_without_an_offset_loads_with_a_warning():
    world = parse_world(_world(("leader", "follower")), "w.yaml")
    warnings = world_warnings(world)
    assert any("'f1'" in w and "default slot" in w for w in warnings)
    assert all(w.isprintable() for w in warnings)
    with_offsets = _world(("leader", "follower"), extra="formation: {offsets: {f1: [-0.2, 0.0]}}\n")
    assert world_warnings(parse_world(with_offsets, "w.yaml")) == ()


def test_two_followers_on_the_default_slot_are_refused():
    """They would drive to the same place (issue 25: two followers given the same slot)."""
    message = _refused(_world(("leader", "follower", "follower2")))
    assert ": formation.offsets: " in message and "share the default slot" in message, message
