"""On-board sensors of every robot, computed together once per control tick.

Ranging rings and IR rings of all robots go through one batched ray test; encoders, the
accelerometer and GPS are derived from the tick's ground truth with the noise, bias and rate
their world spec gives. Noise comes from one stream per robot and sensor
(``sensors/<robot>/<sensor>``), so adding or reordering robots leaves every other robot's noise
unchanged, and is drawn the same way whatever the faults, so a faulted run sees the same noise
as its clean twin.

Faults are applied here, to the readings, so estimators meet them as firmware would: encoder
slip (a wheel's counted rotation scaled during a window), accelerometer bias drift (bias grows
linearly with time) and GPS outages (no fix inside a window).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lfbullet.core.rng import NormalBlocks, RngBank
from lfbullet.core.types import AccelReading, EncoderReading, GpsFix, RangeBearing, RangeScan
from lfbullet.sim.epuck import BODY_RADIUS_M, IR_YAWS_RAD
from lfbullet.sim.interface import Engine, TruthState
from lfbullet.sim.range_bearing import RangeBearingSensor
from lfbullet.world.sensor_spec import SensorSuiteSpec
from lfbullet.world.spec import WorldSpec

RAY_ORIGIN_M = BODY_RADIUS_M + 0.001  # rays start just outside the body so they never hit it


@dataclass(frozen=True)
class SensorFrame:
    """Every robot's sensor readings at one tick (index = robot order in the world)."""

    encoders: list[EncoderReading]
    accel: list[AccelReading | None]
    gps: list[GpsFix | None]
    ir: list[RangeScan | None]
    ring: list[RangeScan | None]
    range_bearing: list[tuple[RangeBearing, ...]]


@dataclass(frozen=True)
class ArrayFrame:
    """The readings of every robot as arrays (row = robot in world order): what batched stacks
    read (:meth:`Sensors.read_arrays`)."""

    ticks: np.ndarray  # (N, 2) cumulative encoder ticks [left, right]
    ticks_per_rev: np.ndarray  # (N,)
    gps: np.ndarray  # (N, 2) m, NaN rows: no fix this tick
    ring_due: np.ndarray  # (N,) bool: a ring scan this tick
    ring_ranges: np.ndarray  # (N, R) m (0 where no scan)
    ring_hits: np.ndarray  # (N, R) bool
    ring_angles: np.ndarray  # (R,) rad, robot frame (every ring alike)
    ir_due: np.ndarray  # (N,) bool: an IR scan this tick (robots with IR sensors)
    ir_ranges: np.ndarray  # (N, 8) m (0 where no scan)
    ir_hits: np.ndarray  # (N, 8) bool


class _RayGroup:
    """The rays of one kind (ring or IR) of all robots that carry that sensor, flattened."""

    def __init__(
        self,
        robots: list[int],
        yaws: list[np.ndarray],
        ranges: list[float],
        noise: list[float],
        every: list[int],
    ) -> None:
        counts = [len(y) for y in yaws]
        self.robots = robots
        self.yaws = yaws
        self.ranges = ranges
        self.every = np.array(every, dtype=int)
        self._every_tick = np.ones(len(every), dtype=bool)  # what due_robots gives at rate 1
        self._every_tick.flags.writeable = False
        self._rate_one = bool((self.every == 1).all())
        self._unscanned: dict[tuple[int, int], tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
        self.counts = np.array(counts, dtype=int)
        self.owner = np.repeat(np.array(robots, dtype=int), counts)
        self.ray_yaw = np.concatenate(yaws) if yaws else np.zeros(0)
        self.length = np.repeat(np.array(ranges, dtype=float), counts)
        self.noise = np.repeat(np.array(noise, dtype=float), counts)
        self.split = np.cumsum(counts)[:-1]

    def per_robot(self, values: np.ndarray) -> list[np.ndarray]:
        """The group's flat per-ray ``values`` cut into one array per robot."""
        if len(self.counts) and (self.counts == self.counts[0]).all():
            return list(values.reshape(len(self.counts), -1))  # equal rings: rows, no copies
        return np.split(values, self.split)

    def rows(
        self, n: int, due: np.ndarray, ranges: np.ndarray, hits: np.ndarray, rays: int = 0
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(N,) scanned, (N, R) ranges and hits over all ``n`` robots from the group's flat
        scan (robots without the sensor or not due: not scanned, zeros). Every robot of the
        group must have ``R`` rays (``rays``, or the first robot's count)."""
        rays = int(self.counts[0]) if len(self.counts) else rays
        if self.robots and len(self.robots) == n and due.all():  # every robot scanned
            return np.ones(n, dtype=bool), ranges.reshape(n, rays), hits.reshape(n, rays)
        if not self.robots:  # no robot has the sensor: the same zeros every tick (read-only)
            if (n, rays) not in self._unscanned:
                zeros = np.zeros(n, dtype=bool), np.zeros((n, rays)), np.zeros((n, rays), bool)
                for array in zeros:
                    array.flags.writeable = False  # one kept copy, handed out every tick
                self._unscanned[n, rays] = zeros
            return self._unscanned[n, rays]
        all_due = np.zeros(n, dtype=bool)
        all_ranges, all_hits = np.zeros((n, rays)), np.zeros((n, rays), dtype=bool)
        rows = np.asarray(self.robots)
        all_due[rows] = due
        all_ranges[rows] = np.where(due[:, None], ranges.reshape(len(rows), rays), 0.0)
        all_hits[rows] = hits.reshape(len(rows), rays) & due[:, None]
        return all_due, all_ranges, all_hits

    def due_robots(self, tick: int) -> np.ndarray:
        """Per robot of the group: does its sensor scan this tick (its rate divides the tick)?"""
        if self._rate_one:  # every robot scans every tick
            return self._every_tick
        return tick % self.every == 0

    def geometry(self, truth: TruthState) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Plan-view starts (on the rim), unit directions and headings (rad, unwrapped) of
        every ray of the group."""
        heading = truth.yaw[self.owner] + self.ray_yaw
        direction = np.empty((len(heading), 2))
        direction[:, 0], direction[:, 1] = np.cos(heading), np.sin(heading)
        return np.take(truth.xy, self.owner, axis=0) + RAY_ORIGIN_M * direction, direction, heading


class Sensors:
    """Builds each tick's :class:`SensorFrame` from the engine and the tick's ground truth."""

    def __init__(self, world: WorldSpec, engine: Engine, rngs: RngBank) -> None:
        self.engine = engine
        self.control_dt = world.sim.control_dt
        suites = [world.sensors_for(r.role) for r in world.robots]
        self.suites = suites
        self.ticks_per_rev = np.array([s.encoders.ticks_per_rev for s in suites])
        names = [r.name for r in world.robots]

        def streams(sensor: str, robots: list[int], widths: list[int]) -> NormalBlocks:
            return NormalBlocks([rngs.get(f"sensors/{names[i]}/{sensor}") for i in robots], widths)

        control_hz = world.sim.control_hz
        rings = {i: s.ring for i, s in enumerate(suites) if s.ring is not None}
        ring_robots = list(rings)
        self.ring = _RayGroup(
            ring_robots,
            [ring_yaws(ring) for ring in rings.values()],
            [ring.range_m for ring in rings.values()],
            [ring.noise_std for ring in rings.values()],
            [max(1, round(control_hz / ring.rate_hz)) for ring in rings.values()],
        )
        irs = {i: s.ir for i, s in enumerate(suites) if s.ir is not None}
        ir_robots = list(irs)
        self.ir = _RayGroup(
            ir_robots,
            [np.array(IR_YAWS_RAD) for _ in ir_robots],
            [ir.range_m for ir in irs.values()],
            [ir.noise_std for ir in irs.values()],
            [1 for _ in ir_robots],
        )
        everyone = list(range(len(suites)))
        self._noise_ring = streams("ring", ring_robots, self.ring.counts.tolist())
        self._noise_ir = streams("ir", ir_robots, self.ir.counts.tolist())
        self._noise_accel = streams("accel", everyone, [2] * len(everyone))
        self._noise_gps = streams("gps", everyone, [2] * len(everyone))
        n = len(suites)
        self._gps_next_t = np.zeros(n)
        self._prev_velocity: np.ndarray | None = None
        self._prev_wheels: np.ndarray | None = None
        self._counted = np.zeros((n, 2))  # wheel rotation the encoders have counted (rad)
        self._prev_t = 0.0
        self._slip = _SlipTable(suites)
        accel = [s.accelerometer for s in suites]
        none = (0.0, 0.0)
        self._accel_specs = (  # fitted?, bias, bias drift, noise: per robot, as arrays
            [a is not None for a in accel],
            np.array([a.bias if a else none for a in accel], dtype=float).reshape(-1, 2),
            np.array([a.bias_drift if a else none for a in accel], dtype=float).reshape(-1, 2),
            np.array([a.noise_std if a else 0.0 for a in accel], dtype=float),
        )
        self._tick = 0
        self._range_bearing = RangeBearingSensor(world, rngs)
        gps = [s.gps for s in suites]
        outages = [(i, w) for i, g in enumerate(gps) if g is not None for w in g.outages]
        self._gps_specs = (  # fitted?, fix period, noise: per robot; outage windows, flat
            np.array([g is not None for g in gps], dtype=bool),
            np.array([1.0 / g.rate_hz if g else 0.0 for g in gps], dtype=float),
            np.array([g.noise_std if g else 0.0 for g in gps], dtype=float),
            (
                np.array([i for i, _ in outages], dtype=np.intp),
                np.array([w[0] for _, w in outages], dtype=float),
                np.array([w[1] for _, w in outages], dtype=float),
            ),
        )

    def read(self, truth: TruthState, t: float) -> SensorFrame:
        """All robots' readings for the tick at sim time ``t``."""
        ring, ir = self._scan(truth)
        frame = SensorFrame(
            encoders=self._encoders(truth),
            accel=self._accelerometers(truth, t),
            gps=self._gps(truth, t),
            ir=ir,
            ring=ring,
            range_bearing=self._range_bearing.read(truth),
        )
        self._tick += 1
        self._prev_t = t
        return frame

    def _scan(self, truth: TruthState) -> tuple[list[RangeScan | None], list[RangeScan | None]]:
        """Ring and IR scans of every robot whose sensor is due, from one batched ray test."""
        out: list[list[RangeScan | None]] = []
        for group, (robot_due, ranges, hits) in zip(
            (self.ring, self.ir), self._scan_arrays(truth), strict=True
        ):
            scans: list[RangeScan | None] = [None] * self.engine.n_robots
            out.append(scans)
            if not group.robots:
                continue
            per_robot = zip(
                group.robots,
                robot_due,
                group.per_robot(ranges),
                group.per_robot(hits),
                group.yaws,
                group.ranges,
                strict=True,
            )
            for robot_index, is_due, r, h, yaws, max_range in per_robot:
                if is_due:
                    scans[robot_index] = RangeScan(yaws, r, h, max_range, RAY_ORIGIN_M)
        return out[0], out[1]

    def _scan_arrays(self, truth: TruthState) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """Per group (ring, IR): which of its robots scan this tick and every ray's range and
        hit, flat in the group's ray order (rays of robots not due: meaningless)."""
        groups = ((self.ring, self._noise_ring), (self.ir, self._noise_ir))
        due = [g.due_robots(self._tick) for g, _ in groups]
        # Per group with rays: None when all its robots scan (its arrays as they are), else
        # which of its rays are due.
        masks = [
            None if d.all() else np.repeat(d, g.counts)
            for (g, _), d in zip(groups, due, strict=True)
        ]
        parts = []
        for (group, _), mask in zip(groups, masks, strict=True):
            if group.robots:
                columns = (*group.geometry(truth), group.length, group.owner)
                parts.append(columns if mask is None else tuple(c[mask] for c in columns))
        if len(parts) == 1:  # one kind of ray sensor (the common case): no copies
            origins, directions, headings, lengths, owners = parts[0]
        else:
            origins, directions, headings, lengths, owners = (
                np.concatenate(c) for c in zip(*(parts or [_NO_RAYS]), strict=True)
            )
        fractions = self.engine.cast_rays(
            origins, directions, lengths, owners, truth.xy, headings=headings
        )
        out = []
        offset = 0
        for (group, noise), robot_due, mask in zip(groups, due, masks, strict=True):
            if not group.robots:
                out.append((robot_due, np.zeros(0), np.zeros(0, dtype=bool)))
                continue
            if mask is None:
                count = len(group.owner)
                frac = fractions[offset : offset + count]
            else:
                count = int(mask.sum())
                frac = np.ones(len(mask))
                frac[mask] = fractions[offset : offset + count]
            offset += count
            hits = frac < 1.0
            noisy = frac * group.length + noise.next() * group.noise
            ranges = np.where(hits, np.minimum(np.maximum(noisy, 0.0), group.length), group.length)
            out.append((robot_due, ranges, hits))
        return out

    def read_arrays(self, truth: TruthState, t: float) -> ArrayFrame:
        """The readings batched stacks use, as arrays over robots (what :meth:`read` gives,
        drawn from the same streams in the same order, without one object per robot).

        Only for worlds whose ranging rings all have the same number of rays and whose robots
        have no range-and-bearing sensor (:meth:`arrays_supported`)."""
        ring_scan, ir_scan = self._scan_arrays(truth)
        ticks = self._encoder_ticks(truth)
        # No batched stack reads the accelerometer: its noise is passed over (a later read()
        # draws what it would have), its velocity memory kept.
        self._noise_accel.skip()
        self._prev_velocity = truth.velocity.copy()
        gps = self._gps_rows(truth, t)
        self._tick += 1
        self._prev_t = t
        n, ring = len(self.suites), self.ring
        angles = ring.yaws[0] if ring.robots else np.zeros(0)
        ir = self.ir.rows(n, *ir_scan, rays=len(IR_YAWS_RAD))
        return ArrayFrame(ticks, self.ticks_per_rev, gps, *ring.rows(n, *ring_scan), angles, *ir)

    def arrays_supported(self) -> bool:
        """Whether :meth:`read_arrays` can stand for :meth:`read` in this world."""
        counts = self.ring.counts
        same_rings = not len(counts) or (
            (counts == counts[0]).all()
            and all(np.array_equal(y, self.ring.yaws[0]) for y in self.ring.yaws)
        )
        return bool(same_rings and not len(self._range_bearing.receivers))

    def _encoders(self, truth: TruthState) -> list[EncoderReading]:
        """Cumulative ticks of the rotation counted since the first reading (slip scales it)."""
        ticks = self._encoder_ticks(truth)
        return [
            EncoderReading(int(left), int(right), int(tpr))
            for (left, right), tpr in zip(ticks, self.ticks_per_rev, strict=True)
        ]

    def _encoder_ticks(self, truth: TruthState) -> np.ndarray:
        """(N, 2) cumulative [left, right] encoder ticks."""
        if self._prev_wheels is not None:
            turned = truth.wheel_angles - self._prev_wheels
            if self._slip.any:  # (x * 1.0 is x: without slips the scale is left out)
                turned = turned * self._slip.factors(self._prev_t)
            self._counted += turned
        self._prev_wheels = truth.wheel_angles.copy()
        turns = self._counted / (2.0 * math.pi)
        return np.floor(turns * self.ticks_per_rev[:, None]).astype(int)

    def _accelerometers(self, truth: TruthState, t: float) -> list[AccelReading | None]:
        rows = self._accelerometer_rows(truth, t).tolist()
        fitted = self._accel_specs[0]
        return [
            AccelReading(forward=f, lateral=l) if has else None
            for (f, l), has in zip(rows, fitted, strict=True)
        ]

    def _accelerometer_rows(self, truth: TruthState, t: float) -> np.ndarray:
        """(N, 2) [forward, lateral] readings (meaningless where none is fitted)."""
        if self._prev_velocity is None:
            accel_world = np.zeros_like(truth.velocity)
        else:
            accel_world = (truth.velocity - self._prev_velocity) / self.control_dt
        self._prev_velocity = truth.velocity.copy()
        c, s = np.cos(truth.yaw), np.sin(truth.yaw)
        forward = accel_world[:, 0] * c + accel_world[:, 1] * s
        lateral = -accel_world[:, 0] * s + accel_world[:, 1] * c
        noise = self._noise_accel.next().reshape(-1, 2)
        fitted, bias, drift, std = self._accel_specs
        return np.column_stack([forward, lateral]) + (bias + drift * t) + std[:, None] * noise

    def _gps_rows(self, truth: TruthState, t: float) -> np.ndarray:
        """(N, 2) GPS fixes, NaN rows where there is none this tick.

        A fitted receiver fixes when its next fix time has come (then the next is one period
        later, outage or not) and no outage window holds ``t``."""
        noise = self._noise_gps.next().reshape(-1, 2)
        fitted, period, std, outages = self._gps_specs
        due = fitted & ~(t + 1e-9 < self._gps_next_t)
        robot, start, end = outages
        fix = due
        if len(robot):
            out = np.zeros(len(due), dtype=bool)
            out[robot[(start - 1e-9 <= t) & (t < end - 1e-9)]] = True
            fix = due & ~out
        if fix.all():  # every robot fixes (row by row the same sums, without the masks)
            self._gps_next_t += period
            return truth.xy + std[:, None] * noise
        self._gps_next_t[due] += period[due]
        rows = np.full((len(due), 2), np.nan)
        rows[fix] = truth.xy[fix] + std[fix, None] * noise[fix]
        return rows

    def _gps(self, truth: TruthState, t: float) -> list[GpsFix | None]:
        rows = self._gps_rows(truth, t)
        fix = ~np.isnan(rows[:, 0])
        return [
            GpsFix(x=x, y=y, t=t) if has else None
            for (x, y), has in zip(rows.tolist(), fix.tolist(), strict=True)
        ]


# The columns of a group without rays: origins, directions, headings, lengths, owners.
_NO_RAYS = (np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0), np.zeros(0), np.zeros(0, dtype=int))


class _SlipTable:
    """Every robot's encoder-slip windows, flattened so one tick's factors are one lookup."""

    def __init__(self, suites: list[SensorSuiteSpec]) -> None:
        slips = [(i, s) for i, suite in enumerate(suites) for s in suite.encoders.slip]
        self.shape = (len(suites), 2)
        self.robot = np.array([i for i, _ in slips], dtype=int)
        self.wheel = np.array([0 if s.wheel == "left" else 1 for _, s in slips], dtype=int)
        self.factor = np.array([s.factor for _, s in slips], dtype=float)
        self.start = np.array([s.start_s for _, s in slips], dtype=float)
        self.end = np.array([s.end_s for _, s in slips], dtype=float)
        self.any = bool(slips)

    def factors(self, t: float) -> np.ndarray:
        """(N, 2) scale of each wheel's counted rotation for the tick that starts at ``t``."""
        out = np.ones(self.shape)
        active = (self.start - 1e-9 <= t) & (t < self.end - 1e-9)
        np.multiply.at(out, (self.robot[active], self.wheel[active]), self.factor[active])
        return out


def ring_yaws(spec) -> np.ndarray:
    """Ray yaws of a ranging ring: explicit angles, or ``rays`` spread evenly over ``fov``."""
    if spec.angles is not None:
        return np.asarray(spec.angles, dtype=float)
    if spec.fov >= 2.0 * math.pi - 1e-9:
        return np.linspace(-math.pi, math.pi, spec.rays, endpoint=False)
    return np.linspace(-0.5 * spec.fov, 0.5 * spec.fov, spec.rays)
