"""Behaviour arbitration: subsumption with hysteresis, and the motor-schema weighted sum.

Subsumption (Brooks, "A robust layered control system for a mobile robot", IEEE J. Robotics
and Automation 2(1), 1986; used competitively as in the seed group's e-puck controllers): the
avoidance layer suppresses the task layer when any watched IR reading (the course watches the
front ones, ps0, ps1, ps6, ps7) exceeds ``enter`` and releases it once every reading is below
``leave`` — one behaviour at a time, and
no chatter between the thresholds. Course values: enter 1800, leave 70 (raw e-puck units).

Motor schemas (Arkin, "Motor schema-based mobile robot navigation", IJRR 8(4), 1989): all
behaviours are active and their commands are summed with gains, c = Σ_k g_k c_k.
"""

from __future__ import annotations

import numpy as np

FRONT_IR = (0, 1, 6, 7)  # ps0, ps1 (front right), ps6, ps7 (front left)


class Subsumption:
    """Two-level competitive arbitration on IR intensities: avoidance over the task."""

    def __init__(self, enter: float, leave: float, watched: tuple[int, ...] = FRONT_IR) -> None:
        self.enter = enter
        self.leave = leave
        self.watched = list(watched)
        self.avoiding = False

    def update(self, intensity: np.ndarray) -> bool:
        """Whether the avoidance layer is in control this tick, given the 8 IR intensities."""
        if not self.avoiding and float(np.max(intensity[self.watched])) > self.enter:
            self.avoiding = True
        elif self.avoiding and float(np.max(intensity)) < self.leave:
            self.avoiding = False
        return self.avoiding


def motor_schema(commands: np.ndarray, gains: np.ndarray) -> np.ndarray:
    """Σ_k g_k c_k over the first axis: (K, D) commands and (K,) gains -> (D,)."""
    return np.asarray(gains, dtype=float) @ np.asarray(commands, dtype=float)
