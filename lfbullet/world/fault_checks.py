"""Checks of a world's ``faults:`` entries: the things their field types alone cannot say.

Each problem is one :class:`WorldError` naming the entry's field: an unknown robot, a reversed
or late window, a missing or stray option for the fault's kind, a sensor the robot lacks.
"""

from __future__ import annotations

from lfbullet.world.convert import did_you_mean
from lfbullet.world.errors import WorldError
from lfbullet.world.spec import FaultSpec, WorldSpec

# The options each kind needs; every other option must be left out (null).
_NEEDS: dict[str, tuple[str, ...]] = {
    "motor_failure": (),
    "robot_removed": (),
    "radio_blackout": (),
    "sensor_dropout": ("sensor",),
    "wheel_failure": ("wheel", "factor"),
    "speed_limit": ("factor",),
}
_OPTIONS = ("sensor", "wheel", "factor")


def check_faults(world: WorldSpec, late_ok: bool = False) -> None:
    """Raise :class:`WorldError` for the first bad entry of ``world.faults``. ``late_ok``: a
    fault that starts after the run ends is no error (a world file's slip, but what a program
    gets by shortening a world's sim.duration_s)."""
    names = {r.name for r in world.robots}
    for i, fault in enumerate(world.faults):
        _check_fault(fault, world, names, f"faults[{i}]", late_ok)


def _check_fault(
    fault: FaultSpec, world: WorldSpec, names: set[str], path: str, late_ok: bool = False
) -> None:
    if fault.robot is not None and fault.robot not in names:
        raise WorldError(
            f"{path}.robot", f"no robot is named '{fault.robot}'{did_you_mean(fault.robot, names)}"
        )
    duration = world.sim.duration_s
    if fault.start_s >= duration and not late_ok:
        raise WorldError(
            f"{path}.start_s",
            f"starts at {fault.start_s:g} s, after the run ends (sim.duration_s = {duration:g})",
        )
    if fault.end_s is not None and not fault.end_s > fault.start_s:
        raise WorldError(
            f"{path}.end_s",
            f"the window is reversed: it ends at {fault.end_s:g} s, not after its start "
            f"{fault.start_s:g} s",
        )
    if fault.kind == "robot_removed" and fault.end_s is not None:
        raise WorldError(f"{path}.end_s", "a removed robot does not come back: leave end_s out")
    needs = _NEEDS[fault.kind]
    for option in _OPTIONS:
        given = getattr(fault, option) is not None
        if option in needs and not given:
            raise WorldError(f"{path}.{option}", f"{fault.kind} needs {option}")
        if option not in needs and given:
            raise WorldError(f"{path}.{option}", f"{fault.kind} takes no {option}")
    if fault.kind == "sensor_dropout" and fault.sensor != "encoders":
        robots = [r for r in world.robots if fault.robot in (None, r.name)]
        for robot in robots:
            if getattr(world.sensors_for(robot.role), str(fault.sensor)) is None:
                raise WorldError(
                    f"{path}.sensor", f"robot '{robot.name}' has no {fault.sensor} fitted"
                )
