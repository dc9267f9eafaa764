"""The e-puck's plan-view geometry and motor limits, shared by both engines (no pybullet).

The numbers agree with the firmware's :data:`lfbullet.core.robot_model.EPUCK` and with
``urdf/epuck.urdf`` (a test checks it); the dynamic engine's :mod:`lfbullet.sim.robot` loads
the URDF, the kinematic engine (:mod:`lfbullet.sim.kinematic`) uses these values directly.
"""

from __future__ import annotations

import math

import numpy as np

from lfbullet.core.robot_model import EPUCK, SENSOR_HEIGHT_M

BODY_RADIUS_M = EPUCK.body_radius_m
WHEEL_RADIUS_M = EPUCK.wheel_radius_m
AXLE_M = EPUCK.axle_m
MAX_WHEEL_SPEED = EPUCK.max_wheel_speed  # rad/s; the motor cannot turn faster
# The wheel acceleration the dynamic robot's torque-limited motors reach (rad/s^2; 0 -> full
# speed in ~42 ms: 0.62 rad/s per 1/240 s step, measured). The kinematic engine slews at it.
MAX_WHEEL_ACCEL = 150.0
IR_HEIGHT_M = SENSOR_HEIGHT_M  # the IR and ranging rings, above the floor
CAMERA_HEIGHT_M = 0.028  # above the floor
# e-puck IR sensor yaws, REP-103 (counter-clockwise from forward): ps0 front-right, ps7 front-left.
IR_YAWS_DEG: tuple[float, ...] = (-17.2, -45.9, -90.0, -151.5, 151.2, 90.0, 45.8, 17.1)
IR_YAWS_RAD: tuple[float, ...] = tuple(math.radians(d) for d in IR_YAWS_DEG)
# The same frames as numbers, for vectorised sensor code: (8, 3) positions in the robot frame
# with z above the floor (the URDF places links ps0..ps7 here, x pointing outwards).
IR_POSITIONS_M: np.ndarray = np.column_stack(
    [
        BODY_RADIUS_M * np.cos(IR_YAWS_RAD),
        BODY_RADIUS_M * np.sin(IR_YAWS_RAD),
        np.full(len(IR_YAWS_RAD), IR_HEIGHT_M),
    ]
)
IR_POSITIONS_M.setflags(write=False)
