"""Generated scenes no bundled world has, written without any robustness key (issue 31: "we check
with scenes you have not seen"), so each runs the swarm stacks' default rules:

- ``generated/posts_<layout>``: a flock of five crosses a random post field (posts of 2–4 cm
  radius at least 0.3 m apart, one of them on the line to the goal; ``layout`` seeds the
  field, not the run);
- ``generated/gap_<width_cm>_<offset_cm>``: a flock of five passes a wall across its way with a
  gap ``width_cm`` wide, its middle ``offset_cm`` off the line to the goal;
- ``generated/rocks_n<N>_<layout>``: a Mataric PI wedge of N (2 to 7) migrates 3.6 m through a
  random field of square rocks (5–15 cm, none within 0.35 m of the start or the goal), the
  leader at the course leader's 0.103 m/s.

:func:`scene_world` turns a study world name into the world; the crossings at any angle are
:mod:`lfbullet.studies.swarm_crossings`'.
"""

from __future__ import annotations

import numpy as np

from lfbullet.world.load import parse_world
from lfbullet.world.spec import WorldSpec

SCENES = "generated/"
KINDS = ("posts", "gap", "rocks")
# the study's ``unseen`` experiment: these, and crossings written without rule keys at courses
# the ``crossings`` experiment has not (``UNSEEN_COURSES_DEG``)
UNSEEN = ("generated/posts_1", "generated/posts_2", "generated/gap_25_0", "generated/gap_35_20",
          "generated/rocks_n4_1", "generated/rocks_n6_2", "generated/rocks_n5_3")  # fmt: skip
UNSEEN_COURSES_DEG = (-105, -75, 45, 135)
# wedge slots and friends of r1 … r6 (as the scene worlds): (dx, dy), (friend, bearing)
_SLOTS = [(-0.1, -0.1), (-0.1, 0.1), (-0.2, -0.2), (-0.2, 0.2), (-0.3, -0.1), (-0.3, 0.1)]
_FRIENDS = [(0, 0.785398), (0, -0.785398), (1, 0.785398), (2, -0.785398), (3, -0.785398),
            (4, 0.785398)]  # fmt: skip
_FLOCK = ["[-1.4, 0.0, 0.0]", "[-1.55, -0.15, 0.3]", "[-1.55, 0.15, -0.3]",
          "[-1.7, -0.3, 0.5]", "[-1.7, 0.3, -0.5]"]  # fmt: skip


def is_scene(name: str) -> bool:
    """Whether a study world name is one of these generated scenes."""
    return name.startswith(SCENES) and name.removeprefix(SCENES).split("_", 1)[0] in KINDS


def _flock(name: str, duration_s: float, obstacles: list[str]) -> str:
    robots = [f"  - {{name: f{k}, role: flocker, pose: {p}}}" for k, p in enumerate(_FLOCK)]
    return "\n".join(
        [
            f"name: {name}",
            f"description: generated flock scene {name}",
            f"sim: {{duration_s: {duration_s:g}, stop: duration, engine: kinematic}}",
            "arena: {size: [4.0, 1.6], walls: true}",
            "goal: {position: [1.3, 0.0], tolerance: 0.2}",
            "obstacles:",
            *obstacles,
            "robots:",
            *robots,
            "formation:",
            "  teams:",
            "    - {name: flock, members: [f0, f1, f2, f3, f4], flock_spacing_m: 0.2}",
            "agents:",
            "  flocker: {stack: flocking, migration_weight: 0.03, boost_radius_m: 2.0}",
            "sensors:",
            "  flocker: {ring: null, range_bearing: {}}",
        ]
    )


def posts_text(layout: int) -> str:
    """A flock crossing a random post field (``layout`` seeds it)."""
    rng = np.random.default_rng(1000 + layout)
    posts = [np.array([rng.uniform(-0.6, 0.6), 0.0])]  # one on the line to the goal
    while len(posts) < 11:
        p = np.array([rng.uniform(-0.8, 0.8), rng.uniform(-0.65, 0.65)])
        if min(float(np.hypot(*(p - q))) for q in posts) >= 0.3:
            posts.append(p)
    radii = rng.uniform(0.02, 0.04, len(posts))
    obstacles = [
        f"  - {{shape: cylinder, center: [{p[0]:.3f}, {p[1]:.3f}], radius: {r:.3f}}}"
        for p, r in zip(posts, radii, strict=True)
    ]
    return _flock(f"posts_{layout}", 60.0, obstacles)


def gap_text(width_cm: int, offset_cm: int) -> str:
    """A flock passing a wall gap ``width_cm`` wide, centred ``offset_cm`` off the line."""
    w, c = width_cm / 100.0, offset_cm / 100.0
    top, bottom = c + 0.5 * w, c - 0.5 * w
    obstacles = [
        f"  - {{shape: box, center: [0.0, {0.5 * (top + 0.8):.4f}], "
        f"size: [0.05, {0.8 - top:.4f}]}}",
        f"  - {{shape: box, center: [0.0, {0.5 * (bottom - 0.8):.4f}], "
        f"size: [0.05, {bottom + 0.8:.4f}]}}",
    ]
    return _flock(f"gap_{width_cm}_{offset_cm}", 80.0, obstacles)


def rocks_text(n: int, layout: int) -> str:
    """A Mataric PI wedge of ``n`` through a random rock field (``layout`` seeds it)."""
    if not 2 <= n <= 7:
        raise ValueError(f"rocks: N must be 2 to 7, got {n}")
    rng = np.random.default_rng(2000 + layout)
    start, goal = np.array([-1.8, 0.0]), np.array([1.8, 0.0])
    rocks: list[np.ndarray] = []
    while len(rocks) < 14:
        p = np.array([rng.uniform(-1.3, 1.4), rng.uniform(-0.9, 0.9)])
        clear = min(float(np.hypot(*(p - q))) for q in [start, goal, *rocks]) >= 0.35
        if clear:
            rocks.append(p)
    sizes = rng.choice([0.05, 0.1, 0.15], len(rocks))
    yaws = rng.uniform(-np.pi, np.pi, len(rocks))
    obstacles = [
        f"  - {{shape: box, center: [{p[0]:.3f}, {p[1]:.3f}], size: [{s:g}, {s:g}], yaw: {y:.3f}}}"
        for p, s, y in zip(rocks, sizes, yaws, strict=True)
    ]
    robots = ["  - {name: r0, role: leader, pose: [-1.8, 0, 0]}"]
    robots += [
        f"  - {{name: r{k + 1}, role: follower, pose: [{-1.8 + dx:g}, {dy:g}, 0]}}"
        for k, (dx, dy) in enumerate(_SLOTS[: n - 1])
    ]
    slots = ", ".join(f"r{k + 1}: [{dx:g}, {dy:g}]" for k, (dx, dy) in enumerate(_SLOTS[: n - 1]))
    friends = ", ".join(
        f"r{k + 1}: {{friend: r{f}, range_m: 0.1414, bearing: {b}}}"
        for k, (f, b) in enumerate(_FRIENDS[: n - 1])
    )
    return "\n".join(
        [
            f"name: rocks_n{n}_{layout}",
            f"description: generated rock field, Mataric PI wedge of {n}",
            "sim: {duration_s: 150, stop: leader_at_goal, engine: kinematic}",
            "arena: {size: [4.4, 2.4], walls: true}",
            "obstacles:",
            *obstacles,
            "robots:",
            *robots,
            "formation:",
            "  teams:",
            f"    - {{name: wedge, leader: r0, goal: [{goal[0]:g}, {goal[1]:g}], tolerance: 0.1,"
            f" slots: {{{slots}}}, friends: {{{friends}}}}}",
            "agents:",
            "  leader: {stack: swarm_leader, avoid_enter: 400,"
            " avoid_sensors: [0, 1, 2, 3, 4, 5, 6, 7], max_speed_mps: 0.103}",
            "  follower: {stack: mataric_follower, avoid_enter: 400,"
            " avoid_sensors: [0, 1, 2, 3, 4, 5, 6, 7]}",
            "sensors:",
            "  leader: {ring: null, range_bearing: {}}",
            "  follower: {ring: null, range_bearing: {}}",
        ]
    )


def scene_text(name: str) -> str:
    """The world file of a study name ``generated/<kind>_<parameters>``."""
    kind, *args = name.removeprefix(SCENES).split("_")
    if kind == "posts":
        return posts_text(int(args[0]))
    if kind == "gap":
        return gap_text(int(args[0]), int(args[1]))
    if kind == "rocks":
        return rocks_text(int(args[0].removeprefix("n")), int(args[1]))
    raise ValueError(f"not a generated scene: {name}")


def scene_world(name: str, seed: int) -> WorldSpec:
    """The world of a generated scene name with ``seed``."""
    return parse_world(scene_text(name), name, seed_override=seed)
