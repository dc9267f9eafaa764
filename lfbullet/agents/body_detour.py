"""A hybrid robot's way round a stalled team mate's body (Kamon, Rivlin & Rimon 1998,
"TangentBug: a range-sensor-based navigation algorithm", Int. J. Robotics Research 17(9)): slots
shifted off the body, a tangent step round it when it lies across the way, an orbit about it
when it holds the robot still for ``stuck_s``, a waypoint beside whatever else holds it.

The :class:`~lfbullet.agents.hybrid.HybridFormation` agent owns one; it hands over each tick's
stalled bodies (radioed positions) and ring hit points (world frame) through :meth:`see`.
"""

from __future__ import annotations

import math

import numpy as np

from lfbullet.agents.hybrid_params import HybridParams
from lfbullet.agents.team_radio import TeamRadio
from lfbullet.control.offset_point import heading
from lfbullet.core.types import Pose2D


class BodyDetour:
    """The detour state of one robot: its recent track, the waypoint it drives to, the orbit
    or tangent step it is taking round a body and where it was held before."""

    def __init__(self, params: HybridParams, body_radius_m: float, team: TeamRadio) -> None:
        self.params = params
        self.body_radius_m = body_radius_m
        self.team = team
        self.bodies = np.zeros((0, 2))  # stalled mates' radioed positions (obstacles)
        self.points = np.zeros((0, 2))  # this tick's ring hits, world frame
        self._track: list[tuple[float, float, float]] = []  # (t, x, y) over stuck_s
        self._detour: tuple[np.ndarray, float] | None = None  # (waypoint, until t)
        self._orbit: tuple[np.ndarray, float, float] | None = None  # (body, side, angle left)
        self._round: tuple[np.ndarray, float] | None = None  # (body, side) being gone round
        # (body, bearing, way round) where it was held going round a stalled body
        self._held_at: list[tuple[np.ndarray, float, float]] = []

    def see(self, bodies: np.ndarray, points: np.ndarray) -> None:
        """This tick's stalled bodies and ring hit points."""
        self.bodies, self.points = bodies, points

    @property
    def active(self) -> bool:
        """True while the robot drives to a detour waypoint."""
        return self._detour is not None

    def leader_target(
        self,
        pose: Pose2D,
        t: float,
        goal: tuple[float, float],
        goal_tolerance: float,
        waiting: bool = False,
    ) -> tuple[float, float]:
        """The leader's way round a stalled mate's body: held still for ``stuck_s`` beside one
        (a leader elected behind the old one, which stopped against an obstacle), it leaves
        the pocket along an obstacle face away from the body (:meth:`_escape`) or orbits the
        body as a held follower does (:meth:`_start_orbit`), then heads for the goal. A leader
        ``waiting`` (standing for its followers of its own accord) is not held."""
        p = self.params
        d, r = p.law.d_m, self.body_radius_m
        point = pose.xy + d * heading(np.array(pose.yaw))
        if waiting and self._detour is None:
            self._track = [(t, float(pose.x), float(pose.y))]
            return goal
        self._note_track(t, pose)
        way, ended = self._carry_on(point, pose.xy, 0.06, t)  # 0.06: before _field stops at it
        if way is not None:
            return (float(way[0]), float(way[1]))
        if ended:
            return goal
        first = self._track[0]
        held = (
            t - first[0] >= p.stuck_s - 1e-6
            and math.hypot(pose.x - first[1], pose.y - first[2]) < p.stuck_m
            and math.hypot(goal[0] - pose.x, goal[1] - pose.y) > goal_tolerance
        )
        if held:
            clearance = 2.0 * r + d + p.barrier.margin_m + 0.03
            way = self._escape(point, np.asarray(goal), clearance)
            if way is not None:
                self._detour = (way, t + p.detour_s)
            else:
                way = self._start_orbit(point, clearance, t + p.detour_s, np.asarray(goal))
            if way is not None:
                return (float(way[0]), float(way[1]))
        return goal

    def _escape(self, point: np.ndarray, goal: np.ndarray, clearance: float) -> np.ndarray | None:
        """A leader held in the pocket between a stalled body and an obstacle face (the
        field's local minimum: the goal's pull against the face, the body across the way
        round on the goal's side) leaves along the face *away from the body*: a waypoint beside
        the nearest ring hit off the body, on the side of the line to the goal away from the
        body, a little past it (a wall-following step of Bug2: Lumelsky & Stepanov 1987,
        "Path-planning strategies for a point mobile automaton moving amidst unknown obstacles
        of arbitrary shape", Algorithmica 2). None when no stalled body is within ``clearance``
        + 10 cm or the ring sees nothing else (then the body alone holds it: the orbit)."""
        if not len(self.points):
            return None
        body = self._body_within(point, clearance + 0.1)
        if body is None:
            return None
        off = np.hypot(*(self.points - body).T) > self.body_radius_m + 0.03
        if not np.any(off):
            return None
        return self._way_round(point, goal, clearance, self.points[off], body)

    def follower_target(
        self,
        pose: Pose2D,
        target: np.ndarray,
        velocity: np.ndarray,
        t: float,
        waiting: bool = False,
    ) -> tuple[np.ndarray, np.ndarray]:
        """The slot's point moved off any stalled mate's body (radially out to a clearance);
        while a detour runs, its waypoint instead. A follower held still for ``stuck_s`` while
        short of its slot starts a detour: a waypoint beside what holds it (the nearest stalled
        body, else the nearest ring hit), on its own side of the line to the slot, kept for
        ``detour_s`` or until reached. A follower ``waiting`` (its reference stands, the team
        holding for a silent mate) is not held: short of a slot it cannot reach while the team
        stands, it would leave for a detour and come back off its slot."""
        p = self.params
        d, r = p.law.d_m, self.body_radius_m
        clearance = 2.0 * r + d + p.barrier.margin_m + 0.03
        target = np.asarray(target, dtype=float)
        if len(self.bodies):
            rel = target - self.bodies
            dist = np.hypot(rel[:, 0], rel[:, 1])
            k = int(np.argmin(dist))
            if dist[k] < clearance:
                away = rel[k] / dist[k] if dist[k] > 1e-9 else pose.xy - self.bodies[k]
                away = away / max(float(np.hypot(*away)), 1e-9)
                target = self.bodies[k] + clearance * away
        point = pose.xy + d * heading(np.array(pose.yaw))
        self._note_track(t, pose)
        if waiting:
            self._track = [(t, float(pose.x), float(pose.y))]
        way, _ = self._carry_on(point, point, 0.04, t)
        if way is not None:
            return way, np.zeros(2)
        first = self._track[0]
        held = (
            t - first[0] >= p.stuck_s - 1e-6
            and math.hypot(pose.x - first[1], pose.y - first[2]) < p.stuck_m
            and float(np.hypot(*(target - point))) > 0.1
        )
        if held:
            way = self._start_orbit(point, clearance, t + p.detour_s, target)
            if way is None:
                way = self._way_round(point, target, clearance)
                if way is not None:
                    self._detour = (way, t + p.detour_s)
            if way is not None:
                return way, np.zeros(2)
        way = self._round_body(point, target, clearance)
        if way is not None:
            return way, np.zeros(2)
        return target, np.asarray(velocity, dtype=float)

    def _round_body(
        self, point: np.ndarray, target: np.ndarray, clearance: float
    ) -> np.ndarray | None:
        """When a stalled mate's body lies across the way from ``point`` to ``target`` (the
        segment passes within ``clearance`` of it), the next point on the circle of
        ``clearance`` round it, a sixth of a turn on, going round on the side away from the
        body (the shorter way) unless the ring sees too little room there for the barrier —
        then the other side; the side is kept until the way is clear. This is a tangent-bug
        step round a known disc (Kamon, Rivlin & Rimon 1998, "TangentBug: a range-sensor-based
        navigation algorithm", Int. J. Robotics Research 17(9)): the follower does not first
        run into the body and wait ``stuck_s`` to be called held. None if the way is clear."""
        if not len(self.bodies):
            self._round = None
            return None
        seg = target - point
        length2 = float(seg @ seg)
        if length2 < 1e-12:
            self._round = None
            return None
        s = np.clip((self.bodies - point) @ seg / length2, 0.0, 1.0)
        gaps = np.hypot(*(point + s[:, None] * seg - self.bodies).T)
        ahead = np.flatnonzero((gaps < clearance - 1e-9) & (s > 0.0) & (s < 1.0))
        if not len(ahead):
            self._round = None
            return None
        k = int(ahead[np.argmin(np.hypot(*(self.bodies[ahead] - point).T))])
        body = self.bodies[k]
        if self._round is None and float(np.hypot(*(point - body))) < clearance + 0.05:
            return None  # already beside it: held, it orbits (_start_orbit)
        start = math.atan2(point[1] - body[1], point[0] - body[0])
        if self._round is not None and float(np.hypot(*(self._round[0] - body))) < 0.02:
            side = self._round[1]
        else:
            side = self._side_round(point, body, target, clearance)
        self._round = (body, side)
        angle = start + side * math.pi / 3.0
        return body + clearance * np.array([math.cos(angle), math.sin(angle)])

    def _side_round(
        self, point: np.ndarray, body: np.ndarray, target: np.ndarray, clearance: float
    ) -> float:
        """Which way round ``body`` (+1 counter-clockwise, −1 clockwise) from ``point``: the
        shorter way to ``target`` (the side of the line from ``point`` to the body that the
        target is on), unless the arc that way comes nearer than the barrier's clearance to
        the ring's hits or to a working mate's body and the other way has more room."""
        rel, seg = body - point, target - point
        cross = float(seg[0] * rel[1] - seg[1] * rel[0])
        side = 1.0 if cross > 0.0 else -1.0
        start = math.atan2(point[1] - body[1], point[0] - body[0])
        need = self.body_radius_m + self.params.law.d_m
        need += self.params.barrier.margin_m
        fixed = self._arc_room(body, start, clearance, mates=False)
        for other, bearing, way in self._held_at:  # held going either way before (a pocket
            if float(np.hypot(*(other - body))) < 0.02:  # it may not see)
                ahead = float(np.angle(np.exp(1j * way * (bearing - start))))
                if -math.pi / 4.0 <= ahead <= math.pi / 2.0:
                    fixed[way] = min(fixed[way], 0.0)
        if fixed[side] < need:  # an obstacle: go the other way if it has more room
            return -side if fixed[-side] > fixed[side] else side
        room = self._arc_room(body, start, clearance)  # a working mate in the way
        if room[side] < need and min(room[-side], fixed[-side]) >= need:
            side = -side
        return side

    def _arc_room(
        self, body: np.ndarray, start: float, clearance: float, mates: bool = True
    ) -> dict[float, float]:
        """For each way round ``body`` (+1 counter-clockwise, −1 clockwise) from bearing
        ``start``: how near the arc of a quarter to a half turn at ``clearance`` comes to the
        ring's hits on anything but that body, or to a working mate's body (its radioed
        position less a body radius, unless ``mates`` is false; 1 m if there is nothing)."""
        r = self.body_radius_m
        hits = self.points[np.hypot(*(self.points - body).T) > r + 0.03]
        alive = [m.pose.xy for m in self.team.alive().values()] if mates else []
        mate_xy = np.array(alive).reshape(-1, 2)
        room = {}
        for side in (1.0, -1.0):
            arc = start + side * np.linspace(0.25, 0.5, 3) * math.pi
            ring = body + clearance * np.column_stack([np.cos(arc), np.sin(arc)])
            near = [1.0]
            for others, radius in ((hits, 0.0), (mate_xy, r)):
                if len(others):
                    gap = ring[:, None, :] - others[None, :, :]
                    near.append(float(np.min(np.hypot(gap[..., 0], gap[..., 1]))) - radius)
            room[side] = min(near)
        return room

    def _note_track(self, t: float, pose: Pose2D) -> None:
        """Keep the last ``stuck_s`` of own positions: what the held-still test reads."""
        self._track.append((t, float(pose.x), float(pose.y)))
        while self._track and self._track[0][0] < t - self.params.stuck_s - 1e-9:
            self._track.pop(0)

    def _body_within(self, point: np.ndarray, reach: float) -> np.ndarray | None:
        """The stalled body nearest ``point`` if it is within ``reach`` of it, else None."""
        if not len(self.bodies):
            return None
        gaps = np.hypot(*(self.bodies - point).T)
        k = int(np.argmin(gaps))
        return None if gaps[k] > reach else self.bodies[k]

    def _start_orbit(
        self, point: np.ndarray, clearance: float, until: float, target: np.ndarray
    ) -> np.ndarray | None:
        """When a stalled mate's body is what holds this robot (within ``clearance`` + 5 cm
        of its offset point), the way round it: an orbit at ``clearance`` about the body, half a
        turn, the shorter way to ``target`` unless that way has no room (:meth:`_side_round`:
        the gap between the body and an obstacle beside it may be too narrow for the barrier,
        whose clearances hold on both sides; a working mate may stand in it). None if no
        stalled body is that near."""
        body = self._body_within(point, clearance + 0.05)
        if body is None:
            return None
        bearing = math.atan2(point[1] - body[1], point[0] - body[0])
        if self._round is not None and float(np.hypot(*(self._round[0] - body))) < 0.02:
            way = self._round[1]  # the way it was going round when held
        else:
            rel, seg = body - point, target - point
            way = 1.0 if float(seg[0] * rel[1] - seg[1] * rel[0]) > 0.0 else -1.0
        self._held_at.append((body, bearing, way))
        side = self._side_round(point, body, target, clearance)
        self._orbit = (body, side, math.pi)
        return self._orbit_step(point, until)

    def _orbit_step(self, point: np.ndarray, until: float) -> np.ndarray | None:
        """The orbit's next waypoint, a sixth of a turn on from ``point`` (None once it has
        gone half a turn)."""
        if self._orbit is None:
            return None
        body, side, left = self._orbit
        if left <= 1e-6:
            self._orbit = None
            return None
        step = min(left, math.pi / 3.0)
        self._orbit = (body, side, left - step)
        p = self.params
        clearance = 2.0 * self.body_radius_m + p.law.d_m
        clearance += p.barrier.margin_m + 0.03
        angle = math.atan2(point[1] - body[1], point[0] - body[0]) + side * step
        way = body + clearance * np.array([math.cos(angle), math.sin(angle)])
        self._detour = (way, until)
        return way

    def _way_round(
        self,
        point: np.ndarray,
        target: np.ndarray,
        clearance: float,
        blockers: np.ndarray | None = None,
        away: np.ndarray | None = None,
    ) -> np.ndarray | None:
        """A waypoint beside the nearest blocker (stalled body, else ring hit; or of
        ``blockers``), on the side of the line to ``target`` with fewer ring hits — or, given
        ``away``, the side away from that point —, a little past it towards the target."""
        bodies = self.bodies if blockers is None else np.zeros((0, 2))
        blockers = np.vstack([bodies, self.points if blockers is None else blockers])
        if not len(blockers):
            return None
        k = int(np.argmin(np.hypot(*(blockers - point).T)))
        q = blockers[k]
        if k >= len(bodies):
            clearance = clearance + 0.05  # a ring hit is on a surface of unknown extent
        way = target - q
        way = way / max(float(np.hypot(*way)), 1e-9)
        normal = np.array([-way[1], way[0]])
        if away is not None:
            side = 1.0 if float((q - away) @ normal) >= 0.0 else -1.0
            return q + clearance * (side * normal + 0.5 * way)
        near = self.points[np.hypot(*(self.points - q).T) < 0.3] if len(self.points) else []
        crowd = float(np.sum((np.asarray(near).reshape(-1, 2) - q) @ normal))
        own = float((point - q) @ normal)
        side = -1.0 if crowd > 0.0 or (crowd == 0.0 and own < 0.0) else 1.0
        return q + clearance * (side * normal + 0.5 * way)

    def _carry_on(
        self, point: np.ndarray, here: np.ndarray, reach_m: float, t: float
    ) -> tuple[np.ndarray | None, bool]:
        """A detour in progress: its waypoint, or the orbit's next one once ``here`` is within
        ``reach_m`` of it; (None, True) when the orbit ended this tick, (None, False) when there
        is no detour (or it ran out of time)."""
        if self._detour is None:
            return None, False
        waypoint, until = self._detour
        if t > until:
            self._detour, self._orbit, self._track = None, None, [self._track[-1]]
            return None, False
        if self._held_on_detour(t, until):
            # Held still on the way (the barrier keeps it from a waypoint between a body and
            # an obstacle): give the detour up now rather than at ``detour_s``; an orbit's way
            # is noted as held, so the next one goes round the other way. The track is kept:
            # the held test starts the next detour on this tick.
            if self._orbit is not None:
                body, side, _ = self._orbit
                self._held_at.append((body, math.atan2(here[1] - body[1], here[0] - body[0]), side))
            self._detour, self._orbit = None, None
            return None, False
        if float(np.hypot(*(waypoint - here))) >= reach_m:
            return waypoint, False
        way = self._orbit_step(point, t + self.params.detour_s)
        if way is None:
            self._detour, self._track = None, [self._track[-1]]
            return None, True
        return way, False

    def _held_on_detour(self, t: float, until: float) -> bool:
        """On a detour for ``stuck_s`` at least (it started ``detour_s`` before ``until``) and
        moved less than ``stuck_m`` over the last ``stuck_s``."""
        p = self.params
        first, last = self._track[0], self._track[-1]
        return (
            t - (until - p.detour_s) >= p.stuck_s - 1e-6
            and last[0] - first[0] >= p.stuck_s - 1e-6
            and math.hypot(last[1] - first[1], last[2] - first[2]) < p.stuck_m
        )
