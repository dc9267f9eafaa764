"""On-board sensors of every robot, computed together once per control tick.

Ranging rings and IR rings of all robots go through one batched ray test; encoders, the
accelerometer and GPS are derived from the tick's ground truth with the noise, bias and rate
their world spec gives. Noise comes from one Generator per sensor kind (DESIGN §8).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lfbullet.rng import RngBank
from lfbullet.sim.engine import PhysicsEngine, TruthState
from lfbullet.sim.robot import BODY_RADIUS_M, IR_YAWS_RAD
from lfbullet.types import AccelReading, EncoderReading, GpsFix, RangeScan
from lfbullet.world.spec import WorldSpec

SENSOR_HEIGHT_M = 0.033
_RIM_M = BODY_RADIUS_M + 0.001  # rays start just outside the body so they never hit it


@dataclass(frozen=True)
class SensorFrame:
    """Every robot's sensor readings at one tick (index = robot order in the world)."""

    encoders: list[EncoderReading]
    accel: list[AccelReading | None]
    gps: list[GpsFix | None]
    ir: list[RangeScan | None]
    ring: list[RangeScan | None]


class _RayGroup:
    """The rays of one kind (ring or IR) of all robots that carry that sensor."""

    def __init__(
        self,
        robots: list[int],
        yaws: list[np.ndarray],
        ranges: list[float],
        noise: list[float],
        every: list[int],
    ) -> None:
        self.robots = robots
        self.yaws = yaws
        self.owner = np.concatenate([[r] * len(y) for r, y in zip(robots, yaws, strict=True)])
        self.owner = self.owner.astype(int) if len(self.owner) else np.zeros(0, dtype=int)
        self.ray_yaw = np.concatenate(yaws) if yaws else np.zeros(0)
        self.length = (
            np.concatenate([np.full(len(y), r) for y, r in zip(yaws, ranges, strict=True)])
            if yaws
            else np.zeros(0)
        )
        self.noise = (
            np.concatenate([np.full(len(y), s) for y, s in zip(yaws, noise, strict=True)])
            if yaws
            else np.zeros(0)
        )
        self.ranges = ranges
        self.every = every
        self.split = np.cumsum([len(y) for y in yaws])[:-1]

    def due_mask(self, tick: int) -> np.ndarray:
        due = np.array([tick % e == 0 for e in self.every], dtype=bool)
        return np.repeat(due, [len(y) for y in self.yaws]) if self.yaws else due

    def geometry(self, truth: TruthState) -> tuple[np.ndarray, np.ndarray]:
        heading = truth.yaw[self.owner] + self.ray_yaw
        direction = np.stack([np.cos(heading), np.sin(heading), np.zeros_like(heading)], axis=1)
        centre = np.column_stack([truth.xy[self.owner], np.full(len(self.owner), SENSOR_HEIGHT_M)])
        starts = centre + _RIM_M * direction
        ends = starts + self.length[:, None] * direction
        return starts, ends


class Sensors:
    """Builds each tick's :class:`SensorFrame` from the engine and the tick's ground truth."""

    def __init__(self, world: WorldSpec, engine: PhysicsEngine, rngs: RngBank) -> None:
        self.engine = engine
        self.control_dt = 1.0 / world.sim.control_hz
        suites = [world.sensors_for(r.role) for r in world.robots]
        self.suites = suites
        self.ticks_per_rev = np.array([s.encoders.ticks_per_rev for s in suites])
        self._rng_ring = rngs.get("sensors/ring")
        self._rng_ir = rngs.get("sensors/ir")
        self._rng_accel = rngs.get("sensors/accel")
        self._rng_gps = rngs.get("sensors/gps")
        control_hz = world.sim.control_hz
        ring_robots = [i for i, s in enumerate(suites) if s.ring is not None]
        self.ring = _RayGroup(
            ring_robots,
            [_ring_yaws(suites[i].ring) for i in ring_robots],
            [suites[i].ring.range_m for i in ring_robots],
            [suites[i].ring.noise_std for i in ring_robots],
            [max(1, round(control_hz / suites[i].ring.rate_hz)) for i in ring_robots],
        )
        ir_robots = [i for i, s in enumerate(suites) if s.ir is not None]
        self.ir = _RayGroup(
            ir_robots,
            [np.array(IR_YAWS_RAD) for _ in ir_robots],
            [suites[i].ir.range_m for i in ir_robots],
            [suites[i].ir.noise_std for i in ir_robots],
            [1 for _ in ir_robots],
        )
        n = len(suites)
        self._gps_next_t = np.zeros(n)
        self._prev_velocity: np.ndarray | None = None
        self._wheel_zero: np.ndarray | None = None
        self._tick = 0

    def read(self, truth: TruthState, t: float) -> SensorFrame:
        """All robots' readings for the tick at sim time ``t``."""
        if self._wheel_zero is None:
            self._wheel_zero = truth.wheel_angles.copy()
        ring, ir = self._scan(truth)
        frame = SensorFrame(
            encoders=self._encoders(truth),
            accel=self._accelerometers(truth),
            gps=self._gps(truth, t),
            ir=ir,
            ring=ring,
        )
        self._tick += 1
        return frame

    def _scan(self, truth: TruthState) -> tuple[list[RangeScan | None], list[RangeScan | None]]:
        groups = ((self.ring, self._rng_ring), (self.ir, self._rng_ir))
        due = [g.due_mask(self._tick) for g, _ in groups]
        geometry = [g.geometry(truth) for g, _ in groups]
        starts = np.concatenate([geo[0][m] for geo, m in zip(geometry, due, strict=True)])
        ends = np.concatenate([geo[1][m] for geo, m in zip(geometry, due, strict=True)])
        fractions, _ = self.engine.cast_rays(starts, ends)
        out: list[list[RangeScan | None]] = []
        offset = 0
        for (group, rng), mask in zip(groups, due, strict=True):
            scans: list[RangeScan | None] = [None] * self.engine.n_robots
            count = int(mask.sum())
            frac = np.ones(len(mask))
            frac[mask] = fractions[offset : offset + count]
            offset += count
            hits = frac < 1.0
            measured = frac * group.length
            noisy = measured + rng.normal(0.0, 1.0, len(frac)) * group.noise
            ranges = np.where(hits, np.clip(noisy, 0.0, group.length), group.length)
            per_robot = zip(
                group.robots,
                np.split(ranges, group.split),
                np.split(hits, group.split),
                group.yaws,
                group.ranges,
                strict=True,
            )
            robot_due = {
                r for r, e in zip(group.robots, group.every, strict=True) if self._tick % e == 0
            }
            for robot_index, r, h, yaws, max_range in per_robot:
                if robot_index in robot_due:
                    scans[robot_index] = RangeScan(yaws, r, h, max_range, _RIM_M)
            out.append(scans)
        return out[0], out[1]

    def _encoders(self, truth: TruthState) -> list[EncoderReading]:
        assert self._wheel_zero is not None
        turns = (truth.wheel_angles - self._wheel_zero) / (2.0 * math.pi)
        ticks = np.floor(turns * self.ticks_per_rev[:, None]).astype(int)
        return [
            EncoderReading(int(left), int(right), int(tpr))
            for (left, right), tpr in zip(ticks, self.ticks_per_rev, strict=True)
        ]

    def _accelerometers(self, truth: TruthState) -> list[AccelReading | None]:
        if self._prev_velocity is None:
            accel_world = np.zeros_like(truth.velocity)
        else:
            accel_world = (truth.velocity - self._prev_velocity) / self.control_dt
        self._prev_velocity = truth.velocity.copy()
        c, s = np.cos(truth.yaw), np.sin(truth.yaw)
        forward = accel_world[:, 0] * c + accel_world[:, 1] * s
        lateral = -accel_world[:, 0] * s + accel_world[:, 1] * c
        noise = self._rng_accel.normal(0.0, 1.0, (len(forward), 2))
        readings: list[AccelReading | None] = []
        for i, suite in enumerate(self.suites):
            spec = suite.accelerometer
            if spec is None:
                readings.append(None)
                continue
            readings.append(
                AccelReading(
                    forward=float(forward[i] + spec.bias[0] + spec.noise_std * noise[i, 0]),
                    lateral=float(lateral[i] + spec.bias[1] + spec.noise_std * noise[i, 1]),
                )
            )
        return readings

    def _gps(self, truth: TruthState, t: float) -> list[GpsFix | None]:
        noise = self._rng_gps.normal(0.0, 1.0, (len(self.suites), 2))
        fixes: list[GpsFix | None] = []
        for i, suite in enumerate(self.suites):
            spec = suite.gps
            if spec is None or t + 1e-9 < self._gps_next_t[i]:
                fixes.append(None)
                continue
            self._gps_next_t[i] += 1.0 / spec.rate_hz
            x, y = truth.xy[i] + spec.noise_std * noise[i]
            fixes.append(GpsFix(x=float(x), y=float(y), t=t))
        return fixes


def _ring_yaws(spec) -> np.ndarray:
    """Ray yaws of a ranging ring: explicit angles, or ``rays`` spread evenly over ``fov``."""
    if spec.angles is not None:
        return np.asarray(spec.angles, dtype=float)
    if spec.fov >= 2.0 * math.pi - 1e-9:
        return np.linspace(-math.pi, math.pi, spec.rays, endpoint=False)
    return np.linspace(-0.5 * spec.fov, 0.5 * spec.fov, spec.rays)
