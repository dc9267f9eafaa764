"""Braitenberg obstacle avoidance with the EPFL DIS course weights (docs/algorithms.md §3.2).

The course code works on raw e-puck IR intensities (0..4095, large when close) and wheel speeds
in its own units; :func:`ir_intensity` turns our ranges into intensities with an exponential
fall-off fitted to the e-puck's response, and ``unit_rad_s`` converts the speed units.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfbullet.core.schema import spec_field
from lfbullet.core.types import RangeScan, WheelCommand

IR_SENSORS = 8  # the e-puck's ps0..ps7 (sensors.ROLE.ir, preset epuck)
COURSE_WEIGHTS = (17, 29, 34, 10, 8, -38, -56, -76, -72, -58, -36, 8, 10, 36, 28, 18)


@dataclass(frozen=True)
class BraitenbergParams:
    weights: tuple[float, ...] = spec_field(
        COURSE_WEIGHTS, doc="16 weights: right wheel from ps0..7, then left wheel from ps0..7"
    )
    bias: tuple[float, float] = spec_field(
        (66.0, 72.0), doc="(left, right) wheel speed with nothing sensed, course units"
    )
    divisor: float = spec_field(350.0, doc="weighted sensor sum is divided by this", gt=0.0)
    unit_rad_s: float = spec_field(
        0.045,
        doc="rad/s per course speed unit (bias then cruises near half speed)",
        unit="rad/s",
        gt=0.0,
    )
    max_intensity: float = spec_field(4095.0, doc="IR reading at contact", ge=0.0)
    falloff_m: float = spec_field(0.012, doc="IR intensity e-folding distance", unit="m", gt=0.0)

    def __post_init__(self) -> None:
        # Two weights per IR sensor (right wheel, then left): a vector of another length would
        # only fail at the first tick that sees something (a shape error, exit 1).
        if len(self.weights) != 2 * IR_SENSORS:
            raise ValueError(
                f"weights: needs {2 * IR_SENSORS} numbers (right wheel from ps0..ps7, then left "
                f"wheel from ps0..ps7), got {len(self.weights)}"
            )


@dataclass(frozen=True)
class IrRows:
    """The IR scans of G robots as rows: ``ranges`` (G, 8) m and ``hits`` (G, 8) bool (what
    the law reads of a :class:`~lfbullet.core.types.RangeScan`, one robot a row)."""

    ranges: np.ndarray
    hits: np.ndarray


def ir_intensity(scan: RangeScan | IrRows, params: BraitenbergParams) -> np.ndarray:
    """e-puck-like IR readings from ranges: max at contact, ~0 beyond the sensor's range."""
    intensity = params.max_intensity * np.exp(-scan.ranges / params.falloff_m)
    return np.where(scan.hits, intensity, 0.0)


def braitenberg_response(scan: RangeScan | IrRows, params: BraitenbergParams) -> np.ndarray:
    """The sensed part of the Braitenberg command, (left, right) in rad/s, without the bias:
    zero with nothing in range (the obstacle-avoidance schema of a motor-schema sum).

    A scan gives (2,); :class:`IrRows` of G robots give (G, 2), each row from its own scan
    (``np.vecdot`` takes one dot product per row: the sums ``w @ s`` makes for one scan)."""
    s = ir_intensity(scan, params)
    w = np.asarray(params.weights, dtype=float)
    sensed = np.stack([np.vecdot(s, w[8:]), np.vecdot(s, w[:8])], axis=-1)
    return sensed * (params.unit_rad_s / params.divisor)


def braitenberg_speeds(
    scan: RangeScan | IrRows, params: BraitenbergParams, max_wheel_speed: float
) -> np.ndarray:
    """[left, right] wheel speeds (rad/s) directly from the eight IR sensors, clipped to the
    motor limit: (2,) for a scan, (G, 2) for :class:`IrRows`."""
    scale = params.unit_rad_s
    wheels = braitenberg_response(scan, params) / scale + np.asarray(params.bias)
    return np.clip(wheels * scale, -max_wheel_speed, max_wheel_speed)


def braitenberg_wheels(
    scan: RangeScan, params: BraitenbergParams, max_wheel_speed: float
) -> WheelCommand:
    """:func:`braitenberg_speeds` of one scan as a wheel command."""
    left, right = braitenberg_speeds(scan, params, max_wheel_speed).tolist()
    return WheelCommand(left=left, right=right)
