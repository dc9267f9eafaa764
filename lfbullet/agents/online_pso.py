"""Online PSO of a hybrid-formation robot's own parameters over a receding horizon.

Each robot tunes, on board and while it drives, the parameters of its current role:

- leading: cruise speed and the repulsion constant D (how fast, how wide round obstacles);
- following: the offset-point gains a1, a2 (how hard it closes on its slot).

A particle is one parameter set; its fitness is the hybrid-formation paper's (docs/hybrid.md)

    fitness = l_dn + w_rr · l_rrn + w_ro · l_ron

predicted from the robot's own sensed state only: l_dn the control steps it would take (the
rollout's steps to the goal — or, following, off its slot — plus the rest at full speed),
l_rrn / l_ron the rollout steps spent overlapping a mate (radioed positions, carried on at their
radioed twist) / a ring hit point. The rollout runs the stack's own laws for every particle at
once (a few numpy arrays of particles × points). Like the route planner, the swarm runs a fixed
``iterations_per_tick`` with preallocated arrays; every ``replan_s`` the horizon recedes: the
personal bests are re-evaluated on the new state. The swarm update is the constriction PSO,
v ← w v + K1 l1 (pb − p) + K2 l2 (gb − p) with w = χ, K = χ c (Clerc & Kennedy 2002).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from lfbullet.agents.base import AgentContext
from lfbullet.agents.team_radio import TeamRadio
from lfbullet.agents.team_state import Reference
from lfbullet.control.offset_point import offset_point_rates, slot_target
from lfbullet.core.schema import spec_field
from lfbullet.core.types import Pose2D, wrap_angles
from lfbullet.planning.potential import repulsion_from_points, with_vortex
from lfbullet.pso.swarm import Swarm
from lfbullet.pso.variants import Constriction


@dataclass(frozen=True)
class OnlinePsoParams:
    enabled: bool = spec_field(False, doc="tune the robot's own parameters online by PSO")
    particles: int = spec_field(6, doc="particles per swarm", ge=2)
    iterations_per_tick: int = spec_field(1, doc="swarm iterations per control tick", ge=1)
    horizon_s: float = spec_field(1.5, doc="prediction horizon", unit="s", gt=0.0)
    rollout_dt_s: float = spec_field(0.25, doc="time step of the prediction", unit="s", gt=0.0)
    replan_s: float = spec_field(
        0.5, doc="the horizon recedes (bests re-evaluated) this often", unit="s", gt=0.0
    )
    spread: float = spec_field(
        0.5, doc="search box: the configured value × [1 − spread, 1 + spread]", gt=0.0, le=0.9
    )
    robot_weight: float = spec_field(20.0, doc="w_rr: steps per predicted robot contact", ge=0.0)
    obstacle_weight: float = spec_field(
        20.0, doc="w_ro: steps per predicted obstacle contact", ge=0.0
    )
    slot_tolerance_m: float = spec_field(
        0.03,
        doc="following: a step counts while farther than this from the slot",
        unit="m",
        gt=0.0,
    )


@dataclass
class TunedGains:
    """The parameters the stack drives with now (the tuner overwrites them)."""

    speed_mps: float
    repulsion_gain: float
    a1: float
    a2: float


class OnlineTuner:
    """Two small swarms (leading: speed, D; following: a1, a2) driven one budget per tick."""

    def __init__(self, stack: Any, context: AgentContext, gains: TunedGains) -> None:
        """``stack``: the hybrid stack's HybridParams (lfbullet.agents.hybrid, which imports
        this module, so the type is not named here)."""
        self.params, self.stack, self.context, self.gains = stack.pso, stack, context, gains
        start = {
            "lead": np.array([gains.speed_mps, gains.repulsion_gain]),
            "follow": np.array([gains.a1, gains.a2]),
        }
        lo, hi = 1.0 - self.params.spread, 1.0 + self.params.spread
        self._swarms = {
            role: Swarm(Constriction(), lo * x, hi * x, self.params.particles, context.rng)
            for role, x in start.items()
        }
        self._next_replan = 0.0

    def step(
        self,
        t: float,
        pose: Pose2D,
        reference: Reference | None,
        points: np.ndarray,
        team: TeamRadio,
        slot: tuple[float, float],
    ) -> int:
        """Run this tick's iterations for the current role and apply the best; iterations run."""
        role = "lead" if reference is None else "follow"
        swarm = self._swarms[role]
        if t + 1e-9 >= self._next_replan:
            swarm.notify_change()
            self._next_replan = t + self.params.replan_s
        mates = np.array(
            [(m.pose.x, m.pose.y, m.pose.yaw, m.twist.v) for m in team.alive().values()]
        ).reshape(-1, 4)
        for _ in range(self.params.iterations_per_tick):
            x = swarm.ask()
            if reference is None:
                swarm.tell(self._lead_fitness(x, pose, points, mates))
            else:
                swarm.tell(self._follow_fitness(x, pose, reference, slot, points, mates))
        best = swarm.gbest
        if role == "lead":
            self.gains.speed_mps, self.gains.repulsion_gain = float(best[0]), float(best[1])
        else:
            self.gains.a1, self.gains.a2 = float(best[0]), float(best[1])
        return self.params.iterations_per_tick

    # -- rollouts ------------------------------------------------------------------------
    def _steps(self) -> tuple[int, float]:
        n = max(1, int(math.ceil(self.params.horizon_s / self.params.rollout_dt_s)))
        return n, self.params.horizon_s / n

    def _contacts(
        self, xy: np.ndarray, points: np.ndarray, mates: np.ndarray, k: float, dt: float
    ) -> tuple[np.ndarray, np.ndarray]:
        """Per particle: overlapping an obstacle point, overlapping a mate (at time k·dt)."""
        r = self.context.geometry.body_radius_m
        if len(points):
            gap = np.min(np.hypot(*(xy[:, None, :] - points[None]).transpose(2, 0, 1)), axis=1)
            hit_obstacle = gap < r
        else:
            hit_obstacle = np.zeros(len(xy), dtype=bool)
        if len(mates):
            ahead = mates[:, :2] + (k * dt * mates[:, 3])[:, None] * np.column_stack(
                [np.cos(mates[:, 2]), np.sin(mates[:, 2])]
            )
            near = np.min(np.hypot(*(xy[:, None, :] - ahead[None]).transpose(2, 0, 1)), axis=1)
            hit_mate = near < 2.0 * r
        else:
            hit_mate = np.zeros(len(xy), dtype=bool)
        return hit_obstacle, hit_mate

    def _score(self, steps: np.ndarray, ro: np.ndarray, rr: np.ndarray) -> np.ndarray:
        p = self.params
        return steps + p.robot_weight * rr + p.obstacle_weight * ro

    def _lead_fitness(
        self, x: np.ndarray, pose: Pose2D, points: np.ndarray, mates: np.ndarray
    ) -> np.ndarray:
        """Leading: the field-driving rollout to the goal for each (speed, D)."""
        stack = self.stack
        n_steps, dt = self._steps()
        speed, gain = x[:, 0], x[:, 1]
        goal = np.asarray(self.context.goal, dtype=float)
        xy = np.tile(pose.xy, (len(x), 1))
        yaw = np.full(len(x), pose.yaw)
        field = stack.potential
        unit = replace(field, repulsion_gain=1.0)  # each particle scales it by its own D
        done = np.full(len(x), np.nan)
        ro = np.zeros(len(x))
        rr = np.zeros(len(x))
        tolerance = 0.5 * self.context.goal_tolerance
        for k in range(n_steps):
            to_goal = goal - xy
            distance = np.hypot(to_goal[:, 0], to_goal[:, 1])
            arrived = distance <= tolerance
            done = np.where(np.isnan(done) & arrived, k, done)
            scale = np.where(
                distance > field.attraction_cap_m,
                field.attraction_cap_m / np.maximum(distance, 1e-9),
                1.0,
            )
            pull = field.attraction_gain * scale[:, None] * to_goal
            push, _ = repulsion_from_points(xy, points, self.context.geometry.body_radius_m, unit)
            push = gain[:, None] * push
            force = pull + with_vortex(push, pull, stack.vortex_share)
            error = wrap_angles(np.arctan2(force[:, 1], force[:, 0]) - yaw)
            v = np.where(arrived, 0.0, speed * np.maximum(0.0, np.cos(error)) ** 2)
            omega = np.clip(stack.heading_gain * error, -stack.max_turn_rate, stack.max_turn_rate)
            yaw = yaw + omega * dt
            xy = xy + (v * dt)[:, None] * np.column_stack([np.cos(yaw), np.sin(yaw)])
            hit_o, hit_m = self._contacts(xy, points, mates, k + 1, dt)
            ro += hit_o
            rr += hit_m
        rest = np.hypot(*(goal - xy).T) / np.maximum(speed, 1e-9)
        seconds = np.where(np.isnan(done), n_steps * dt + rest, done * dt)
        return self._score(seconds / self.context.control_dt, ro, rr)

    def _follow_fitness(
        self,
        x: np.ndarray,
        pose: Pose2D,
        ref: Reference,
        slot: tuple[float, float],
        points: np.ndarray,
        mates: np.ndarray,
    ) -> np.ndarray:
        """Following: the offset-point rollout on the reference carried on at its twist."""
        stack = self.stack
        n_steps, dt = self._steps()
        a1, a2 = x[:, 0], x[:, 1]
        offset = np.array([slot[0] - ref.slot[0], slot[1] - ref.slot[1]])
        d = stack.law.d_m
        xy = np.tile(pose.xy, (len(x), 1))
        yaw = np.full(len(x), pose.yaw)
        rx, ry, ryaw = ref.pose.x, ref.pose.y, ref.pose.yaw
        field = stack.potential
        off_slot = np.zeros(len(x))
        ro = np.zeros(len(x))
        rr = np.zeros(len(x))
        limit = stack.follower_speed_mps * (1.0 + stack.speedup)
        for k in range(n_steps):
            target, velocity = slot_target(
                np.array([rx, ry]), ryaw, ref.twist.v, ref.twist.omega, offset, d
            )
            push, _ = repulsion_from_points(xy, points, self.context.geometry.body_radius_m, field)
            point = xy + d * np.column_stack([np.cos(yaw), np.sin(yaw)])
            push = with_vortex(push, target - point, stack.vortex_share)
            v, omega = offset_point_rates(
                xy, yaw, target, velocity, a1, a2, d, stack.avoid_gain * push
            )
            v = np.clip(v, -limit, limit)
            omega = np.clip(omega, -stack.max_turn_rate, stack.max_turn_rate)
            yaw = yaw + omega * dt
            xy = xy + (v * dt)[:, None] * np.column_stack([np.cos(yaw), np.sin(yaw)])
            ryaw += ref.twist.omega * dt
            rx += ref.twist.v * dt * math.cos(ryaw)
            ry += ref.twist.v * dt * math.sin(ryaw)
            error = np.hypot(*(xy + d * np.column_stack([np.cos(yaw), np.sin(yaw)]) - target).T)
            off_slot += error > self.params.slot_tolerance_m
            hit_o, hit_m = self._contacts(xy, points, mates, k + 1, dt)
            ro += hit_o
            rr += hit_m
        rest = error / max(limit, 1e-9)
        seconds = off_slot * dt + rest
        return self._score(seconds / self.context.control_dt, ro, rr)
