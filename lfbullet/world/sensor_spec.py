"""The sensor suites and the radio of a world file (sensors.<role>, radio): the ranging and IR
rings, encoders, accelerometer, GPS, range-and-bearing, and their faults that are sensor
properties (encoder slip, GPS outages, accelerometer bias drift)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from lfbullet.core.layout import Vec2
from lfbullet.core.robot_model import RingSpec
from lfbullet.core.schema import spec_field

MAX_TICKS_PER_REV = 1_000_000  # encoder resolution (real ones: up to ~10^5); more overflows


@dataclass(frozen=True)
class IrSpec:
    preset: Literal["epuck"] = spec_field("epuck", doc="the e-puck's 8 IR sensors ps0..ps7")
    range_m: float = spec_field(0.07, doc="maximum range", unit="m", gt=0.0)
    noise_std: float = spec_field(0.002, doc="Gaussian range noise", unit="m", ge=0.0)


@dataclass(frozen=True)
class RangeBearingSpec:
    """Radio relative positioning (Pugh et al. 2009): every robot pings each control tick and
    hears the others' pings, not occluded by obstacles, with range and bearing noise."""

    range_m: float = spec_field(
        2.0, doc="pings from farther than this are not heard", unit="m", gt=0.0
    )
    range_noise: float = spec_field(
        0.05, doc="relative range noise: standard deviation as a share of the range", ge=0.0
    )
    bearing_noise_std: float = spec_field(0.05, doc="Gaussian bearing noise", unit="rad", ge=0.0)
    drop_prob: float = spec_field(0.0, doc="probability a ping is not heard", ge=0.0, le=1.0)


@dataclass(frozen=True)
class EncoderSlipSpec:
    """A fault: one wheel's encoder counts ``factor`` times the rotation it makes, for a while."""

    wheel: Literal["left", "right"] = spec_field(doc="the slipping wheel: left or right")
    factor: float = spec_field(
        doc="ticks counted per tick of real rotation (1.1 = reads 10 % too much, 0 = stalled)",
        ge=0.0,
    )
    start_s: float = spec_field(doc="when the slip starts (sim time)", unit="s")
    end_s: float = spec_field(doc="when it ends (sim time, after start_s)", unit="s")


@dataclass(frozen=True)
class EncoderSpec:
    ticks_per_rev: int = spec_field(
        1000, doc="encoder steps per wheel revolution", gt=0, le=MAX_TICKS_PER_REV
    )
    slip: tuple[EncoderSlipSpec, ...] = spec_field(
        (), doc="encoder slip faults: a wheel's ticks scaled during a time window"
    )


@dataclass(frozen=True)
class AccelSpec:
    noise_std: float = spec_field(0.01, doc="Gaussian noise per axis", unit="m/s^2", ge=0.0)
    bias: Vec2 = spec_field((0.0, 0.0), doc="bias at t = 0 (forward, lateral)", unit="m/s^2")
    bias_drift: Vec2 = spec_field(
        (0.0, 0.0),
        doc="fault: the bias grows by this much per second (forward, lateral)",
        unit="m/s^2 per s",
    )


@dataclass(frozen=True)
class GpsSpec:
    rate_hz: float = spec_field(1.0, doc="fix rate", unit="Hz", gt=0.0)
    noise_std: float = spec_field(0.01, doc="Gaussian noise per axis", unit="m", ge=0.0)
    outages: tuple[Vec2, ...] = spec_field(
        (), doc="fault: [start_s, end_s) windows with no fix (sim time)", unit="s"
    )


@dataclass(frozen=True)
class SensorSuiteSpec:
    ring: RingSpec | None = spec_field(
        factory=RingSpec, doc="ranging ring for planners (null: none fitted)"
    )
    ir: IrSpec | None = spec_field(factory=IrSpec, doc="e-puck IR ring (null: none fitted)")
    encoders: EncoderSpec = spec_field(factory=EncoderSpec, doc="wheel encoders")
    accelerometer: AccelSpec | None = spec_field(factory=AccelSpec, doc="accelerometer")
    gps: GpsSpec | None = spec_field(factory=GpsSpec, doc="GPS (null: none fitted)")
    range_bearing: RangeBearingSpec | None = spec_field(
        None, doc="range-and-bearing radio sensor (null: none fitted)"
    )


@dataclass(frozen=True)
class RadioSpec:
    range_m: float = spec_field(
        10.0, doc="messages reach robots within this distance", unit="m", gt=0.0
    )
    drop_prob: float = spec_field(0.0, doc="probability a message is lost", ge=0.0, le=1.0)
    latency_s: float = spec_field(
        0.0, doc="delivery delay (rounded up to control ticks)", unit="s", ge=0.0
    )
