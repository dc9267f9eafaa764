"""Run metrics from a recorded trajectory (docs/architecture.md §6): paths, goal, collisions,
clearance,
formation and localization error. Pure numpy over the whole run; no simulator needed.

Definitions (also in docs/world_format.md):
- path length: sum of the true centre's displacements per control tick;
- smoothness: total absolute yaw change divided by path length (rad/m), and the integral of
  squared curvature ∫κ² ds over ticks that moved at least 1 mm (1/m);
- clearance: the smallest gap between the robot's body and any obstacle, wall or other robot.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from lfbullet.core.layout import signed_distance
from lfbullet.core.robot_model import EPUCK
from lfbullet.core.se2 import slot_in_world
from lfbullet.core.types import wrap_angles
from lfbullet.metrics.swarm import swarm_metrics
from lfbullet.simulation.recorder import Trajectory
from lfbullet.world.spec import WorldSpec

COLLISION_KINDS = ("obstacle", "wall", "robot", "moving_obstacle")
_MIN_STEP_M = 1e-3


def path_length(xy: np.ndarray) -> float:
    """Length (m) of a (T, 2) polyline."""
    return float(np.sum(np.hypot(*np.diff(xy, axis=0).T))) if len(xy) > 1 else 0.0


def smoothness(xy: np.ndarray, yaw: np.ndarray) -> tuple[float, float]:
    """(mean |heading change| per metre, ∫κ² ds) of one robot's path."""
    if len(xy) < 2:
        return 0.0, 0.0
    step = np.hypot(*np.diff(xy, axis=0).T)
    turn = np.abs(wrap_angles(np.diff(yaw)))
    length = float(step.sum())
    per_metre = float(turn.sum() / length) if length > 0 else 0.0
    moving = step >= _MIN_STEP_M
    curvature_sq = float(np.sum(turn[moving] ** 2 / step[moving]))
    return per_metre, curvature_sq


def clearance(world: WorldSpec, traj: Trajectory, robot: int) -> np.ndarray:
    """Per tick, the gap (m) between robot ``robot``'s body and the nearest other body."""
    xy = traj.pose[:, robot, :2]
    gaps = _static_gaps(world, traj, xy)
    for other in range(traj.pose.shape[1]):
        if other != robot:
            gaps.append(np.hypot(*(xy - traj.pose[:, other, :2]).T) - EPUCK.body_radius_m)
    return np.min(np.vstack(gaps), axis=0) - EPUCK.body_radius_m


def _static_gaps(world: WorldSpec, traj: Trajectory, xy: np.ndarray) -> list[np.ndarray]:
    """Per tick, the gaps from centres ``xy`` (T, 2) to every obstacle and the walls."""
    gaps = [np.full(len(xy), np.inf)]
    moving_index = 0
    for obstacle in world.obstacles:
        if obstacle.motion is None:
            assert obstacle.center is not None
            gaps.append(signed_distance(xy, obstacle, np.asarray(obstacle.center)))
        else:
            centre = traj.moving[:, moving_index]
            gaps.append(signed_distance(xy, obstacle, centre))
            moving_index += 1
    if world.arena.walls:
        half = 0.5 * np.asarray(world.arena.size)
        gaps.append(np.min(half - np.abs(xy), axis=1))
    return gaps


def nearest_robot_gaps(traj: Trajectory, ticks: int = 256) -> np.ndarray:
    """(N,) each robot's smallest centre distance to any other robot over the run, less one
    body radius (the robot term of :func:`clearance`, for all robots at once).

    A k-d tree per tick finds each robot's nearest mates (O(N log N) per tick instead of the
    all-pairs O(N²)); the distance is then computed exactly as :func:`clearance` computes it,
    so the result is the same to the bit. A tick with a non-finite pose gives NaN for every
    robot, as the all-pairs minimum does. The trajectory is read ``ticks`` ticks at a time.
    """
    steps, n = traj.pose.shape[:2]
    best = np.full(n, np.inf)
    if n < 2:
        return best
    k = min(n, 4)  # the robot itself and its three nearest mates (a tie within an ulp is safe)
    rows = np.arange(n)[:, None]
    for start in range(0, steps, ticks):
        block = np.array(traj.pose[start : start + ticks, :, :2])
        for xy in block:
            if not np.isfinite(xy).all():
                best[:] = np.nan
                continue
            _, near = cKDTree(xy).query(xy, k=k)
            dx = xy[:, None, 0] - xy[near, 0]
            dy = xy[:, None, 1] - xy[near, 1]
            gap = np.where(near == rows, np.inf, np.hypot(dx, dy) - EPUCK.body_radius_m)
            np.fmin(best, gap.min(axis=1), out=best, where=~np.isnan(best))
    return best


def formation_error(
    traj: Trajectory, leader: int, follower: int, offset: tuple[float, float]
) -> np.ndarray:
    """Per tick, distance (m) of the follower from its slot ``offset`` in the leader's frame."""
    lead = traj.pose[:, leader]
    x, y = slot_in_world((lead[:, 0], lead[:, 1], lead[:, 2]), offset)
    return np.hypot(traj.pose[:, follower, 0] - x, traj.pose[:, follower, 1] - y)


def _stats(values: np.ndarray) -> dict[str, float]:
    return {"mean": round(float(np.mean(values)), 6), "max": round(float(np.max(values)), 6)}


def robot_metrics(world: WorldSpec, traj: Trajectory, robot: int) -> dict[str, Any]:
    """The results.json entry of one robot (keys that do not apply are omitted)."""
    leader = next((i for i, r in enumerate(world.robots) if r.role == "leader"), None)
    collisions = dict.fromkeys(COLLISION_KINDS, 0)
    for contact in traj.contacts:
        if contact.robot == robot or (contact.kind == "robot" and contact.other == robot):
            collisions[contact.kind] += 1
    lead = None if leader is None else np.asarray(traj.pose[:, leader])
    return _robot_entry(
        world,
        traj,
        robot,
        np.asarray(traj.pose[:, robot]),
        np.asarray(traj.estimate[:, robot, :2]),
        float(np.min(clearance(world, traj, robot))),
        collisions,
        lead,
    )


def all_robot_metrics(world: WorldSpec, traj: Trajectory) -> list[dict[str, Any]]:
    """Every robot's results.json entry (world order), the same as :func:`robot_metrics` for
    each, in time and memory linear in N: the robot term of the clearance comes from
    :func:`nearest_robot_gaps`, contacts are counted in one pass and the trajectory is read
    a block of robots at a time (at most about 64 MB of it in memory)."""
    steps, n = traj.pose.shape[:2]
    leader = next((i for i, r in enumerate(world.robots) if r.role == "leader"), None)
    lead = None if leader is None else np.array(traj.pose[:, leader])
    collisions = [dict.fromkeys(COLLISION_KINDS, 0) for _ in range(n)]
    for contact in traj.contacts:
        collisions[contact.robot][contact.kind] += 1
        if contact.kind == "robot" and contact.other != contact.robot:
            collisions[contact.other][contact.kind] += 1
    mates = nearest_robot_gaps(traj)
    width = max(1, int(64e6 // max(1, steps * 48)))  # pose + estimate: 6 floats per tick
    out = []
    for start in range(0, n, width):
        pose = np.array(traj.pose[:, start : start + width])
        estimate = np.array(traj.estimate[:, start : start + width, :2])
        for b in range(pose.shape[1]):
            robot = start + b
            xy = pose[:, b, :2]
            gaps = np.min(np.vstack(_static_gaps(world, traj, xy)), axis=0)
            nearest = min(float(np.min(gaps)), float(mates[robot]))
            if np.isnan(mates[robot]) or np.isnan(gaps).any():
                nearest = np.nan
            out.append(
                _robot_entry(
                    world,
                    traj,
                    robot,
                    pose[:, b],
                    estimate[:, b],
                    nearest - EPUCK.body_radius_m,
                    collisions[robot],
                    lead,
                )
            )
    return out


def _robot_entry(
    world: WorldSpec,
    traj: Trajectory,
    robot: int,
    pose: np.ndarray,
    estimate: np.ndarray,
    min_clearance: float,
    collisions: dict[str, int],
    lead: np.ndarray | None,
) -> dict[str, Any]:
    """One robot's entry from its (T, 3) true poses and (T, 2) estimates."""
    spec = world.robots[robot]
    xy, yaw = pose[:, :2], pose[:, 2]
    per_metre, curvature = smoothness(xy, yaw)
    out: dict[str, Any] = {"role": spec.role}
    if world.goal is not None:
        distance = np.hypot(*(xy - np.asarray(world.goal.position)).T)
        reached = np.flatnonzero(distance <= world.goal.tolerance)
        out["reached_goal"] = bool(len(reached))
        if len(reached):
            out["time_to_goal_s"] = round(float(traj.t[reached[0]]), 6)
        out["final_goal_distance_m"] = round(float(distance[-1]), 6)
    out["path_length_m"] = round(path_length(xy), 6)
    out["smoothness_rad_per_m"] = round(per_metre, 6)
    out["curvature_integral_per_m"] = round(curvature, 6)
    out["min_clearance_m"] = round(min_clearance, 6)
    out["collisions"] = collisions
    offsets = world.formation.offsets if world.formation else {}
    if spec.name in offsets and lead is not None:
        x, y = slot_in_world((lead[:, 0], lead[:, 1], lead[:, 2]), offsets[spec.name])
        out["formation_error_m"] = _stats(np.hypot(pose[:, 0] - x, pose[:, 1] - y))
    known = ~np.isnan(estimate[:, 0])
    if np.any(known):
        out["localization_error_m"] = _stats(np.hypot(*(estimate[known] - xy[known]).T))
    return out


def team_metrics(
    world: WorldSpec, traj: Trajectory, robots: dict[str, dict[str, Any]]
) -> dict[str, Any]:
    """Team success (per the world's stop rule), time to goal and collisions (each once)."""
    collisions = dict.fromkeys(COLLISION_KINDS, 0)
    for contact in traj.contacts:
        collisions[contact.kind] += 1
    team: dict[str, Any] = {"collisions": collisions, **swarm_metrics(world, traj)}
    if world.goal is None:
        team["success"] = None  # no goal, no mission to succeed at: always present, null here
        return team
    leaders = [n for n, e in robots.items() if e["role"] == "leader"]
    deciders = leaders if world.sim.stop == "leader_at_goal" and leaders else list(robots)
    if world.sim.stop == "any_at_goal":  # the first robot there (an elected leader) decides
        arrived = [e["time_to_goal_s"] for e in robots.values() if e["reached_goal"]]
        team["success"] = bool(arrived)
        if arrived:
            team["time_to_goal_s"] = min(arrived)
        return team
    team["success"] = all(robots[n]["reached_goal"] for n in deciders)
    if team["success"]:
        team["time_to_goal_s"] = max(robots[n]["time_to_goal_s"] for n in deciders)
    return team
