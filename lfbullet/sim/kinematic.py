"""The ``kinematic`` engine: every robot integrated at once in numpy, exact plan-view contacts.

Per control tick of length dt (docs/kinematic.md has the full account):

1. Wheels. Each wheel's speed slews from its current value to the commanded one (clipped to the
   motor limit, as the dynamic robot's) at the dynamic robot's torque-limited rate
   :data:`~lfbullet.sim.epuck.MAX_WHEEL_ACCEL`; the wheel turns through the integral of that
   ramp, Δφ.
2. Motion. The wheel rotations give the unicycle step Δs = R (Δφ_l + Δφ_r) / 2 and
   Δθ = R (Δφ_r - Δφ_l) / b; the robot moves along the chord of that arc,
   Δs · sinc(Δθ / 2) in the direction θ + Δθ / 2 (exact for constant wheel speeds).
3. Contacts. The chord is swept against walls, static obstacles, moving obstacles (at the end of
   the tick) and the other robots' (shortened) chords (:mod:`lfbullet.sim.contact`); a robot
   that would touch stops ``SKIN_M`` short and loses the forward part of its wheel motion (its
   encoders count only what it drove); the turn is kept — a disc turns in place without changing
   its footprint. Moving obstacles then push robots they run into out along the contact normal.
4. Contact episodes: a robot touches a shape while their gap is at most ``CONTACT_GAP_M``; an
   episode begins when it starts touching and is reported once, as the dynamic engine does.

Moving obstacles follow the same waypoint paths (:mod:`lfbullet.sim.paths`) and the ray sensors
use the same plan-view scene (:class:`~lfbullet.sim.plan.PlanScene`) as the dynamic engine.
"""

from __future__ import annotations

import numpy as np

from lfbullet.core.types import DriveCommand, Pose2D, TorqueCommand, wrap_angles
from lfbullet.sim import contact
from lfbullet.sim.epuck import (
    AXLE_M,
    BODY_RADIUS_M,
    MAX_WHEEL_ACCEL,
    MAX_WHEEL_SPEED,
    WHEEL_RADIUS_M,
)
from lfbullet.sim.interface import (
    KIND_MOVING,
    KIND_OBSTACLE,
    KIND_ROBOT,
    ContactEvent,
    TruthState,
)
from lfbullet.sim.paths import obstacle_paths
from lfbullet.sim.plan import PlanScene, PlanViewSensing
from lfbullet.sim.raycast import Boxes, Circles, close_pairs, near_boxes, rows_of
from lfbullet.world.spec import WorldSpec

CONTACT_GAP_M = 1e-4  # a robot touches what is at most this far from its rim
_REACH_SLACK_M = 1e-6  # added to a move's length where shapes out of its reach are skipped
_ROBOT_PASSES = 4  # robot-robot sweeps per tick before robots still meeting are held in place


class KinematicEngine(PlanViewSensing):
    """Unicycle motion of all robots from their wheel speeds, with exact plan-view contacts."""

    def __init__(self, world: WorldSpec) -> None:
        self.world = world
        self.control_dt = world.sim.control_dt
        self.time_s = 0.0
        poses = np.array([[r.pose.x, r.pose.y, r.pose.yaw] for r in world.robots]).reshape(-1, 3)
        self._xy = poses[:, :2].copy()
        self._yaw = poses[:, 2].copy()
        n = len(poses)
        self._wheel_speed = np.zeros((n, 2))  # actual [left, right], rad/s
        self._target = np.zeros((n, 2))
        self._wheel_angle = np.zeros((n, 2))
        self._velocity = np.zeros((n, 2))
        self._yaw_rate = np.zeros(n)
        self._init_sensing(world)
        self._solid = PlanScene.of(world)  # every obstacle stops the shell, however low
        self._paths = obstacle_paths(world.obstacles)
        scene = self._solid
        self._circle_labels = (
            np.concatenate(
                [
                    [KIND_OBSTACLE] * len(scene.circle_index),
                    [KIND_MOVING] * len(scene.moving_circles.radii),
                ]
            ),
            np.concatenate([scene.circle_index, scene.moving_index[scene.moving_is_circle]]),
        )
        self._box_labels = (
            np.concatenate([scene.box_kind, [KIND_MOVING] * len(scene.moving_boxes.yaw)]),
            np.concatenate([scene.box_index, scene.moving_index[~scene.moving_is_circle]]),
        )
        self._touching: set[tuple[int, str, int]] = set()

    @property
    def n_robots(self) -> int:
        return len(self._xy)

    def truth(self) -> TruthState:
        return TruthState(
            self._xy.copy(),
            self._yaw.copy(),
            self._velocity.copy(),
            self._yaw_rate.copy(),
            self._wheel_angle.copy(),
        )

    def remove_robot(self, index: int) -> None:
        """Take robot ``index`` out of the world: it stops where it is, nothing meets or sees it."""
        self._removed[index] = True
        for state in (self._wheel_speed, self._target, self._velocity):
            state[index] = 0.0
        self._yaw_rate[index] = 0.0
        self._touching = {
            key
            for key in self._touching
            if index not in (key[0], key[2] if key[1] == KIND_ROBOT else -1)
        }

    def place_robot(self, index: int, pose: Pose2D) -> None:
        """Put robot ``index`` at ``pose`` at rest (wheels stopped; its wheel angles, and so its
        encoders, keep counting from where they were). For the RL vector env's resets."""
        self._xy[index] = pose.x, pose.y
        self._yaw[index] = wrap_angles(np.array([pose.yaw]))[0]
        for state in (self._wheel_speed, self._target, self._velocity):
            state[index] = 0.0
        self._yaw_rate[index] = 0.0
        self._touching = {key for key in self._touching if key[0] != index}

    def apply_commands(self, commands: list[DriveCommand]) -> None:
        """Wheel-speed commands of every robot (the world loader refuses torque drive here)."""
        if any(isinstance(c, TorqueCommand) for c in commands):
            raise TypeError("the kinematic engine drives wheel speeds only, not torques")
        pairs = np.array([[c.left, c.right] for c in commands], dtype=float).reshape(-1, 2)
        self.set_wheel_speeds(pairs[:, 0], pairs[:, 1])

    def set_wheel_speeds(self, left: np.ndarray, right: np.ndarray) -> None:
        """Target wheel speeds (rad/s) of every robot, clipped to the motor limit."""
        target = np.clip(np.column_stack([left, right]), -MAX_WHEEL_SPEED, MAX_WHEEL_SPEED)
        target[self._removed] = 0.0
        self._target = target

    def moving_obstacle_positions(self, t: float | None = None) -> np.ndarray:
        if not self._paths:
            return np.zeros((0, 2))
        t = self.time_s if t is None else t
        return np.array([p.position(t) for p in self._paths]).reshape(-1, 2)

    def step_control_period(self) -> None:
        """Slew the wheels, move every robot along its arc's chord up to contact, push out."""
        dt = self.control_dt
        turned, speed = _slew(self._wheel_speed, self._target, MAX_WHEEL_ACCEL, dt)
        ds = 0.5 * WHEEL_RADIUS_M * (turned[:, 0] + turned[:, 1])
        dtheta = WHEEL_RADIUS_M * (turned[:, 1] - turned[:, 0]) / AXLE_M
        chord = ds * np.sinc(dtheta / (2.0 * np.pi))  # np.sinc(x) = sin(pi x) / (pi x)
        heading = self._yaw + 0.5 * dtheta
        disp = chord[:, None] * np.column_stack([np.cos(heading), np.sin(heading)])
        moving_end = self.moving_obstacle_positions(self.time_s + dt)
        share = self._sweep(disp, moving_end)
        stopped = share < 1.0
        self._xy = self._xy + share[:, None] * disp
        self._yaw = wrap_angles(self._yaw + dtheta)
        # What the wheels really turned: the share of the drive that was made, and the whole turn.
        drive = share * ds / WHEEL_RADIUS_M
        spin = 0.5 * AXLE_M * dtheta / WHEEL_RADIUS_M
        self._wheel_angle += np.column_stack([drive - spin, drive + spin])
        turn = 0.5 * (speed[:, 1] - speed[:, 0])
        speed[stopped] = np.column_stack([-turn, turn])[stopped]
        self._wheel_speed = speed
        forward = 0.5 * WHEEL_RADIUS_M * (speed[:, 0] + speed[:, 1])
        self._velocity = forward[:, None] * np.column_stack([np.cos(self._yaw), np.sin(self._yaw)])
        self._yaw_rate = WHEEL_RADIUS_M * (speed[:, 1] - speed[:, 0]) / AXLE_M
        self.time_s += dt
        self._push_out(moving_end)

    def _sweep(self, disp: np.ndarray, moving_end: np.ndarray) -> np.ndarray:
        """Share of each robot's move made before it touches anything (1: the whole move)."""
        r = BODY_RADIUS_M
        start = self._xy
        share = np.ones(len(start))
        reach = np.hypot(*disp.T)
        circles, boxes = self._shapes(moving_end)
        i, k = _near(start, reach + r, circles.centres, circles.radii)
        if len(i):
            hit = contact.sweep_circles(
                rows_of(start, i),
                rows_of(disp, i),
                r,
                rows_of(circles.centres, k),
                circles.radii[k],
            )
            np.minimum.at(share, i, hit)
        i, k = near_boxes(start, reach + r + _REACH_SLACK_M, boxes)
        if len(i):
            # Sweep only the boxes the move can reach (any other sweep makes the whole move).
            gap = contact.box_gaps(
                rows_of(start, i),
                r,
                rows_of(boxes.centres, k),
                rows_of(boxes.half, k),
                boxes.yaw[k],
            )
            close = np.flatnonzero(gap <= reach[i] + _REACH_SLACK_M)
            i, k = i[close], k[close]
            hit = contact.sweep_boxes(
                start[i], disp[i], r, boxes.centres[k], boxes.half[k], boxes.yaw[k]
            )
            np.minimum.at(share, i, hit)
        if len(start) < 2:
            return share
        # Robots that cannot meet on this move make their whole move whichever pairs are
        # listed, so any search that finds every pair within reach gives the same shares.
        a, b = close_pairs(start, 2.0 * (r + float(reach.max())) + _REACH_SLACK_M, self._trees)
        keep = ~(self._removed[a] | self._removed[b])
        a, b = a[keep], b[keep]
        for attempt in range(_ROBOT_PASSES):
            relative = share[a, None] * disp[a] - share[b, None] * disp[b]
            meet = contact.sweep_circles(
                start[a] - start[b], relative, r, np.zeros((len(a), 2)), np.full(len(a), r)
            )
            if not (meet < 1.0).any():
                break
            if attempt == _ROBOT_PASSES - 1:  # still meeting: hold them where they are
                meet = np.where(meet < 1.0, 0.0, 1.0)
            scale = np.ones(len(start))
            np.minimum.at(scale, a, meet)
            np.minimum.at(scale, b, meet)
            share *= scale
        return share

    def _shapes(self, moving_xy: np.ndarray) -> tuple[Circles, Boxes]:
        """Every solid shape (static and moving at ``moving_xy``) as one Circles and one Boxes."""
        return self._solid.shapes(moving_xy)

    def _push_out(self, moving_xy: np.ndarray) -> None:
        """Moving obstacles shove the robots they run into out along the contact normal."""
        if not self._paths:
            return
        r = BODY_RADIUS_M
        circles, boxes = self._solid.moving_shapes(moving_xy)
        i, k = _near(self._xy, np.full(self.n_robots, r), circles.centres, circles.radii)
        if len(i):
            gap = contact.circle_gaps(self._xy[i], r, circles.centres[k], circles.radii[k])
            rel = self._xy[i] - circles.centres[k]
            normal = rel / np.maximum(np.hypot(*rel.T), 1e-300)[:, None]
            self._shove(i, gap, normal)
        i, k = near_boxes(self._xy, np.full(self.n_robots, r), boxes)
        if len(i):
            p, c, h, y = self._xy[i], boxes.centres[k], boxes.half[k], boxes.yaw[k]
            self._shove(i, contact.box_gaps(p, r, c, h, y), contact.box_normals(p, c, h, y))

    def _shove(self, robots: np.ndarray, gap: np.ndarray, normal: np.ndarray) -> None:
        inside = (gap < contact.SKIN_M) & ~self._removed[robots]
        np.add.at(
            self._xy, robots[inside], (contact.SKIN_M - gap[inside])[:, None] * normal[inside]
        )

    def new_contacts(self) -> list[ContactEvent]:
        """Contact episodes that began since the last call (robot pairs once, lower index)."""
        xy = self._xy
        circles, boxes = self._shapes(self.moving_obstacle_positions())
        touching: set[tuple[int, str, int]] = set()
        for shapes, gaps, (kinds, ids) in (
            (circles, _circle_gaps, self._circle_labels),
            (boxes, _box_gaps, self._box_labels),
        ):
            i, k = _near_shapes(xy, np.full(len(xy), BODY_RADIUS_M + CONTACT_GAP_M), shapes)
            on = gaps(rows_of(xy, i), shapes, k) <= CONTACT_GAP_M
            hits = zip(i[on], k[on], strict=True)
            touching |= {(int(a), str(kinds[s]), int(ids[s])) for a, s in hits}
        if len(xy) > 1:
            a, b = self._trees.pairs(xy, 2.0 * BODY_RADIUS_M + CONTACT_GAP_M)
            touching |= {(a, KIND_ROBOT, b) for a, b in zip(a.tolist(), b.tolist(), strict=True)}
        gone = self._removed
        touching = {k for k in touching if not (gone[k[0]] or (k[1] == KIND_ROBOT and gone[k[2]]))}
        events = [ContactEvent(*key) for key in sorted(touching - self._touching)]
        self._touching = touching
        return events

    def close(self) -> None:
        """Nothing to release: the engine is plain arrays."""


def _slew(
    speed: np.ndarray, target: np.ndarray, accel: float, dt: float
) -> tuple[np.ndarray, np.ndarray]:
    """(rotation over dt, speed at the end) of wheels ramping at ``accel`` towards ``target``."""
    delta = target - speed
    ramp_s = np.abs(delta) / accel
    reached = ramp_s < dt
    end = np.where(reached, target, speed + np.sign(delta) * accel * dt)
    turned = np.where(
        reached, 0.5 * (speed + target) * ramp_s + target * (dt - ramp_s), 0.5 * (speed + end) * dt
    )
    return turned, end


def _near(
    xy: np.ndarray, reach: np.ndarray, shape_xy: np.ndarray, shape_r: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(robot, shape) index pairs whose bounding circles are within ``reach`` (per robot)."""
    if len(shape_xy) == 0 or len(xy) == 0:
        return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
    gap = np.hypot(*(xy[:, None, :] - shape_xy[None, :, :]).transpose(2, 0, 1))
    robots, shapes = np.nonzero(gap <= reach[:, None] + shape_r[None, :])
    return robots, shapes


def _near_shapes(
    xy: np.ndarray, reach: np.ndarray, shapes: Circles | Boxes
) -> tuple[np.ndarray, np.ndarray]:
    """(robot, shape) index pairs of circles or boxes that may be within ``reach``."""
    if isinstance(shapes, Circles):
        return _near(xy, reach, shapes.centres, shapes.radii)
    return near_boxes(xy, reach, shapes)


def _circle_gaps(xy: np.ndarray, circles: Circles, k: np.ndarray) -> np.ndarray:
    return contact.circle_gaps(xy, BODY_RADIUS_M, rows_of(circles.centres, k), circles.radii[k])


def _box_gaps(xy: np.ndarray, boxes: Boxes, k: np.ndarray) -> np.ndarray:
    c, h = rows_of(boxes.centres, k), rows_of(boxes.half, k)
    return contact.box_gaps(xy, BODY_RADIUS_M, c, h, boxes.yaw[k])
