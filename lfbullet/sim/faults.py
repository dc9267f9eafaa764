"""Fault injection: a world's ``faults:`` applied to observations, commands and the radio.

The loop asks this layer, each control tick, what the faults change (docs/hybrid.md):

- on what a robot observes (:meth:`FaultLayer.observation`): a ``sensor_dropout`` empties that
  field of the :class:`~lfbullet.core.types.Observation` (``None``; the encoders hold their last
  counts), a ``radio_blackout`` empties the inbox, a removed robot observes nothing;
- on what its motors do (:meth:`FaultLayer.wheels`): ``motor_failure`` stops both wheels,
  ``wheel_failure`` scales one wheel's commanded speed (0: stuck), ``speed_limit`` scales both
  wheels down together (the arc is kept) so neither exceeds a share of the top speed. On a
  robot with ``drive: torque`` (its commands are torques) the same faults act on the torques:
  failed motors give no torque (the wheels roll freely), a stuck wheel (factor 0) is braked (a
  torque up to the motor bound against its turning), a weakened wheel gets ``factor`` of its
  torque, and ``speed_limit`` is the battery's sagging
  back-EMF limit: the driving torque falls linearly to zero as the wheel reaches the capped
  speed, τ ← τ·max(0, 1 − |ω|/ω_cap) while τ drives the wheel the way it turns (braking is not
  limited), and a wheel already faster than ω_cap is braked back to it;
- on the radio (:meth:`FaultLayer.can_send`): a blacked-out or removed robot sends nothing;
- on the world (:meth:`FaultLayer.removals`): ``robot_removed`` takes the body out.

Agents are never told about faults: they meet them only as missing or stale data in their
observation and as a robot that does not move as commanded, as real firmware would.
"""

from __future__ import annotations

from dataclasses import asdict, replace
from typing import Any

import numpy as np

from lfbullet.core.robot_model import EPUCK
from lfbullet.core.types import EncoderReading, Observation
from lfbullet.world.spec import FaultSpec, WorldSpec

_EPS = 1e-9
BRAKE_RAMP_RAD_S = 12.0  # braking torque = bound × ω / this: a damper the 20 Hz loop holds steady


class FaultLayer:
    """The faults of one world, looked up per tick as boolean masks over faults and robots."""

    def __init__(self, world: WorldSpec) -> None:
        names = [r.name for r in world.robots]
        self.faults = world.faults
        n, f = len(names), len(self.faults)
        self._n = n
        self._hits = np.zeros((f, n), dtype=bool)  # fault k concerns robot i
        for k, fault in enumerate(self.faults):
            self._hits[k] = [fault.robot in (None, name) for name in names]
        self._start = np.array([x.start_s for x in self.faults], dtype=float)
        self._end = np.array(
            [np.inf if x.end_s is None else x.end_s for x in self.faults], dtype=float
        )
        self._kind = np.array([x.kind for x in self.faults], dtype=object)
        self._removed = np.zeros(n, dtype=bool)
        self._held: list[EncoderReading | None] = [None] * n
        self._now = np.zeros(f, dtype=bool)
        self._masks: dict[tuple[str, str | None, Any], np.ndarray] = {}  # this tick's, by query
        self._torque = np.array([r.drive == "torque" for r in world.robots], dtype=bool)
        self._motor_kinds = np.isin(self._kind, ["motor_failure", "wheel_failure", "speed_limit"])
        self._angles: np.ndarray | None = None  # wheel angles at the previous call (torque)
        self._t = 0.0

    def begin_tick(self, t: float) -> None:
        """Evaluate which faults are active during the control tick starting at ``t``."""
        if not self.faults:  # nothing is ever active: the masks stay all-clear
            return
        self._now = (self._start - _EPS <= t) & (t < self._end - _EPS)
        self._masks = {}

    def _robots(self, kind: str, option: str | None = None, value: Any = None) -> np.ndarray:
        """(N,) robots under an active fault of ``kind`` (with ``option == value`` if given).

        Computed once per tick and query: the loop asks for every robot, so recomputing would
        cost O(N) per robot, O(N²) per tick.
        """
        key = (kind, option, value)
        if key not in self._masks:
            self._masks[key] = self._mask(kind, option, value)
        return self._masks[key]

    def _mask(self, kind: str, option: str | None, value: Any) -> np.ndarray:
        active = self._now & (self._kind == kind)
        if option is not None:
            active &= np.array([getattr(x, option) == value for x in self.faults], dtype=bool)
        return np.any(self._hits[active], axis=0) if self.faults else np.zeros(self._n, bool)

    def removals(self) -> list[int]:
        """Robots to take out of the world now (each reported once)."""
        due = self._robots("robot_removed") & ~self._removed
        self._removed |= due
        return [int(i) for i in np.flatnonzero(due)]

    @property
    def removed(self) -> np.ndarray:
        return self._removed.copy()

    def observation(self, index: int, obs: Observation) -> Observation | None:
        """What robot ``index`` really observes this tick (None: it is gone and does not think)."""
        if not self.faults:
            return obs
        if self._removed[index]:
            return None
        changes: dict[str, Any] = {}
        for sensor in ("ring", "ir", "gps", "accelerometer"):
            if self._robots("sensor_dropout", "sensor", sensor)[index]:
                changes["accel" if sensor == "accelerometer" else sensor] = None
        if self._robots("sensor_dropout", "sensor", "encoders")[index]:
            held = self._held[index]
            changes["encoders"] = held if held is not None else obs.encoders
        self._held[index] = changes.get("encoders", obs.encoders)
        if self._robots("radio_blackout")[index]:
            changes["inbox"] = ()
        return replace(obs, **changes) if changes else obs

    def can_send(self, index: int) -> bool:
        return not (self._removed[index] or self._robots("radio_blackout")[index])

    def wheels(
        self,
        left: np.ndarray,
        right: np.ndarray,
        wheel_angles: np.ndarray | None = None,
        t: float = 0.0,
    ) -> tuple[np.ndarray, np.ndarray]:
        """The wheel speeds (rad/s, all robots) the motors deliver for the commanded ones — or,
        for torque-driven robots, the torques (N m). ``wheel_angles`` (N, 2) at sim time ``t``
        (the tick's truth) give the torque-driven wheels' speeds."""
        if not self.faults:  # the motors deliver what was commanded
            return np.array(left, dtype=float), np.array(right, dtype=float)
        torque = self._torque
        if torque.any():
            speeds = self._wheel_speeds(wheel_angles, t)
            if (self._now & self._motor_kinds).any():
                return self._torques(left, right, speeds)
        wheels = np.column_stack([left, right]).astype(float)
        for k in np.flatnonzero(self._now & (self._kind == "wheel_failure")):
            fault = self.faults[k]
            wheels[self._hits[k], 0 if fault.wheel == "left" else 1] *= fault.factor
        for k in np.flatnonzero(self._now & (self._kind == "speed_limit")):
            cap = float(self.faults[k].factor) * EPUCK.max_wheel_speed
            peak = np.max(np.abs(wheels), axis=1)
            scale = np.where(peak > cap, cap / np.maximum(peak, _EPS), 1.0)
            wheels[self._hits[k]] *= scale[self._hits[k], None]
        wheels[self._robots("motor_failure") | self._removed] = 0.0
        return wheels[:, 0], wheels[:, 1]

    def _wheel_speeds(self, angles: np.ndarray | None, t: float) -> np.ndarray:
        """(N, 2) wheel speeds (rad/s) from the change of the wheel angles since the last call."""
        if angles is None:
            return np.zeros((self._n, 2))
        angles = np.asarray(angles, dtype=float)
        previous, dt = self._angles, t - self._t
        self._angles, self._t = angles.copy(), t
        if previous is None or dt <= _EPS:
            return np.zeros_like(angles)
        turned = np.remainder(angles - previous + np.pi, 2 * np.pi) - np.pi  # angles may wrap
        return turned / dt

    def _torques(
        self, left: np.ndarray, right: np.ndarray, speeds: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Commands with the motor faults applied: speeds for velocity-driven robots (as in
        :meth:`wheels`), torques for torque-driven ones (see the module docstring)."""
        command = np.column_stack([left, right]).astype(float)
        torque = self._torque
        limit = EPUCK.max_wheel_torque_nm
        # Brake: the most the motor can give against the turning, ramped in near standstill.
        brake = -limit * np.clip(speeds / BRAKE_RAMP_RAD_S, -1.0, 1.0)
        stuck = np.zeros_like(command, dtype=bool)
        for k in np.flatnonzero(self._now & (self._kind == "wheel_failure")):
            fault = self.faults[k]
            side = 0 if fault.wheel == "left" else 1
            command[self._hits[k], side] *= fault.factor
            if fault.factor == 0.0:
                stuck[self._hits[k] & torque, side] = True
        for k in np.flatnonzero(self._now & (self._kind == "speed_limit")):
            hit = self._hits[k]
            cap = float(self.faults[k].factor) * EPUCK.max_wheel_speed
            peak = np.max(np.abs(command), axis=1)
            scale = np.where(peak > cap, cap / np.maximum(peak, _EPS), 1.0)
            velocity = hit & ~torque
            command[velocity] *= scale[velocity, None]
            driving = (command * speeds > 0) & (hit & torque)[:, None]
            back_emf = np.clip(1.0 - np.abs(speeds) / max(cap, _EPS), 0.0, 1.0)
            command = np.where(driving, command * back_emf, command)
            # Past the cap (it was faster when the fault began, or rolls downhill) the motor
            # brakes back to it, as a motor driven past its no-load speed does.
            over = np.clip((np.abs(speeds) - cap) / BRAKE_RAMP_RAD_S, 0.0, 1.0)
            slowing = -limit * np.sign(speeds) * over
            command = np.where((hit & torque)[:, None] & (over > 0), slowing, command)
        command = np.where(stuck, brake, command)
        command[self._robots("motor_failure") | self._removed] = 0.0  # dead motors: no torque
        return command[:, 0], command[:, 1]


def fault_log(faults: tuple[FaultSpec, ...]) -> list[dict[str, Any]]:
    """The results-file view of a world's faults: each entry with the options it sets."""
    return [{k: v for k, v in asdict(f).items() if v is not None} for f in faults]
