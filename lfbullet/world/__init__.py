"""World files: the frozen :class:`WorldSpec` and its loader (docs/world_format.md)."""

from lfbullet.world.errors import WorldError
from lfbullet.world.load import as_world, load_world, parse_world
from lfbullet.world.sensor_spec import (
    AccelSpec,
    EncoderSpec,
    GpsSpec,
    IrSpec,
    RadioSpec,
    SensorSuiteSpec,
)
from lfbullet.world.spec import (
    AgentSpec,
    ArenaSpec,
    GoalSpec,
    MotionSpec,
    ObstacleSpec,
    RingSpec,
    RobotSpec,
    SimSpec,
    WorldSpec,
)
from lfbullet.world.team_spec import FormationSpec

__all__ = [
    "AccelSpec",
    "AgentSpec",
    "ArenaSpec",
    "EncoderSpec",
    "FormationSpec",
    "GoalSpec",
    "GpsSpec",
    "IrSpec",
    "MotionSpec",
    "ObstacleSpec",
    "RadioSpec",
    "RingSpec",
    "RobotSpec",
    "SensorSuiteSpec",
    "SimSpec",
    "WorldError",
    "WorldSpec",
    "as_world",
    "load_world",
    "parse_world",
]
