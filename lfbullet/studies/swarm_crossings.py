"""Generated crossings: two Mataric PI wedges of five meeting at any angle, scenes no bundled
world has (issue 31: teams meeting head-on, offset or at any angle).

Red's wedge migrates east along y = 0 from (−1.3, 0) to (1.5, 0); blue's leader starts 1.4 m
before the point (0.1, 0) on course ``course_deg`` (0: the same way as red, 90: from the south
heading north, ±180: head-on) and migrates 1.5 m past it, so both reach the crossing point at
about the same time. Both wedges hold the slots of ``crossing_angle`` turned with their course,
both leaders apply the crossing rule ``rule`` (``give_way``: the rule of the road, with formation
feedback; ``away``: the old sideways detour away from the other leader) and the followers the
hold rule; ``default`` writes no rule key at all, so the stacks' defaults apply.
:func:`generated_world` turns a study world name (``generated/crossing_<deg>_<rule>``)
into the world.
"""

from __future__ import annotations

import math

from lfbullet.world.load import parse_world
from lfbullet.world.spec import WorldSpec

GENERATED = "generated/crossing_"
COURSES_DEG = (-150, -120, -90, -60, -30, 30, 60, 90, 120, 150, 180)
RULES = ("give_way", "away")
DEFAULTS = "default"  # a crossing written without any rule key (the stacks' defaults)
_SLOTS = {1: (-0.1, -0.1), 2: (-0.1, 0.1), 3: (-0.2, -0.2), 4: (-0.2, 0.2)}
_FRIENDS = {1: (0, 0.785398), 2: (0, -0.785398), 3: (1, 0.785398), 4: (2, -0.785398)}


def crossing_name(course_deg: int, rule: str) -> str:
    """The study's world name of a generated crossing."""
    return f"{GENERATED}{course_deg:+04d}_{rule}"


def _turned(p: tuple[float, float], yaw: float) -> tuple[float, float]:
    c, s = math.cos(yaw), math.sin(yaw)
    return (c * p[0] - s * p[1], s * p[0] + c * p[1])


def crossing_text(course_deg: float, rule: str = "give_way") -> str:
    """The world file of a crossing with blue on course ``course_deg`` (see the module doc)."""
    if rule not in (*RULES, DEFAULTS):
        raise ValueError(f"rule: one of {', '.join((*RULES, DEFAULTS))}, got {rule!r}")
    a = math.radians(course_deg)
    d = (math.cos(a), math.sin(a))
    start, goal = (0.1 - 1.4 * d[0], -1.4 * d[1]), (0.1 + 1.5 * d[0], 1.5 * d[1])
    robots = [
        "  - {name: r0, role: leader, pose: [-1.3, 0, 0]}",
        f"  - {{name: b0, role: leader_b, pose: [{start[0]:.4f}, {start[1]:.4f}, {a:.4f}]}}",
    ]
    for k, slot in _SLOTS.items():
        robots.append(f"  - {{name: r{k}, role: follower, pose: [{-1.3 + slot[0]}, {slot[1]}, 0]}}")
        x, y = _turned(slot, a)
        robots.append(
            f"  - {{name: b{k}, role: follower, pose: "
            f"[{start[0] + x:.4f}, {start[1] + y:.4f}, {a:.4f}]}}"
        )
    teams = []
    for t, yaw, g in (("r", 0.0, (1.5, 0.0)), ("b", a, goal)):
        slots = ", ".join(
            "{}{}: [{:.4f}, {:.4f}]".format(t, k, *_turned(s, yaw)) for k, s in _SLOTS.items()
        )
        friends = ", ".join(
            f"{t}{k}: {{friend: {t}{f}, range_m: 0.1414, bearing: {b}}}"
            for k, (f, b) in _FRIENDS.items()
        )
        teams.append(
            f"    - {{name: {t}team, leader: {t}0, goal: [{g[0]:.4f}, {g[1]:.4f}], "
            f"tolerance: 0.1, slots: {{{slots}}}, friends: {{{friends}}}}}"
        )
    # the old rule as it was: no formation feedback (on by default since)
    feedback = (
        ", feedback: {slack_m: 0.15, floor: 0.3}"
        if rule == "give_way"
        else (", feedback: {slack_m: 0}")
    )
    lead = (
        f"{{stack: swarm_leader, detour_m: 0.8, detour_range_m: 2.0, detour_to: {rule}{feedback}}}"
    )
    hold = ", hold_margin_m: 0.03"
    if rule == DEFAULTS:  # no rule key at all: the stacks' defaults
        lead, hold = "{stack: swarm_leader}", ""
    lines = [
        f"name: crossing_{course_deg:04.0f}_{rule}",
        f"description: two Mataric PI wedges cross, blue on course {course_deg:g} deg",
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
        f"  follower: {{stack: mataric_follower, gains: {{controller: PI{hold}}},"
        " avoid_enter: 400, avoid_sensors: [0, 1, 2, 3, 4, 5, 6, 7]}",
        "sensors:",
        "  leader: {ring: null, range_bearing: {}}",
        "  leader_b: {ring: null, range_bearing: {}}",
        "  follower: {ring: null, range_bearing: {}}",
    ]
    return "\n".join(lines) + "\n"


def generated_world(name: str, seed: int) -> WorldSpec:
    """The world of a study name ``generated/crossing_<deg>_<rule>`` with ``seed``."""
    deg, rule = name.removeprefix(GENERATED).split("_", 1)
    return parse_world(crossing_text(float(deg), rule), name, seed_override=seed)
