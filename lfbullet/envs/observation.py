"""A controlled robot's observation: its on-board data as one vector, every entry normalised to
documented bounds (``[-1, 1]`` or ``[0, 1]``), with no sentinel values — what has not been read
yet is marked by a mask entry (``*_valid``, ``*_heard``, ``*_seen``: 0 or 1) and its age
saturates at 1 instead of growing without bound.

Observations hold on-board data only (what the robot's firmware reads): its ring and IR ranges,
wheel speeds from its encoders, accelerometer, last GPS fix and its age, optionally its own pose
estimate (the world's estimator for its role, run on its own readings) and the goal seen from
it, the mission goal, the latest pose and command each team mate broadcast with the message's
age, and optionally the range-and-bearing pings of each mate. Rewards may use ground truth
(they are the experimenter's score); observations never do.

``python -m lfbullet.envs.docs`` writes the layout of an example world into docs/envs.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lfbullet.agents.messages import pose_of, twist_of
from lfbullet.core.robot_model import EPUCK
from lfbullet.core.types import Observation, Pose2D
from lfbullet.sim.sensors import ring_yaws
from lfbullet.world import WorldSpec

AGE_HORIZON_S = 5.0  # ages are divided by this and saturate at 1 (older counts as stale)
ACCEL_SCALE = 20.0  # m/s^2 that maps to 1 (the accelerometer's readings are clipped there)


@dataclass(frozen=True)
class ObservationOptions:
    """What goes into each controlled robot's observation beyond its sensors (make() keywords).

    ``pose_estimate``: the robot's own pose estimate (its role's estimator, fed its own
    readings) and the goal's distance and bearing from it. ``range_bearing``: per team mate, the
    range-and-bearing ping heard this tick (needs the sensor in the robot's suite).
    ``pad_to``: zero entries appended up to this size (one observation size across roles).
    """

    pose_estimate: bool = True
    range_bearing: bool = False
    pad_to: int | None = None


@dataclass(frozen=True)
class Entry:
    name: str
    low: float
    high: float
    doc: str


@dataclass(frozen=True)
class ObservationLayout:
    """Where each quantity sits in a robot's observation vector, its bounds and meaning."""

    entries: tuple[Entry, ...]

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(e.name for e in self.entries)

    @property
    def low(self) -> np.ndarray:
        return np.array([e.low for e in self.entries], np.float32)

    @property
    def high(self) -> np.ndarray:
        return np.array([e.high for e in self.entries], np.float32)

    def __len__(self) -> int:
        return len(self.entries)


def layout_of(world: WorldSpec, name: str, options: ObservationOptions) -> ObservationLayout:
    """The observation layout of robot ``name`` of ``world`` under ``options``."""
    suite = world.sensors_for(world.robot(name).role)
    parts: list[Entry] = []
    if suite.ring is not None:
        parts += [
            Entry(
                f"ring{k}",
                0,
                1,
                f"ring ray at {math.degrees(yaw):+.0f}° (+: left): range / range_m",
            )
            for k, yaw in enumerate(ring_yaws(suite.ring))
        ]
    if suite.ir is not None:
        parts += [Entry(f"ir{k}", 0, 1, f"IR sensor {k}: range / range_m") for k in range(8)]
    wheel = "wheel speed from the encoders / max wheel speed (6.28 rad/s)"
    parts += [Entry("wheel_left", -1, 1, wheel), Entry("wheel_right", -1, 1, wheel)]
    if suite.accelerometer is not None:
        acc = f"accelerometer / {ACCEL_SCALE:g} m/s^2"
        parts += [Entry("accel_forward", -1, 1, acc), Entry("accel_lateral", -1, 1, acc)]
    if suite.gps is not None:
        parts += [
            Entry("gps_valid", 0, 1, "1 once a GPS fix has been received, else 0"),
            Entry("gps_x", -1, 1, "last fix x / half arena width (0 before the first)"),
            Entry("gps_y", -1, 1, "last fix y / half arena depth (0 before the first)"),
            Entry("gps_age", 0, 1, f"age of the last fix / {AGE_HORIZON_S:g} s, 1 before one"),
        ]
    if options.pose_estimate:
        parts += [
            Entry("est_x", -1, 1, "own pose estimate x / half arena width"),
            Entry("est_y", -1, 1, "own pose estimate y / half arena depth"),
            Entry("est_cos_yaw", -1, 1, "cos of the estimated heading"),
            Entry("est_sin_yaw", -1, 1, "sin of the estimated heading"),
        ]
    if world.goal is not None:
        parts += [
            Entry("goal_x", -1, 1, "mission goal x / half arena width"),
            Entry("goal_y", -1, 1, "mission goal y / half arena depth"),
        ]
        if options.pose_estimate:
            parts += [
                Entry("goal_distance", 0, 1, "goal distance from the estimate / arena diagonal"),
                Entry("goal_cos_bearing", -1, 1, "cos of the goal's bearing (robot frame)"),
                Entry("goal_sin_bearing", -1, 1, "sin of the goal's bearing (robot frame)"),
            ]
    for mate in mates_of(world, name):
        parts += [
            Entry(f"{mate}_heard", 0, 1, "1 once a pose message from the mate was heard"),
            Entry(f"{mate}_x", -1, 1, "mate's broadcast x / half arena width"),
            Entry(f"{mate}_y", -1, 1, "mate's broadcast y / half arena depth"),
            Entry(f"{mate}_cos_yaw", -1, 1, "cos of the mate's broadcast heading"),
            Entry(f"{mate}_sin_yaw", -1, 1, "sin of the mate's broadcast heading"),
            Entry(f"{mate}_v", -1, 1, "mate's broadcast speed / max speed (0.129 m/s)"),
            Entry(f"{mate}_omega", -1, 1, "mate's broadcast turn rate / max turn rate"),
            Entry(f"{mate}_age", 0, 1, f"age of the message / {AGE_HORIZON_S:g} s, 1 before one"),
        ]
    if options.range_bearing:
        if suite.range_bearing is None:
            raise ValueError(
                f"range_bearing=True, but robot {name!r} ({world.robot(name).role}) has no "
                f"range_bearing sensor in {world.source}"
            )
        for mate in mates_of(world, name):
            parts += [
                Entry(f"{mate}_rb_seen", 0, 1, "1 if the mate's ping was heard this tick"),
                Entry(f"{mate}_rb_range", 0, 1, "its range / the sensor's range_m"),
                Entry(f"{mate}_rb_cos", -1, 1, "cos of its bearing (robot frame)"),
                Entry(f"{mate}_rb_sin", -1, 1, "sin of its bearing (robot frame)"),
            ]
    if options.pad_to is not None:
        if options.pad_to < len(parts):
            raise ValueError(f"pad_to={options.pad_to} is less than {name!r}'s {len(parts)}")
        parts += [
            Entry(f"pad{k}", -1, 1, "padding, always 0") for k in range(options.pad_to - len(parts))
        ]
    return ObservationLayout(tuple(parts))


def mates_of(world: WorldSpec, name: str) -> list[str]:
    return [r.name for r in world.robots if r.name != name]


class ObservationEncoder:
    """Turns one robot's Observation (and its pose estimate) into its observation vector,
    keeping what persists between ticks: the last ring scan, the last GPS fix, what each mate
    last broadcast, and the encoder ticks of the previous tick (for wheel speeds)."""

    def __init__(self, world: WorldSpec, name: str, options: ObservationOptions) -> None:
        self.world, self.name, self.options = world, name, options
        self.layout = layout_of(world, name, options)
        suite = world.sensors_for(world.robot(name).role)
        self.suite = suite
        self.half = 0.5 * np.asarray(world.arena.size, float)
        self.diag = float(np.hypot(*world.arena.size))
        self.mates = mates_of(world, name)
        self.reset()

    def reset(self) -> None:
        self._ticks: tuple[int, int] | None = None
        self._ring: np.ndarray | None = None
        self._gps: tuple[float, float, float] | None = None
        self._heard: dict[str, tuple[float, ...]] = {}

    def encode(
        self, obs: Observation | None, estimate: Pose2D | None, offset: np.ndarray | None = None
    ) -> np.ndarray:
        """The vector for this tick (all zeros for a robot a fault removed). ``offset`` is
        subtracted from world-frame positions (the vector env's copies sit side by side)."""
        out = np.zeros(len(self.layout), np.float32)
        if obs is None:
            return out
        ox, oy = (0.0, 0.0) if offset is None else (float(offset[0]), float(offset[1]))
        hx, hy = self.half
        values: list[float] = []
        suite = self.suite
        if suite.ring is not None:
            if obs.ring is not None:
                self._ring = np.asarray(obs.ring.ranges, float) / suite.ring.range_m
            rays = len(suite.ring.angles) if suite.ring.angles else suite.ring.rays
            values += list(self._ring) if self._ring is not None else [1.0] * rays
        if suite.ir is not None:
            ir = obs.ir
            values += [r / suite.ir.range_m for r in ir.ranges] if ir is not None else [1.0] * 8
        enc = obs.encoders
        ticks = (enc.left_ticks, enc.right_ticks)
        before = self._ticks or ticks
        self._ticks = ticks
        scale = 2.0 * math.pi / enc.ticks_per_rev / obs.dt / EPUCK.max_wheel_speed
        values += [(ticks[0] - before[0]) * scale, (ticks[1] - before[1]) * scale]
        if suite.accelerometer is not None:
            a = obs.accel
            values += [a.forward / ACCEL_SCALE, a.lateral / ACCEL_SCALE] if a else [0.0, 0.0]
        if suite.gps is not None:
            if obs.gps is not None:
                self._gps = (obs.gps.x - ox, obs.gps.y - oy, obs.gps.t)
            if self._gps is None:
                values += [0.0, 0.0, 0.0, 1.0]
            else:
                x, y, t = self._gps
                values += [1.0, x / hx, y / hy, (obs.t - t) / AGE_HORIZON_S]
        est = None
        if self.options.pose_estimate and estimate is not None:
            est = (estimate.x - ox, estimate.y - oy, estimate.yaw)
        if self.options.pose_estimate:
            if est is None:
                values += [0.0, 0.0, 1.0, 0.0]
            else:
                values += [est[0] / hx, est[1] / hy, math.cos(est[2]), math.sin(est[2])]
        goal = self.world.goal
        if goal is not None:
            gx, gy = goal.position
            values += [gx / hx, gy / hy]
            if self.options.pose_estimate:
                if est is None:
                    values += [0.0, 1.0, 0.0]
                else:
                    dx, dy = gx - est[0], gy - est[1]
                    bearing = math.atan2(dy, dx) - est[2]
                    values += [math.hypot(dx, dy) / self.diag, math.cos(bearing), math.sin(bearing)]
        if self.mates:
            for message in obs.inbox:
                pose, twist = pose_of(message), twist_of(message)
                if pose is not None:
                    v, w = (twist.v, twist.omega) if twist is not None else (0.0, 0.0)
                    self._heard[message.sender] = (
                        pose.x - ox,
                        pose.y - oy,
                        pose.yaw,
                        v,
                        w,
                        message.sent_t,
                    )
            for mate in self.mates:
                heard = self._heard.get(mate)
                if heard is None:
                    values += [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
                else:
                    x, y, yaw, v, w, sent = heard
                    values += [
                        1.0,
                        x / hx,
                        y / hy,
                        math.cos(yaw),
                        math.sin(yaw),
                        v / EPUCK.max_speed_mps,
                        w / EPUCK.max_turn_rate,
                        (obs.t - sent) / AGE_HORIZON_S,
                    ]
        if self.options.range_bearing:
            rb = suite.range_bearing
            assert rb is not None  # layout_of refused the option without the sensor
            pings = {p.id: p for p in obs.range_bearing}
            for mate in self.mates:
                p = pings.get(mate)
                if p is None:
                    values += [0.0, 0.0, 0.0, 0.0]
                else:
                    values += [
                        1.0,
                        p.range_m / rb.range_m,
                        math.cos(p.bearing),
                        math.sin(p.bearing),
                    ]
        vector = np.nan_to_num(np.asarray(values, np.float64), nan=0.0, posinf=1.0, neginf=-1.0)
        out[: len(vector)] = np.clip(
            vector, self.layout.low[: len(vector)], self.layout.high[: len(vector)]
        )
        return out
