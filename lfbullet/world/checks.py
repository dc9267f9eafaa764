"""Semantic checks of a converted world: the things field types alone cannot say.

Each check raises :class:`WorldError` with the field path of the offending value and a message
saying what is wrong and what would be right. Geometry checks are vectorised over robots.
"""

from __future__ import annotations

import dataclasses
import math
import re

import numpy as np
from scipy.spatial import cKDTree

from lfbullet.core.layout import signed_distance
from lfbullet.core.registry import DEFAULT_STACK_FOR_ROLE, stacks
from lfbullet.core.robot_model import EPUCK, MAX_RAYS
from lfbullet.estimation.registry import ESTIMATORS, make_estimator
from lfbullet.world.convert import check_bounds, did_you_mean
from lfbullet.world.errors import WorldError
from lfbullet.world.fault_checks import check_faults
from lfbullet.world.sensor_spec import SensorSuiteSpec
from lfbullet.world.spec import (
    MAX_WHEEL_TORQUE_NM,
    AgentSpec,
    ArenaSpec,
    ObstacleSpec,
    SimSpec,
    WorldSpec,
)
from lfbullet.world.team_checks import check_teams

ROBOT_RADIUS_M = EPUCK.body_radius_m  # e-puck body diameter 0.074 m (docs/architecture.md §4)
MAX_ROBOTS = 1000
MAX_KINEMATIC_ROBOTS = 20_000  # sim.engine: kinematic is built for swarms
_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]{0,63}")
_EPS = 1e-9


def check_world(world: WorldSpec, in_code: bool = False) -> None:
    """Raise :class:`WorldError` for the first semantic problem found in ``world``. ``in_code``
    (a world built or changed by a program): what is only a likely slip in a file and harmless
    in a run (a fault after the end of a shortened run) is let through."""
    _name(world.name, "name")
    check_declared_bounds(world)
    if world.seed < 0:
        raise WorldError("seed", f"must be a non-negative integer, got {world.seed}")
    _check_sim(world.sim)
    for i, obstacle in enumerate(world.obstacles):
        _check_obstacle(obstacle, world.arena, f"obstacles[{i}]")
    _check_robots(world)
    _check_drives(world)
    _check_goal(world)
    _check_formation(world)
    roles = {r.role for r in world.robots}
    for block, keys in (("agents", world.agents), ("sensors", world.sensors)):
        for role in keys:
            if role not in roles:
                raise WorldError(
                    f"{block}.{role}", f"no robot has role '{role}'{did_you_mean(role, roles)}"
                )
    for role, suite in world.sensors.items():
        _check_sensors(suite, world.sim.control_hz, f"sensors.{role}")
    for role, agent in world.agents.items():
        _check_estimator(agent, world.sensors_for(role), f"agents.{role}")
    check_faults(world, late_ok=in_code)


def _non_negative(value: float, path: str) -> None:
    if value < 0:
        raise WorldError(path, f"must not be negative, got {value:g}")


def _name(value: str, path: str) -> None:
    if not _NAME.fullmatch(value):
        raise WorldError(
            path,
            f"{value!r} is not a valid name: 1 to 64 letters, digits, '_', '.' and '-' "
            "(not starting with '.' or '-')",
        )


def check_declared_bounds(value: object, path: str = "") -> None:
    """Every field's declared bounds (``spec_field(gt=, ge=, le=)``) on ``value`` and all that
    it holds — nested specs, tuples of them, stacks' params by role — so a world built in code
    is held to the bounds a world file is (WorldError naming the field)."""
    if not dataclasses.is_dataclass(value) or isinstance(value, type):
        return
    for f in dataclasses.fields(value):
        item, where = getattr(value, f.name), f"{path}.{f.name}" if path else f.name
        check_bounds(f, item, where)
        _check_held(item, where)


def _check_held(item: object, where: str) -> None:
    if isinstance(item, tuple):
        for i, sub in enumerate(item):
            check_declared_bounds(sub, f"{where}[{i}]")
    elif isinstance(item, dict):
        for key, sub in item.items():
            _check_held(sub, f"{where}.{key}")
    else:
        check_declared_bounds(item, where)


def _check_sim(sim: SimSpec) -> None:
    if sim.physics_hz % sim.control_hz:
        raise WorldError(
            "sim.physics_hz",
            f"{sim.physics_hz} Hz is not a multiple of control_hz {sim.control_hz} Hz "
            "(each control tick must be a whole number of physics steps)",
        )


def _half_extent(obstacle: ObstacleSpec) -> tuple[float, float]:
    """Half the obstacle's axis-aligned bounding box in the world frame."""
    if obstacle.shape == "cylinder":
        assert obstacle.radius is not None
        return obstacle.radius, obstacle.radius
    assert obstacle.size is not None
    c, s = abs(math.cos(obstacle.yaw)), abs(math.sin(obstacle.yaw))
    sx, sy = 0.5 * obstacle.size[0], 0.5 * obstacle.size[1]
    return c * sx + s * sy, s * sx + c * sy


def start_center(obstacle: ObstacleSpec) -> tuple[float, float]:
    """Where the obstacle is at t = 0: its centre, or its first waypoint when it moves."""
    if obstacle.center is not None:
        return obstacle.center
    assert obstacle.motion is not None
    return obstacle.motion.waypoints[0]


def _check_obstacle(obstacle: ObstacleSpec, arena: ArenaSpec, path: str) -> None:
    if obstacle.shape == "box":
        if obstacle.size is None:
            raise WorldError(f"{path}.size", "a box needs size: [x, y]")
        if obstacle.radius is not None:
            raise WorldError(f"{path}.radius", "a box has no radius (give size: [x, y])")
    else:
        if obstacle.radius is None:
            raise WorldError(f"{path}.radius", "a cylinder needs radius")
        if obstacle.size is not None:
            raise WorldError(f"{path}.size", "a cylinder has no size (give radius)")
    places = [(f"{path}.center", obstacle.center)] if obstacle.center is not None else []
    motion = obstacle.motion
    if motion is None and obstacle.center is None:
        raise WorldError(f"{path}.center", "required key is missing (or give motion)")
    if motion is not None:
        wp = motion.waypoints
        if len(wp) < 2:
            raise WorldError(f"{path}.motion.waypoints", f"needs at least two, got {len(wp)}")
        for i in range(1, len(wp)):
            if math.dist(wp[i - 1], wp[i]) < _EPS:
                raise WorldError(f"{path}.motion.waypoints[{i}]", f"repeats waypoints[{i - 1}]")
        if obstacle.center is not None and math.dist(obstacle.center, wp[0]) > _EPS:
            raise WorldError(
                f"{path}.center",
                f"{_xy(obstacle.center)} differs from motion.waypoints[0] {_xy(wp[0])} "
                "(a moving obstacle starts at its first waypoint; omit center)",
            )
        places += [(f"{path}.motion.waypoints[{i}]", p) for i, p in enumerate(wp)]
    hx, hy = _half_extent(obstacle)
    ax, ay = 0.5 * arena.size[0], 0.5 * arena.size[1]
    for where, (x, y) in places:
        if abs(x) + hx > ax + _EPS or abs(y) + hy > ay + _EPS:
            raise WorldError(
                where,
                f"the {obstacle.shape} at {_xy((x, y))} reaches outside the arena "
                f"(x within ±{ax:g} m, y within ±{ay:g} m)",
            )


def _xy(p: tuple[float, float]) -> str:
    return f"({p[0]:g}, {p[1]:g})"


def clearance(points: np.ndarray, obstacle: ObstacleSpec) -> np.ndarray:
    """Signed distance (m) from each point (N, 2) to the obstacle's footprint at t = 0."""
    return signed_distance(points, obstacle, np.asarray(start_center(obstacle)))


def _check_robots(world: WorldSpec) -> None:
    robots = world.robots
    if not robots:
        raise WorldError("robots", "required: at least one robot (in robots or groups)")
    limit = MAX_KINEMATIC_ROBOTS if world.sim.engine == "kinematic" else MAX_ROBOTS
    if len(robots) > limit:
        raise WorldError(
            "robots",
            f"{len(robots)} robots is absurd for the {world.sim.engine} engine: at most {limit} "
            f"(sim.engine: kinematic takes up to {MAX_KINEMATIC_ROBOTS})",
        )
    seen: dict[str, int] = {}
    for i, robot in enumerate(robots):
        _name(robot.name, f"robots[{i}].name")
        _name(robot.role, f"robots[{i}].role")
        if robot.name in seen:
            raise WorldError(
                f"robots[{i}].name", f"'{robot.name}' is already used by robots[{seen[robot.name]}]"
            )
        seen[robot.name] = i
    xy = np.array([[r.pose.x, r.pose.y] for r in robots])
    half = 0.5 * np.asarray(world.arena.size)
    out = np.flatnonzero((np.abs(xy) > half - ROBOT_RADIUS_M + _EPS).any(axis=1))
    if out.size:
        i = int(out[0])
        what = "overlaps the arena wall" if world.arena.walls else "is not fully inside the arena"
        raise WorldError(
            f"robots[{i}].pose",
            f"{_xy(tuple(xy[i]))} {what}: the robot's centre must be at least "
            f"{ROBOT_RADIUS_M} m inside x = ±{half[0]:g} m, y = ±{half[1]:g} m",
        )
    for k, obstacle in enumerate(world.obstacles):
        hit = np.flatnonzero(clearance(xy, obstacle) < ROBOT_RADIUS_M - _EPS)
        if hit.size:
            i = int(hit[0])
            raise WorldError(
                f"robots[{i}].pose",
                f"{_xy(tuple(xy[i]))} overlaps obstacles[{k}] (a {obstacle.shape} at "
                f"{_xy(start_center(obstacle))}); the robot's radius is {ROBOT_RADIUS_M} m",
            )
    overlap = first_overlap(xy, 2 * ROBOT_RADIUS_M - _EPS)
    if overlap is not None:
        i, j, gap = overlap
        raise WorldError(
            f"robots[{j}].pose",
            f"overlaps robots[{i}] ('{robots[i].name}'): centres {gap:.3g} m apart, "
            f"robots need at least {2 * ROBOT_RADIUS_M:g} m",
        )


def first_overlap(xy: np.ndarray, min_gap: float) -> tuple[int, int, float] | None:
    """The pair (i, j, distance), i < j, of centres ``xy`` (N, 2) closer than ``min_gap``
    with the smallest j (then the smallest i), or None: what the all-pairs test finds, through
    a k-d tree in O(N log N) time and O(N) memory (a world of 10,000 robots loads in a blink).
    """
    if len(xy) < 2:
        return None
    tree = cKDTree(xy)
    nearest, _ = tree.query(xy, k=2)
    # Robots with any mate that close (a hair of slack: the exact test follows).
    for j in np.flatnonzero(nearest[:, 1] < min_gap + 1e-9).tolist():
        mates = [i for i in tree.query_ball_point(xy[j], min_gap + 1e-9) if i < j]
        for i in sorted(mates):
            gap = float(np.hypot(xy[i, 0] - xy[j, 0], xy[i, 1] - xy[j, 1]))
            if gap < min_gap:
                return i, j, gap
    return None


def _check_drives(world: WorldSpec) -> None:
    """Each robot's drive matches the commands its role's stack sends; τ̄d within the motors'."""
    registry = stacks()
    for i, robot in enumerate(world.robots):
        agent = world.agents.get(robot.role)
        name = agent.stack if agent else DEFAULT_STACK_FOR_ROLE.get(robot.role)
        info = registry.get(name) if name else None
        if info is not None and info.drive != robot.drive:
            raise WorldError(
                f"robots[{i}].drive",
                f"'{robot.drive}' does not fit stack '{name}' (role {robot.role}), which drives "
                f"its wheels by {info.drive}: set drive: {info.drive} or choose a "
                f"{robot.drive} stack",
            )
        dynamic_only = [
            key
            for key, used in (
                ("drive", robot.drive == "torque"),
                ("payload", robot.payload is not None),
                ("disturbance", bool(robot.disturbance)),
            )
            if used
        ]
        if world.sim.engine == "kinematic" and dynamic_only:
            key = dynamic_only[0]
            raise WorldError(
                f"robots[{i}].{key}",
                f"{key} is not supported by the kinematic engine (its robots have no mass or "
                "torques): use sim.engine: dynamic",
            )
        for side in ("left", "right"):
            bound = sum(abs(getattr(term, f"{side}_nm")) for term in robot.disturbance)
            if bound > MAX_WHEEL_TORQUE_NM + _EPS:
                raise WorldError(
                    f"robots[{i}].disturbance",
                    f"the {side} wheel's terms add up to {bound:g} N m, more than the motor "
                    f"bound {MAX_WHEEL_TORQUE_NM:g} N m (no controller could reject it)",
                )


def _check_goal(world: WorldSpec) -> None:
    if world.goal is not None:
        _check_reachable_point(world, world.goal.position, "goal.position")
    teams = world.formation.teams if world.formation else ()
    for k, team in enumerate(teams):
        if team.goal is not None:
            _check_reachable_point(world, team.goal, f"formation.teams[{k}].goal")


def _check_reachable_point(world: WorldSpec, point: tuple[float, float], path: str) -> None:
    """A goal inside the arena and outside every static obstacle."""
    half = 0.5 * np.asarray(world.arena.size)
    position = np.asarray(point)
    if (np.abs(position) > half).any():
        raise WorldError(
            path,
            f"{_xy(point)} is outside the arena (x within ±{half[0]:g} m, y within ±{half[1]:g} m)",
        )
    for k, obstacle in enumerate(world.obstacles):
        if obstacle.motion is None and clearance(position[None, :], obstacle)[0] <= 0:
            raise WorldError(
                path,
                f"{_xy(point)} is inside obstacles[{k}] (a {obstacle.shape} at "
                f"{_xy(start_center(obstacle))})",
            )


def _check_formation(world: WorldSpec) -> None:
    formation = world.formation
    if formation is None:
        return
    check_teams(world)
    if formation.teams and not formation.offsets:
        return
    leaders = [r.name for r in world.robots if r.role == "leader"]
    if len(leaders) > 1:
        raise WorldError(
            "formation", f"needs at most one robot with role leader, found {len(leaders)}"
        )
    # Without a leader role the team elects its leader on board: every robot has a slot in the
    # formation's frame. Slots (the leader's at the origin) must be a robot diameter apart: two
    # followers given one slot would fight over it for the whole run.
    names = {r.name for r in world.robots}
    taken: dict[str, tuple[float, float]] = {"the leader": (0.0, 0.0)} if leaders else {}
    for name, offset in formation.offsets.items():
        path = f"formation.offsets.{name}"
        if leaders and name == leaders[0]:
            raise WorldError(path, f"'{name}' is the leader; offsets are for the followers")
        if name not in names:
            raise WorldError(path, f"no robot is named '{name}'{did_you_mean(name, names)}")
        for other, theirs in taken.items():
            if math.hypot(offset[0] - theirs[0], offset[1] - theirs[1]) < 2 * ROBOT_RADIUS_M:
                raise WorldError(
                    path, f"{_xy(offset)} is closer to {other} than one robot diameter"
                )
        taken[f"'{name}'s slot"] = offset


def _check_sensors(suite: SensorSuiteSpec, control_hz: int, path: str) -> None:
    if suite.ring is not None:
        ring, p = suite.ring, f"{path}.ring"
        if ring.angles is not None and not ring.angles:
            raise WorldError(f"{p}.angles", "needs at least one angle (or omit it)")
        if ring.angles is not None and len(ring.angles) > MAX_RAYS:
            raise WorldError(f"{p}.angles", f"{len(ring.angles)} rays: at most {MAX_RAYS}")
        _rate(ring.rate_hz, control_hz, f"{p}.rate_hz")
    for i, slip in enumerate(suite.encoders.slip):
        p = f"{path}.encoders.slip[{i}]"
        _window(slip.start_s, slip.end_s, f"{p}.start_s", f"{p}.end_s")
    if suite.gps is not None:
        _rate(suite.gps.rate_hz, control_hz, f"{path}.gps.rate_hz")
        for i, (start, end) in enumerate(suite.gps.outages):
            p = f"{path}.gps.outages[{i}]"
            _window(start, end, f"{p}[0]", f"{p}[1]")


def _window(start: float, end: float, start_path: str, end_path: str) -> None:
    """A fault's time window: starts at or after t = 0 and ends after it starts."""
    _non_negative(start, start_path)
    if not end > start:
        raise WorldError(end_path, f"the window ends at {end:g} s, not after its start {start:g} s")


def _check_estimator(agent: AgentSpec, suite: SensorSuiteSpec, path: str) -> None:
    """The role's estimator can be built from its params and has the sensors it reads."""
    cls = ESTIMATORS[agent.estimator]
    for sensor in cls.requires:
        if getattr(suite, sensor) is None:
            raise WorldError(
                f"{path}.estimator",
                f"'{agent.estimator}' reads the {sensor}, but this role has none fitted",
            )
    try:
        make_estimator(agent.estimator, agent.estimator_params)
    except ValueError as exc:
        raise WorldError(f"{path}.estimator_params", str(exc)) from None


def _rate(rate_hz: float, control_hz: int, path: str) -> None:
    if rate_hz > control_hz:
        raise WorldError(
            path,
            f"{rate_hz:g} Hz is faster than control_hz {control_hz} Hz (sensors are read "
            "once per control tick)",
        )
