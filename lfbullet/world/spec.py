"""WorldSpec: the validated, frozen form of a world file (docs/architecture.md §5, contract).

Each field carries its documentation in ``metadata`` (``doc`` and ``unit``), so the loader can
report "did you mean" for unknown keys and ``docs/world_format.md`` is generated from these very
classes (``python -m lfbullet.world.docs``) and cannot drift from them.
Nothing downstream of the loader ever sees a dict from YAML.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

from lfbullet.core.layout import ArenaSpec, MotionSpec, ObstacleSpec, Vec2
from lfbullet.core.robot_model import EPUCK, RingSpec
from lfbullet.core.schema import spec_field
from lfbullet.core.types import Pose2D
from lfbullet.estimation.registry import DEFAULT_ESTIMATOR
from lfbullet.world.sensor_spec import (
    AccelSpec,
    EncoderSlipSpec,
    EncoderSpec,
    GpsSpec,
    IrSpec,
    RadioSpec,
    RangeBearingSpec,
    SensorSuiteSpec,
)
from lfbullet.world.team_spec import FormationSpec, FriendSpec, TeamSpec

MAX_DURATION_S = 1e5
MAX_PHYSICS_HZ = 10_000

# The arena, obstacle and ring specs are plain values of the lowest layer (lfbullet.core.layout,
# lfbullet.core.robot_model) so that on-board planners can take them, the sensor and formation
# specs live in sensor_spec.py and team_spec.py; all are re-exported here as the world's schema.
__all__ = [
    "AccelSpec",
    "AgentSpec",
    "ArenaSpec",
    "DisturbanceSpec",
    "EncoderSlipSpec",
    "EncoderSpec",
    "FaultSpec",
    "FormationSpec",
    "FriendSpec",
    "GoalSpec",
    "GpsSpec",
    "IrSpec",
    "MAX_WHEEL_TORQUE_NM",
    "MotionSpec",
    "ObstacleSpec",
    "PayloadSpec",
    "RadioSpec",
    "RangeBearingSpec",
    "RenderSpec",
    "RewardSpec",
    "RingSpec",
    "RlSpec",
    "RobotGroupSpec",
    "RobotSpec",
    "SensorSuiteSpec",
    "SimSpec",
    "TeamSpec",
    "Vec2",
    "WorldSpec",
]


@dataclass(frozen=True)
class SimSpec:
    physics_hz: int = spec_field(
        240, doc="physics steps per second", unit="Hz", gt=0, le=MAX_PHYSICS_HZ
    )
    control_hz: int = spec_field(
        20, doc="control ticks per second; must divide physics_hz exactly", unit="Hz", gt=0
    )
    duration_s: float = spec_field(
        60.0, doc="longest a run may last (sim time)", unit="s", gt=0.0, le=MAX_DURATION_S
    )
    stop: Literal["leader_at_goal", "all_at_goal", "any_at_goal", "duration"] = spec_field(
        "leader_at_goal",
        doc="when a run ends before duration_s: leader_at_goal (with formation teams: every team "
        "leader at its team's goal), all_at_goal, any_at_goal (the first robot there: for teams "
        "that elect their leader on board) or duration",
    )
    engine: Literal["dynamic", "kinematic"] = spec_field(
        "dynamic",
        doc="dynamic: pybullet wheels, contacts and friction; kinematic: unicycle motion with "
        "exact plan-view collisions in numpy, for hundreds to thousands of robots "
        "(docs/kinematic.md)",
    )

    @property
    def control_dt(self) -> float:
        """The control period (s): 1 / control_hz."""
        return 1.0 / self.control_hz

    @property
    def physics_dt(self) -> float:
        """The physics step (s): 1 / physics_hz."""
        return 1.0 / self.physics_hz


@dataclass(frozen=True)
class GoalSpec:
    position: Vec2 = spec_field(doc="goal position in the world frame", unit="m")
    tolerance: float = spec_field(
        0.05, doc="a robot is at the goal when its centre is this close", unit="m", gt=0.0
    )


MAX_WHEEL_TORQUE_NM = EPUCK.max_wheel_torque_nm  # N m, the bound of a disturbance too


@dataclass(frozen=True)
class PayloadSpec:
    """Extra mass and yaw inertia carried at the robot's centre of mass (an unmodelled load)."""

    mass_kg: float = spec_field(
        0.0, doc="extra mass (the e-puck's own is 0.15 kg)", unit="kg", ge=0.0, le=1.0
    )
    inertia_kgm2: float = spec_field(
        0.0,
        doc="extra moment of inertia about the vertical axis (the body's own is 8.9e-5)",
        unit="kg m^2",
        ge=0.0,
        le=1e-3,
    )


@dataclass(frozen=True)
class DisturbanceSpec:
    """A bounded torque disturbance τ̄d on the wheels: it acts against their forward rolling.

    Under ``drive: torque`` it subtracts from the commanded torques; under ``drive: velocity``
    the speed-holding motor fights it with its bounded torque.
    """

    kind: Literal["constant", "sinusoidal", "noise"] = spec_field(
        doc="constant; sinusoidal (amplitude · sin 2πft); noise (uniform within ±amplitude, "
        "redrawn every hold_s, seeded)"
    )
    left_nm: float = spec_field(
        0.0,
        doc="left wheel: the constant value, sine amplitude or noise bound",
        unit="N m",
        ge=-MAX_WHEEL_TORQUE_NM,
        le=MAX_WHEEL_TORQUE_NM,
    )
    right_nm: float = spec_field(
        0.0,
        doc="right wheel: the constant value, sine amplitude or noise bound",
        unit="N m",
        ge=-MAX_WHEEL_TORQUE_NM,
        le=MAX_WHEEL_TORQUE_NM,
    )
    frequency_hz: float = spec_field(0.5, doc="sinusoidal: frequency", unit="Hz", gt=0.0, le=100.0)
    hold_s: float = spec_field(
        0.1, doc="noise: how long each draw is held", unit="s", gt=0.0, le=1000.0
    )


@dataclass(frozen=True)
class RobotSpec:
    name: str = spec_field(doc="unique robot name")
    role: str = spec_field(doc="leader, follower, wanderer, ... (chooses the agents entry)")
    pose: Pose2D = spec_field(doc="start pose [x, y, yaw]", unit="m, m, rad")
    drive: Literal["velocity", "torque"] = spec_field(
        "velocity",
        doc="velocity: wheel motors hold commanded speeds; torque: wheels take bounded torques "
        "(the role's stack must be a torque stack)",
    )
    payload: PayloadSpec | None = spec_field(None, doc="extra mass and inertia carried")
    disturbance: tuple[DisturbanceSpec, ...] = spec_field(
        (),
        doc="torque disturbance τ̄d on the wheels: terms summed, |τ̄d| per wheel at most the "
        "motor bound 0.005 N m",
    )


MAX_GROUP_ROBOTS = 20_000  # the kinematic engine's limit (lfbullet.world.checks)


@dataclass(frozen=True)
class RobotGroupSpec:
    """Many robots of one role in one entry, placed by a layout (IR-SIM's ``number`` +
    ``distribution``, ARGoS's ``distribute``); expanded into ``robots`` when the world loads."""

    name: str = spec_field(
        doc="name prefix: the group's robots are <name>0, <name>1, ... (in layout order)"
    )
    role: str = spec_field(doc="role of every robot of the group (chooses the agents entry)")
    count: int = spec_field(doc="number of robots", gt=0, le=MAX_GROUP_ROBOTS)
    layout: Literal["grid", "random", "circle"] = spec_field(
        "grid",
        doc="grid: rows of `columns` robots `spacing_m` apart, centred on `center`, filled from "
        "the lower left; random: uniform in `region` around `center`, at least `spacing_m` "
        "between centres and clear of obstacles (fixed by `seed`); circle: evenly on a circle "
        "of `radius_m` around `center`, the first on its +x side, counter-clockwise",
    )
    center: Vec2 = spec_field((0.0, 0.0), doc="centre of the layout", unit="m")
    spacing_m: float = spec_field(
        0.1,
        doc="grid: distance between neighbours; random: least distance between centres",
        unit="m",
        gt=0.0,
        le=1000.0,
    )
    columns: int | None = spec_field(
        None, doc="grid: robots per row (null: the smallest square)", gt=0, le=MAX_GROUP_ROBOTS
    )
    region: Vec2 | None = spec_field(
        None, doc="random: width and height of the region (null: the whole arena)", unit="m"
    )
    radius_m: float | None = spec_field(
        None,
        doc="circle: radius (null: neighbours `spacing_m` apart along the circle)",
        unit="m",
        gt=0.0,
        le=1000.0,
    )
    yaw: float = spec_field(
        0.0, doc="start heading of every robot (circle: added to the outward direction)", unit="rad"
    )
    seed: int = spec_field(
        0, doc="random: seed of the layout (part of the world, not of the run's --seed)", ge=0
    )
    drive: Literal["velocity", "torque"] = spec_field(
        "velocity", doc="as robots[i].drive, for every robot of the group"
    )


RAYS_AUTO_MAX_ROBOTS = 32  # beyond this the ray log would dominate a swarm run's trajectory


@dataclass(frozen=True)
class RenderSpec:
    camera: str = spec_field(
        "overhead", doc="video camera: overhead, chase:NAME or robot:NAME; --camera overrides"
    )
    size: tuple[int, int] = spec_field(
        (640, 480), doc="video frame width and height (even); --size overrides", unit="px"
    )
    fps: int = spec_field(30, doc="video frames per second of sim time; --fps overrides", unit="Hz")
    renderer: Literal["auto", "tiny", "egl"] = spec_field(
        "auto", doc="tiny (CPU TinyRenderer), egl (pybullet EGL plugin), auto (egl if a GPU)"
    )
    rays: Literal["auto", "on", "off"] = spec_field(
        "auto",
        doc="log every robot's ranging-ring readings in trajectory.csv (ring_m), so chase and "
        f"robot videos draw the camera robot's rays and hits; auto: on for at most "
        f"{RAYS_AUTO_MAX_ROBOTS} robots",
    )

    def records_rays(self, robots: int) -> bool:
        """Whether a run of ``robots`` robots logs its ring readings."""
        return self.rays == "on" or (self.rays == "auto" and robots <= RAYS_AUTO_MAX_ROBOTS)


FaultKind = Literal[
    "motor_failure",
    "robot_removed",
    "radio_blackout",
    "sensor_dropout",
    "wheel_failure",
    "speed_limit",
]


@dataclass(frozen=True)
class FaultSpec:
    """One injected fault: what fails, on which robot, from when to when (docs/hybrid.md)."""

    kind: FaultKind = spec_field(
        doc="motor_failure (motors stop; firmware and radio go on), robot_removed (taken out of "
        "the world: no body, sensing, radio or firmware), radio_blackout (sends and receives "
        "nothing), sensor_dropout (one sensor reads nothing), wheel_failure (one wheel's speed "
        "scaled: 0 = stuck), speed_limit (battery sag: wheel speeds capped)"
    )
    start_s: float = spec_field(doc="when the fault starts (sim time)", unit="s", ge=0.0)
    end_s: float | None = spec_field(
        None, doc="when it ends (sim time, after start_s; null: until the run ends)", unit="s"
    )
    robot: str | None = spec_field(None, doc="the robot's name (null: every robot)")
    sensor: Literal["ring", "ir", "gps", "encoders", "accelerometer"] | None = spec_field(
        None,
        doc="sensor_dropout: ring, ir, gps or accelerometer read nothing (null in the "
        "Observation); encoders hold their last counts",
    )
    wheel: Literal["left", "right"] | None = spec_field(None, doc="wheel_failure: which wheel")
    factor: float | None = spec_field(
        None,
        doc="wheel_failure: share of the commanded speed the wheel turns at (0 = stuck); "
        "speed_limit: share of the top wheel speed the motors can still reach",
        ge=0.0,
        le=1.0,
    )


@dataclass(frozen=True)
class AgentSpec:
    """Which on-board stack a role runs; ``params`` is the stack's own frozen params dataclass.

    ``estimator`` names the pose source (one of ``lfbullet.estimation.ESTIMATORS``) that every
    stack gets through its context; ``estimator_params`` is that estimator's params dataclass,
    None for its defaults.
    """

    stack: str
    params: Any
    estimator: str = DEFAULT_ESTIMATOR
    estimator_params: Any = None


@dataclass(frozen=True)
class RewardSpec:
    """The weights of the Gymnasium and PettingZoo environments' default reward
    (docs/envs.md): per tick, ``progress · (d_before − d_after) + goal · [reached]
    − time · dt − collision · (new contacts) − formation · e · dt``, all from ground truth (the
    experimenter's score, never the robot's knowledge)."""

    progress: float = spec_field(
        10.0,
        doc="per metre the robot's distance to the goal shrinks (robots with a goal and no slot)",
        unit="1/m",
        ge=0.0,
    )
    goal: float = spec_field(10.0, doc="once, on the tick the robot reaches the goal", ge=0.0)
    time: float = spec_field(0.1, doc="penalty per second of episode", unit="1/s", ge=0.0)
    collision: float = spec_field(
        5.0, doc="penalty per new contact (wall, obstacle or robot) the robot makes", ge=0.0
    )
    formation: float = spec_field(
        1.0,
        doc="penalty per metre of slot error per second (followers with a formation slot)",
        unit="1/(m s)",
        ge=0.0,
    )


@dataclass(frozen=True)
class RlSpec:
    """How the environments of ``lfbullet.envs`` score and end an episode (make() keywords
    override each key)."""

    reward: RewardSpec = spec_field(factory=RewardSpec, doc="the default reward's weights")
    terminate_on_goal: bool = spec_field(
        True, doc="an agent's episode ends (terminated) when its robot reaches the goal"
    )
    terminate_on_collision: bool = spec_field(
        True, doc="an agent's episode ends (terminated) when its robot touches anything"
    )
    random_start_goal: bool = spec_field(
        False,
        doc="each reset draws the learned robots' start poses (any heading) and the goal anew, "
        "uniform over the arena clear of walls and obstacles, from the reset's seed (the envs "
        "only; a run of the world keeps its poses)",
    )
    min_goal_distance_m: float = spec_field(
        0.3,
        doc="random_start_goal: the least distance from a start to the goal",
        unit="m",
        ge=0.0,
        le=100.0,
    )


@dataclass(frozen=True)
class WorldSpec:
    name: str = spec_field(doc="world name (used in run directory names)")
    arena: ArenaSpec = spec_field(doc="the arena")
    robots: tuple[RobotSpec, ...] = spec_field(
        (), doc="the robots (at least one here or in groups)"
    )
    groups: tuple[RobotGroupSpec, ...] = spec_field(
        (),
        doc="robot groups: each expands into robots (after those listed in robots) when the "
        "world loads; a loaded world lists them in robots and has no groups left",
    )
    description: str = spec_field("", doc="one line saying what the world shows")
    seed: int = spec_field(0, doc="root seed for every random draw; --seed overrides")
    sim: SimSpec = spec_field(factory=SimSpec, doc="rates, duration and stop condition")
    goal: GoalSpec | None = spec_field(None, doc="mission goal (null: none)")
    obstacles: tuple[ObstacleSpec, ...] = spec_field((), doc="static and moving obstacles")
    formation: FormationSpec | None = spec_field(None, doc="formation offsets and swarm teams")
    agents: dict[str, AgentSpec] = spec_field(
        factory=dict,
        doc="per role: {stack: NAME, estimator: NAME, ...stack parameters}; omitted roles get "
        "defaults",
    )
    sensors: dict[str, SensorSuiteSpec] = spec_field(
        factory=dict, doc="per role: sensor suite; omitted roles get the default suite"
    )
    radio: RadioSpec = spec_field(factory=RadioSpec, doc="radio channel shared by all robots")
    render: RenderSpec = spec_field(factory=RenderSpec, doc="video camera, size, fps (--video)")
    faults: tuple[FaultSpec, ...] = spec_field(
        (), doc="injected faults: robot, motor, wheel, radio and sensor failures in time windows"
    )
    rl: RlSpec = spec_field(
        factory=RlSpec, doc="reward weights and episode ends of the RL environments (lfbullet.envs)"
    )
    source: str = field(default="<memory>", compare=False, metadata={"internal": True})

    def sensors_for(self, role: str) -> SensorSuiteSpec:
        return self.sensors.get(role, SensorSuiteSpec())

    def robot(self, name: str) -> RobotSpec:
        return next(r for r in self.robots if r.name == name)
