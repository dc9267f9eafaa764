"""Closed-loop robustness of the swarm stacks (issue 31): teams crossing at an angle leave
nobody behind (the rule of the road, formation feedback, the followers' hold rule), and a
flocker whose line to the goal runs through a post goes round it (tangent escape)."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

from lfbullet.results.document import build_results
from lfbullet.world import load_world
from tests.helpers import run_world, world

WORLDS = Path(__file__).resolve().parents[2] / "worlds"
LOCAL_SLOTS = {1: (-0.1, -0.1), 2: (-0.1, 0.1), 3: (-0.2, -0.2), 4: (-0.2, 0.2)}
FRIENDS = {1: (0, 0.785398), 2: (0, -0.785398), 3: (1, 0.785398), 4: (2, -0.785398)}


def _crossing(course_deg: float) -> str:
    """Red's wedge east along y = 0; blue's on course ``course_deg`` through (0.1, 0), both at
    the crossing point at about the same time (a scene no bundled world has)."""
    a = math.radians(course_deg)
    d = (math.cos(a), math.sin(a))
    start, goal = (0.1 - 1.4 * d[0], -1.4 * d[1]), (0.1 + 1.5 * d[0], 1.5 * d[1])

    def turned(p: tuple[float, float], yaw: float) -> tuple[float, float]:
        c, s = math.cos(yaw), math.sin(yaw)
        return (c * p[0] - s * p[1], s * p[0] + c * p[1])

    robots, teams = ["  - {name: r0, role: leader, pose: [-1.3, 0, 0]}"], []
    robots.append(f"  - {{name: b0, role: leader_b, pose: [{start[0]}, {start[1]}, {a}]}}")
    for k, slot in LOCAL_SLOTS.items():
        robots.append(f"  - {{name: r{k}, role: follower, pose: [{-1.3 + slot[0]}, {slot[1]}, 0]}}")
        x, y = turned(slot, a)
        robots.append(
            f"  - {{name: b{k}, role: follower, pose: [{start[0] + x}, {start[1] + y}, {a}]}}"
        )
    for t, yaw, g in (("r", 0.0, (1.5, 0.0)), ("b", a, goal)):
        slots = ", ".join(f"{t}{k}: [%.4f, %.4f]" % turned(s, yaw) for k, s in LOCAL_SLOTS.items())
        friends = ", ".join(
            f"{t}{k}: {{friend: {t}{f}, range_m: 0.1414, bearing: {b}}}"
            for k, (f, b) in FRIENDS.items()
        )
        teams.append(
            f"    - {{name: {t}team, leader: {t}0, goal: [{g[0]:.4f}, {g[1]:.4f}], "
            f"tolerance: 0.1, slots: {{{slots}}}, friends: {{{friends}}}}}"
        )
    lead = (
        "{stack: swarm_leader, detour_m: 0.8, detour_range_m: 2.0, detour_to: give_way, "
        "feedback: {slack_m: 0.15, floor: 0.3}}"
    )
    return "\n".join(
        [
            "name: crossing_generated",
            "sim: {duration_s: 120, stop: leader_at_goal, engine: kinematic}",
            "arena: {size: [4.4, 4.4], walls: true}",
            "robots:",
            *robots,
            "formation:",
            "  teams:",
            *teams,
            "agents:",
            f"  leader: {lead}",
            f"  leader_b: {lead}",
            "  follower: {stack: mataric_follower, gains: {controller: PI, hold_margin_m: 0.03},"
            " avoid_enter: 400, avoid_sensors: [0, 1, 2, 3, 4, 5, 6, 7]}",
            "sensors:",
            "  leader: {ring: null, range_bearing: {}}",
            "  leader_b: {ring: null, range_bearing: {}}",
            "  follower: {ring: null, range_bearing: {}}",
        ]
    )


def _clean_crossing(doc: dict) -> None:
    assert doc["team"]["collisions"]["robot"] == 0
    for team in doc["team"]["formation"].values():
        assert team["leader_reached_goal"]
        assert team["left_behind"] == []


def test_wedges_crossing_at_right_angles_leave_nobody_behind() -> None:
    """Before the rule of the road both leaders detoured into the same quadrant and 2–4
    followers per team ended off their slots (every seed)."""
    doc = build_results(
        run_world(load_world(WORLDS / "swarm/crossing_angle.yaml", seed_override=1)), {}
    )
    _clean_crossing(doc)


def test_wedges_converging_at_60_degrees_from_the_right_leave_nobody_behind() -> None:
    spec = dataclasses.replace(world(_crossing(60.0)), seed=3)
    _clean_crossing(build_results(run_world(spec), {}))


def test_a_flocker_whose_line_runs_through_a_post_goes_round_it() -> None:
    """flock_posts seed 0: without the tangent escape f0 pressed on the post at (-0.5, 0)."""
    spec = load_world(WORLDS / "swarm/flock_posts.yaml", seed_override=0)
    result = run_world(spec)
    static = [c for c in result.trajectory.contacts if c.kind != "robot"]
    assert static == []
    final = result.trajectory.pose[-1, :, :2]
    centroid = final.mean(axis=0)
    assert ((final - centroid) ** 2).sum(axis=1).max() < 0.6**2  # nobody pinned behind
    assert math.dist(centroid, (1.3, 0.0)) < 0.3
