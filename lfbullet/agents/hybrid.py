"""``hybrid_formation``: leader-following combined with potential fields, a virtual leader when
the leader fails, and (optionally) online PSO of the robot's own parameters (docs/hybrid.md).

Every robot of the team runs this stack. The robot nearest the goal leads
(:class:`~lfbullet.agents.team_radio.TeamRadio`); ``strategy`` chooses how the team moves:

- ``leader_following``: the leader drives by the potential field to the goal; followers run the
  offset-point law (:mod:`lfbullet.control.offset_point`, gains a1, a2) on the radioed leader
  state and nothing else — no avoidance, no failure detection;
- ``potential_field``: every robot drives by the potential field to its own slot at the goal
  (the leader's slot is the goal itself); no leader-following law;
- ``hybrid``: the leader-following law with the saturated repulsion of the robot's own ring
  (:func:`~lfbullet.planning.potential.saturated_repulsion`) and of its mates' radioed
  positions added to the steered point's velocity; followers may drive ``speedup`` faster near
  obstacles and when the leader turns (corners); a failed leader is replaced by a virtual
  leader, then by a newly elected one. The leader slows while its followers lag (formation
  feedback, ``wait_gain``).

The leader drives towards F = attraction + vortex(repulsion) (:mod:`lfbullet.planning.potential`)
with speed ∝ cos²(heading error). Pose comes from the role's estimator; the leader's state,
slots and team mates come from the radio only.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from lfbullet.agents.base import Agent, AgentContext
from lfbullet.agents.body_detour import BodyDetour
from lfbullet.agents.formation_follower import MATE_RADIUS_M
from lfbullet.agents.hybrid_params import HybridParams
from lfbullet.agents.online_pso import OnlineTuner, TunedGains
from lfbullet.agents.reform import Reform
from lfbullet.agents.route_planner import front_range
from lfbullet.agents.team_radio import TeamRadio
from lfbullet.agents.team_state import Reference, carried
from lfbullet.control.barrier import barrier_rows, closest_feasible, limit_rows
from lfbullet.control.offset_point import (
    heading,
    offset_point_rates,
    slot_target,
)
from lfbullet.control.wheels import twist_to_wheels
from lfbullet.core.registry import register_stack
from lfbullet.core.se2 import rotate, slot_in_world
from lfbullet.core.types import AgentOutput, Observation, Pose2D, Twist, wrap_angle
from lfbullet.perception.mates import without_mates
from lfbullet.planning.potential import (
    attraction,
    repulsion_from_points,
    saturated_repulsion,
    with_vortex,
)

STANDING = 0.25  # a leader slowed below this share of its speed (waiting) is not held


@register_stack(
    "hybrid_formation",
    HybridParams,
    doc="every robot: elected leader, offset-point law + saturated potential field, virtual "
    "leader on failure, optional online PSO",
    broadcasts=True,
)
class HybridFormation(Agent):
    def __init__(self, context: AgentContext, params: HybridParams) -> None:
        super().__init__(context, params)
        if context.goal is None:
            raise ValueError("hybrid_formation needs a goal")
        self.estimator = context.new_estimator()
        slot = context.formation_offset or (0.0, 0.0)
        self.reform = Reform(context.name, slot, params.reassign and params.strategy == "hybrid")
        detect = params.team.detect_failures and params.strategy != "leader_following"
        self.team = TeamRadio(
            context.name,
            context.goal,
            replace(params.team, detect_failures=detect),
            context.control_dt,
            params.max_turn_rate,
            params.heading_gain,
            context.goal_tolerance,
        )
        self.gains = TunedGains(
            params.speed_mps, params.potential.repulsion_gain, params.law.a1, params.law.a2
        )
        self.tuner = OnlineTuner(params, context, self.gains) if params.pso.enabled else None
        self._repulse = np.zeros(2)  # robot frame
        self._front = math.inf
        self._near = 0.0
        self._points = np.zeros((0, 2))
        self._side = np.zeros(2)  # world-frame side the field's vortex last turned to
        self._last_u = np.zeros(2)  # the offset point's last commanded velocity (barrier)
        self._bodies = np.zeros((0, 2))  # stalled mates' radioed positions (obstacles)
        self.detour = BodyDetour(params, context.geometry.body_radius_m, self.team)

    # -- sensing -------------------------------------------------------------------------
    def _sense(self, obs: Observation, pose: Pose2D) -> None:
        """Ring repulsion (alive mates' hits removed: a failed mate's body stays in view) and
        the hit points, world frame; the stalled mates' radioed positions."""
        bodies = [(m.pose.x, m.pose.y) for m in self.team.stalled().values()]
        self._bodies = np.array(bodies, dtype=float).reshape(-1, 2)
        if obs.ring is None:
            return
        mates = [(m.pose.x, m.pose.y) for m in self.team.alive().values()]
        scan = without_mates(obs.ring, pose, mates, MATE_RADIUS_M)
        field = replace(self.params.potential, repulsion_gain=self.gains.repulsion_gain)
        self._repulse = saturated_repulsion(scan, field)
        self._front = front_range(scan)
        lt, lx = field.influence_m, field.min_distance_m
        nearest = float(np.min(scan.ranges[scan.hits])) if np.any(scan.hits) else math.inf
        self._near = min(1.0, max(0.0, (lt - nearest) / (lt - lx)))
        reach = scan.origin_radius_m + scan.ranges[scan.hits]
        bearing = scan.angles[scan.hits] + pose.yaw
        self._points = np.column_stack(
            [pose.x + reach * np.cos(bearing), pose.y + reach * np.sin(bearing)]
        )

    @property
    def slot(self) -> tuple[float, float]:
        """This robot's slot now (its own, or the one a re-forming leader gave it)."""
        return self.reform.slot

    def _mates_push(self, pose: Pose2D) -> np.ndarray:
        """World-frame repulsion of the alive mates' radioed positions (robot–robot spacing)."""
        mates = np.array([(m.pose.x, m.pose.y) for m in self.team.alive().values()]).reshape(-1, 2)
        field = replace(self.params.potential, repulsion_gain=self.gains.repulsion_gain)
        force, _ = repulsion_from_points(pose.xy, mates, self.context.geometry.body_radius_m, field)
        return force

    def _vortex(self, pose: Pose2D, push: np.ndarray, toward: np.ndarray) -> np.ndarray:
        """The repulsion ``push`` with a share turned sideways (world frame), to the side of
        ``toward`` — biased, while the ring repels, to the side it turned when the obstacle was
        met, so that an obstacle met head-on, or a slot across an obstacle, is gone round one
        way instead of swapping sides each tick (the local minimum of potential fields). The
        side comes from the ring's repulsion (mates are always near) and is forgotten in the
        clear."""
        ring = self._world(pose, self._repulse)
        if not np.any(ring):
            self._side = np.zeros(2)
        toward = toward + 0.5 * float(np.hypot(*toward)) * self._side
        if np.any(ring):
            tangent = np.array([-ring[1], ring[0]])
            tangent *= np.sign(tangent @ toward) or 1.0
            self._side = tangent / float(np.hypot(*tangent))
        return with_vortex(push, toward, self.params.vortex_share)

    def _world(self, pose: Pose2D, v: np.ndarray) -> np.ndarray:
        return np.array(rotate(pose.yaw, v[0], v[1]))

    # -- tick ----------------------------------------------------------------------------
    def tick(self, obs: Observation) -> AgentOutput:
        p = self.params
        pose = self.estimator.update(obs)
        self.team.hear(obs.inbox, obs.t)
        self.team.update(obs.t)
        self.reform.update(self.team, pose)
        self._sense(obs, pose)
        self.detour.see(self._bodies, self._points)
        reference = self.team.reference(obs.t)
        iterations = 0
        if self.tuner is not None:
            iterations = self.tuner.step(obs.t, pose, reference, self._points, self.team, self.slot)
        if self.team.leader is None and reference is None:
            twist, mode = Twist(0.0, 0.0), "elect"
        elif p.strategy == "potential_field":
            twist, mode = self._field(pose, self._field_target(reference)), "field"
        elif reference is None:
            twist, mode = self._lead(pose, obs.t), "lead"
        else:
            twist, mode = self._follow(pose, reference, obs.t), reference.kind
            mode = "follow" if mode == "leader" else mode
            if self.detour.active:
                mode = "detour"
        if twist.v == 0.0 and twist.omega == 0.0 and mode in ("lead", "field"):
            # Stopped at its target — for a leader only if that is the goal: a leader that
            # reached a waypoint round a stalled body, or that the barrier holds, still leads
            # (it flickered lead / at_goal, dozens of mode changes).
            goal = self.context.goal
            assert goal is not None
            near = math.hypot(goal[0] - pose.x, goal[1] - pose.y) <= self.context.goal_tolerance
            mode = "at_goal" if mode == "field" or near else mode
        broadcast = self.team.broadcast(
            pose, twist, self.slot, self.gains.speed_mps, obs.t, self.reform.assigned
        )
        self._last_u = _point_velocity(pose, twist, p.law.d_m)
        command = twist_to_wheels(twist, self.context.geometry)
        stats = {"iterations": iterations} if iterations else {}
        warnings = self.team.radio.take()
        return AgentOutput(command, broadcast, mode, pose, stats=stats, warnings=warnings)

    def _field_target(self, reference: Reference | None) -> tuple[float, float]:
        """The goal for the leader; for the others their slot at the goal (formation facing
        the way from the reference to the goal)."""
        goal = self.context.goal
        assert goal is not None
        if reference is None:
            return goal
        yaw = math.atan2(goal[1] - reference.pose.y, goal[0] - reference.pose.x)
        return slot_in_world((goal[0], goal[1], yaw), self.slot, reference.slot)

    def _field(self, pose: Pose2D, target: tuple[float, float], wait: float = 1.0) -> Twist:
        """Drive along F = attraction + vortex(repulsion) (world frame); stop at the target."""
        p = self.params
        dx, dy = target[0] - pose.x, target[1] - pose.y
        distance = math.hypot(dx, dy)
        if distance <= 0.5 * self.context.goal_tolerance:
            return Twist(0.0, 0.0)
        pull = attraction(np.array([dx, dy]), p.potential)
        push = self._world(pose, self._repulse) + self._mates_push(pose)
        force = pull + self._vortex(pose, push, pull)
        error = wrap_angle(math.atan2(force[1], force[0]) - pose.yaw)
        clear = max(0.0, min(1.0, (self._front - p.stop_m) / (p.slow_m - p.stop_m)))
        speed = self.gains.speed_mps * max(0.0, math.cos(error)) ** 2 * clear * wait
        omega = max(-p.max_turn_rate, min(p.max_turn_rate, p.heading_gain * error))
        return Twist(min(speed, distance), omega)

    def _lead(self, pose: Pose2D, t: float) -> Twist:
        """The leader: field driving to the goal, slowed while the followers lag (hybrid)."""
        goal = self.context.goal
        assert goal is not None
        if self.params.strategy != "hybrid":
            return self._field(pose, goal)
        mates = list(self.team.alive().values())
        offs = np.array([m.pose.xy - np.asarray(_slot_of(pose, self.slot, m.slot)) for m in mates])
        offs = offs.reshape(-1, 2)
        lag = float(np.mean(np.hypot(*offs.T))) if len(offs) else 0.0
        wait = max(0.5, 1.0 / (1.0 + self.params.wait_gain * lag))
        if len(offs) and t - self.team.took_over_t < self.params.reform_s:
            # Just took over: wait for the followers to re-form round the new leader (one may
            # be going round the stopped body) before leading them on — the slots of a leader
            # that drives on run away from a follower held up.
            worst = float(np.max(np.hypot(*offs.T)))
            wait = min(wait, max(0.0, 1.0 - worst / self.params.reform_m))
        if self.team.holding(t):  # a follower gone silent: stand until it is heard (hold_s)
            wait = 0.0
        target = goal
        if self.params.detour and not self.team.counted_failed():
            standing = wait < STANDING
            target = self.detour.leader_target(pose, t, goal, self.context.goal_tolerance, standing)
        twist = self._field(pose, target, wait)
        return self._safe(pose, twist.v, twist.omega, self.gains.speed_mps, t)

    def _follow(self, pose: Pose2D, ref: Reference, t: float) -> Twist:
        """The offset-point law on the reference (+ field and speed-up in the hybrid)."""
        p = self.params
        offset = np.array([self.slot[0] - ref.slot[0], self.slot[1] - ref.slot[1]])
        d = p.law.d_m
        target, velocity = slot_target(
            ref.pose.xy, ref.pose.yaw, ref.twist.v, ref.twist.omega, offset, d
        )
        extra = None
        limit = p.follower_speed_mps
        if p.strategy == "hybrid" and p.detour and not self.team.counted_failed():
            waiting = self.team.holding(t)
            target, velocity = self.detour.follower_target(pose, target, velocity, t, waiting)
        if p.strategy == "hybrid":
            push = self._world(pose, self._repulse) + self._mates_push(pose)
            point = pose.xy + d * np.array([math.cos(pose.yaw), math.sin(pose.yaw)])
            # Round an obstacle on the side of the reference (the way it went is free; the slot
            # may lie inside the obstacle).
            extra = p.avoid_gain * self._vortex(pose, push, ref.pose.xy - point)
            corner = min(1.0, abs(ref.twist.omega) / p.corner_rate)
            limit *= 1.0 + p.speedup * max(self._near, corner)
        v, omega = offset_point_rates(
            pose.xy,
            pose.yaw,
            target,
            velocity,
            self.gains.a1,
            self.gains.a2,
            d,
            extra,
            p.max_correction_mps,
        )
        if p.strategy == "hybrid":
            return self._safe(pose, float(v), float(omega), limit, t)
        v = max(-limit, min(limit, float(v)))
        omega = max(-p.max_turn_rate, min(p.max_turn_rate, float(omega)))
        return Twist(v, omega)

    def _safe(self, pose: Pose2D, v: float, omega: float, max_v: float, t: float) -> Twist:
        """(v, ω) through the barrier certificates on the offset point
        (:mod:`lfbullet.control.barrier`): the ring's hit points (a failed leader's body among
        them) with all the duty, the alive mates' radioed offset points (carried over the radio
        latency) with half around the pair's mean velocity; the limits are constraints too."""
        p, barrier = self.params, self.params.barrier
        if not barrier.enabled:
            return Twist(
                max(-max_v, min(max_v, v)), max(-p.max_turn_rate, min(p.max_turn_rate, omega))
            )
        d, r = p.law.d_m, self.context.geometry.body_radius_m
        point = pose.xy + d * heading(np.array(pose.yaw))
        timeout = self.team.params.timeout_s
        mates = [
            (carried(m.pose, m.twist, min(max(0.0, t - m.heard_t), timeout)), m.twist)
            for m in self.team.alive().values()
        ]
        mate_points = np.array([_point(m, d) for m, _ in mates]).reshape(-1, 2)
        mate_velocities = np.array([_point_velocity(m, w, d) for m, w in mates]).reshape(-1, 2)
        mean = 0.5 * (self._last_u + mate_velocities)
        a, b = limit_rows(pose.yaw, d, max_v, p.max_turn_rate)
        rows = [(a, b)]
        for others, clearance, share, velocity in (
            (self._points, r + d + barrier.margin_m, 1.0, np.zeros_like(self._points)),
            (self._bodies, 2.0 * r + d + barrier.margin_m, 1.0, np.zeros_like(self._bodies)),
            (mate_points, 2.0 * (r + d) + barrier.margin_m, 0.5, mean.reshape(-1, 2)),
        ):
            near = np.hypot(*(others - point).T) < clearance + barrier.reach_m
            rows.append(
                barrier_rows(point, others[near], clearance, barrier.rate, share, velocity[near])
            )
        nominal = _point_velocity(pose, Twist(v, omega), d)
        a = np.vstack([row[0] for row in rows])
        u = closest_feasible(nominal, a, np.concatenate([row[1] for row in rows]))
        e = heading(np.array(pose.yaw))
        return Twist(float(e @ u), float(e[0] * u[1] - e[1] * u[0]) / d)


def _point(pose: Pose2D, d: float) -> tuple[float, float]:
    """The offset point d ahead of the axle of a robot at ``pose``."""
    return pose.x + d * math.cos(pose.yaw), pose.y + d * math.sin(pose.yaw)


def _point_velocity(pose: Pose2D, twist: Twist, d: float) -> np.ndarray:
    """The offset point's velocity u = v e + ω d e⊥ of a robot at ``pose`` driving ``twist``."""
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    return np.array([twist.v * c - twist.omega * d * s, twist.v * s + twist.omega * d * c])


def _slot_of(leader: Pose2D, leader_slot, slot) -> tuple[float, float]:  # noqa: ANN001
    """Where the robot of ``slot`` belongs, given the leader's pose and slot."""
    return slot_in_world(leader, slot, leader_slot)
