"""Typed values that cross module boundaries (docs/architecture.md §1, §3).

Everything here is frozen: a value handed from the simulation to an agent, or from an agent back
to the loop, cannot be mutated on the way. Units are SI; angles are radians; the robot frame is
REP-103 (x forward, y left).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

TWO_PI = 2.0 * math.pi


def wrap_angle(angle: float) -> float:
    """Wrap one angle into (-pi, pi]; the single wrapping helper of the package."""
    wrapped = math.remainder(angle, TWO_PI)
    return math.pi if wrapped == -math.pi else wrapped


def wrap_angles(angles: np.ndarray) -> np.ndarray:
    """Vectorised :func:`wrap_angle` for arrays of angles."""
    wrapped = np.remainder(np.asarray(angles, dtype=float) + math.pi, TWO_PI) - math.pi
    return np.where(wrapped == -math.pi, math.pi, wrapped)


@dataclass(frozen=True, slots=True)
class Pose2D:
    """Planar pose in the world frame: position (m) and yaw (rad, in (-pi, pi])."""

    x: float
    y: float
    yaw: float

    @property
    def xy(self) -> np.ndarray:
        return np.array([self.x, self.y])


@dataclass(frozen=True, slots=True)
class Twist:
    """Unicycle command: forward speed v (m/s) and turn rate omega (rad/s, positive = left)."""

    v: float
    omega: float


@dataclass(frozen=True, slots=True)
class WheelCommand:
    """Wheel angular velocities (rad/s); produced only by :mod:`lfbullet.control.wheels`."""

    left: float
    right: float


@dataclass(frozen=True, slots=True)
class TorqueCommand:
    """Wheel torques (N m, positive drives forward) for a robot with ``drive: torque``.

    The motors clip each to their bound; a velocity-driven robot refuses this command and a
    torque-driven one refuses a :class:`WheelCommand`.
    """

    left: float
    right: float


DriveCommand = WheelCommand | TorqueCommand
"""What an agent may send its wheels: the robot's drive mode decides which one."""


@dataclass(frozen=True, slots=True)
class RangeScan:
    """One reading of a ranging ring (or the IR ring) in the robot frame.

    ``angles`` are the ray yaws (rad, robot frame), ``ranges`` the measured distances (m, noisy,
    equal to ``max_range_m`` where nothing was hit) and ``hits`` whether each ray hit anything.
    Rays start on the body rim, ``origin_radius_m`` from the robot centre (where the e-puck's
    sensors sit), so an obstacle point lies at ``origin_radius_m + range`` along each ray.
    """

    angles: np.ndarray
    ranges: np.ndarray
    hits: np.ndarray
    max_range_m: float
    origin_radius_m: float = 0.0


@dataclass(frozen=True, slots=True)
class EncoderReading:
    """Cumulative wheel-encoder ticks since the start of the run."""

    left_ticks: int
    right_ticks: int
    ticks_per_rev: int


@dataclass(frozen=True, slots=True)
class AccelReading:
    """Body-frame linear acceleration (m/s^2): forward (x) and lateral (y), noisy and biased."""

    forward: float
    lateral: float


@dataclass(frozen=True, slots=True)
class GpsFix:
    """A GPS position fix (m, world frame) taken at sim time ``t`` (s)."""

    x: float
    y: float
    t: float


@dataclass(frozen=True, slots=True)
class Message:
    """A radio message as received: who sent it, when (sim time, s) and its payload (one of the
    frozen message kinds of :mod:`lfbullet.agents.messages`, or a user stack's own)."""

    sender: str
    sent_t: float
    payload: object


class RangeBearing(NamedTuple):
    """One radio ping heard by the range-and-bearing sensor: who sent it, how far (m) and at
    which bearing (rad, robot frame, in (-pi, pi], positive = left of the robot's heading)."""

    id: str
    range_m: float
    bearing: float


@dataclass(frozen=True, slots=True)
class TeamView:
    """What a robot's firmware is told about its team when it is built (world-file facts).

    ``slot`` is this robot's place relative to its leader in the world frame (the formation
    metric's target; ``None`` for the leader and for flock members); ``neighbours`` lists the
    robots whose pings the Laplacian law uses, each with its desired range (m); ``friend`` is the
    Mataric (friend, range m, bearing rad) target; ``goal`` the team's migration goal;
    ``other_leaders`` the leaders of the other teams (for the crossing give-way rule);
    ``mate_slots`` (the leader's only) every team mate's slot, for formation feedback.
    """

    name: str
    leader: str | None
    members: tuple[str, ...]
    goal: tuple[float, float] | None = None
    goal_tolerance: float = 0.05
    slot: tuple[float, float] | None = None
    neighbours: tuple[tuple[str, float], ...] = ()
    neighbour_offsets: tuple[tuple[str, float, float], ...] = ()
    friend: tuple[str, float, float] | None = None
    other_leaders: tuple[str, ...] = ()
    mate_slots: tuple[tuple[str, float, float], ...] = ()


@dataclass(frozen=True, slots=True)
class Observation:
    """Everything one robot's firmware may read in one control tick: on-board data only.

    It holds no ground truth by construction. ``goal`` is the mission target the robot was
    given (a world-file fact, not a measurement); ``gps`` is None between fixes; sensors the
    world does not fit to this robot are None. ``range_bearing`` holds the pings the robot's
    range-and-bearing sensor heard this tick (ids, ranges and bearings — never positions).
    """

    t: float
    dt: float
    name: str
    role: str
    encoders: EncoderReading
    accel: AccelReading | None = None
    gps: GpsFix | None = None
    ir: RangeScan | None = None
    ring: RangeScan | None = None
    inbox: tuple[Message, ...] = ()
    goal: tuple[float, float] | None = None
    range_bearing: tuple[RangeBearing, ...] = ()


@dataclass(frozen=True, slots=True)
class AgentOutput:
    """What an agent returns from one tick.

    ``command`` drives the wheels (a :class:`WheelCommand`, or a :class:`TorqueCommand` for a
    torque-driven robot); ``broadcast`` (if any) is sent over the radio; ``mode`` names
    the active behaviour for the trajectory log and HUD; ``estimate`` is the agent's own pose
    belief (logged beside the truth, never fed back into the simulation); ``status`` lets a
    planner declare ``"failed"`` so the run reports it instead of running out the clock;
    ``warnings`` are notes for results.json (each kept once per run), such as a radio message
    the stack could not read.
    """

    command: DriveCommand
    broadcast: object | None = None
    mode: str = ""
    estimate: Pose2D | None = None
    status: str = "ok"
    stats: dict[str, float] = field(default_factory=dict)
    warnings: tuple[str, ...] = ()
