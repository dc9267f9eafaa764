"""World files: the frozen :class:`WorldSpec` and its loader (DESIGN §5)."""

from lfbullet.world.errors import WorldError
from lfbullet.world.load import load_world, parse_world
from lfbullet.world.spec import (
    AccelSpec,
    AgentSpec,
    ArenaSpec,
    EncoderSpec,
    FormationSpec,
    GoalSpec,
    GpsSpec,
    IrSpec,
    MotionSpec,
    ObstacleSpec,
    RadioSpec,
    RingSpec,
    RobotSpec,
    SensorSuiteSpec,
    SimSpec,
    WorldSpec,
)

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
    "load_world",
    "parse_world",
]
