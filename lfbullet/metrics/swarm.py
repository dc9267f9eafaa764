"""Swarm metrics of a recorded run: the flocking and formation performance of each team.

The EPFL Distributed Intelligent Systems course defines them (and the seed group reports them,
e.g. its Table I); N robots at x_k with headings ψ_k, centroid x̄, control period Δt and the
e-puck's top speed v_max = 6.28 rad/s × 0.0205 m = 0.1287 m/s (the team's ``metric_v_max_mps``):

Flocking (target distance D between mates, below 1 m):

    o(t) = 1 − (2 / (N(N−1))) Σ_{k<j} |wrap(ψ_k − ψ_j)| / π
    d(t) = [1 + (1/N) Σ_k ||x_k − x̄||]⁻¹ · (2 / (N(N−1))) Σ_{k<j} m(||x_k − x_j||)
    m(r) = min(r / D, 1 / (1 − D + r)²)
    v(t) = ||x̄(t) − x̄(t−Δt)|| / (v_max Δt)
    flocking(t) = o · d · v

Formation (leader L, follower k's slot g_k relative to the leader in the world frame):

    d(t) = [1 + (1/N) Σ_k ||(x_k − x_L) − g_k||]⁻¹,   v(t) as above
    formation(t) = d · v

Each is reported per tick and as its time average (ticks 1 … T−1: v needs the previous tick).
Formation teams also report whether the leader reached its goal, each follower's final distance
from its place and the followers left behind (farther than twice their target range, the
distance from their slot to the nearest other slot of the team).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from lfbullet.core.robot_model import EPUCK
from lfbullet.core.types import wrap_angles
from lfbullet.simulation.recorder import Trajectory
from lfbullet.world.spec import WorldSpec
from lfbullet.world.team_spec import TeamSpec
from lfbullet.world.teams import team_goal, team_members, team_slot

V_MAX_MPS = EPUCK.max_speed_mps


@dataclass(frozen=True)
class SwarmSeries:
    """One team's metric per tick (ticks 1 … T−1) and its terms."""

    t: np.ndarray
    value: np.ndarray
    terms: dict[str, np.ndarray]


def _pairs(n: int) -> tuple[np.ndarray, np.ndarray]:
    return np.triu_indices(n, k=1)


def _velocity_term(xy: np.ndarray, t: np.ndarray, v_max: float) -> np.ndarray:
    centroid = xy.mean(axis=1)
    step = np.hypot(*np.diff(centroid, axis=0).T)
    dt = np.diff(t)  # 0 only for the end record of a run interrupted mid-tick: no motion then
    return np.divide(step, v_max * dt, out=np.zeros_like(step), where=dt > 0)


def _cohesion_term(xy: np.ndarray) -> np.ndarray:
    spread = np.hypot(*(xy - xy.mean(axis=1, keepdims=True)).transpose(2, 0, 1)).mean(axis=1)
    return 1.0 / (1.0 + spread)


def flocking_series(
    t: np.ndarray, xy: np.ndarray, yaw: np.ndarray, spacing: float, v_max: float = V_MAX_MPS
) -> SwarmSeries:
    """Flocking metric of N robots: ``xy`` (T, N, 2), ``yaw`` (T, N), target spacing D (m)."""
    i, j = _pairs(xy.shape[1])
    orientation = 1.0 - np.mean(np.abs(wrap_angles(yaw[:, i] - yaw[:, j])), axis=1) / np.pi
    gap = np.hypot(*(xy[:, i] - xy[:, j]).transpose(2, 0, 1))
    spacing_term = np.mean(np.minimum(gap / spacing, 1.0 / (1.0 - spacing + gap) ** 2), axis=1)
    distance = _cohesion_term(xy) * spacing_term
    velocity = _velocity_term(xy, t, v_max)
    o, d = orientation[1:], distance[1:]
    return SwarmSeries(
        t[1:], o * d * velocity, {"orientation": o, "distance": d, "velocity": velocity}
    )


def formation_series(
    t: np.ndarray, xy: np.ndarray, leader: int, slots: np.ndarray, v_max: float = V_MAX_MPS
) -> SwarmSeries:
    """Formation metric: ``xy`` (T, N, 2), the leader's index, slots (N, 2) (leader's zero)."""
    offset = xy - xy[:, leader : leader + 1]
    error = np.hypot(*(offset - slots[None]).transpose(2, 0, 1)).mean(axis=1)
    distance = 1.0 / (1.0 + error)
    velocity = _velocity_term(xy, t, v_max)
    d = distance[1:]
    return SwarmSeries(t[1:], d * velocity, {"distance": d, "velocity": velocity})


def team_series(world: WorldSpec, traj: Trajectory, team: TeamSpec) -> SwarmSeries:
    """The team's formation metric (it has a leader) or flocking metric (a flock)."""
    index = {r.name: i for i, r in enumerate(world.robots)}
    members = [index[m] for m in team_members(team)]
    xy = traj.pose[:, members, :2]
    v_max = team.metric_v_max_mps
    if team.leader is None:
        return flocking_series(traj.t, xy, traj.pose[:, members, 2], team.flock_spacing_m, v_max)
    slots = np.array([team_slot(team, m) for m in team_members(team)], dtype=float)
    return formation_series(traj.t, xy, 0, slots, v_max)


def _rounded(value: float) -> float:
    return round(float(value), 6)


def _formation_outcome(world: WorldSpec, traj: Trajectory, team: TeamSpec) -> dict[str, Any]:
    """Leader at its goal; each follower's final distance from its place; who is left behind."""
    index = {r.name: i for i, r in enumerate(world.robots)}
    names = team_members(team)
    slots = {m: np.array(team_slot(team, m), dtype=float) for m in names}
    final = {m: traj.pose[-1, index[m], :2] for m in names}
    out: dict[str, Any] = {}
    goal, tolerance = team_goal(world, team)
    if goal is not None:
        lead = traj.pose[:, index[names[0]], :2]
        out["leader_reached_goal"] = bool(np.any(np.hypot(*(lead - goal).T) <= tolerance))
    errors, behind = {}, []
    for m in names[1:]:
        error = float(np.hypot(*(final[m] - final[names[0]] - slots[m])))
        target = min(float(np.hypot(*(slots[m] - slots[o]))) for o in names if o != m)
        errors[m] = _rounded(error)
        if error > 2.0 * target:
            behind.append(m)
    out["final_place_error_m"] = errors
    out["left_behind"] = behind
    return out


def _robot_contacts(world: WorldSpec, traj: Trajectory, team: TeamSpec) -> int:
    index = {r.name: i for i, r in enumerate(world.robots)}
    members = {index[m] for m in team_members(team)}
    return sum(1 for c in traj.contacts if c.kind == "robot" and c.robot in members)


def swarm_metrics(world: WorldSpec, traj: Trajectory) -> dict[str, dict[str, Any]]:
    """results.json ``team`` entries: ``formation`` and ``flocking``, each keyed by team name."""
    teams = world.formation.teams if world.formation else ()
    out: dict[str, dict[str, Any]] = {}
    if len(traj.t) < 2:
        return out
    for team in teams:
        series = team_series(world, traj, team)
        entry: dict[str, Any] = {
            "mean": _rounded(np.mean(series.value)),
            "terms_mean": {k: _rounded(np.mean(v)) for k, v in series.terms.items()},
            "robot_contacts": _robot_contacts(world, traj, team),
        }
        kind = "flocking" if team.leader is None else "formation"
        if kind == "formation":
            entry.update(_formation_outcome(world, traj, team))
        out.setdefault(kind, {})[team.name] = entry
    return out
