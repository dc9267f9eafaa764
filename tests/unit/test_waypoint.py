"""Fuzzy waypoint driving near obstacles: the heading error bends away from close ring hits."""

from __future__ import annotations

import math

import numpy as np

from lfbullet.control.waypoint import repelled_heading_error
from lfbullet.core.types import RangeScan

ANGLES = np.linspace(-math.pi, math.pi, 24, endpoint=False)


def scan_with_hit(angle: float, range_m: float) -> RangeScan:
    """A 24-ray ring that sees one obstacle at ``angle`` (nearest ray) and nothing else."""
    ranges, hits = np.full(24, 0.8), np.zeros(24, dtype=bool)
    ray = int(np.argmin(np.abs(ANGLES - angle)))
    ranges[ray], hits[ray] = range_m, True
    return RangeScan(ANGLES, ranges, hits, 0.8)


def test_far_or_absent_obstacles_leave_the_error_alone():
    assert repelled_heading_error(0.3, None, 0.09) == 0.3
    assert repelled_heading_error(0.3, scan_with_hit(0.5, 0.2), 0.09) == 0.3
    assert repelled_heading_error(0.3, scan_with_hit(1.0, 0.02), 0.0) == 0.3


def test_an_obstacle_on_one_side_turns_the_robot_to_the_other():
    left, right = scan_with_hit(1.0, 0.03), scan_with_hit(-1.0, 0.03)
    assert repelled_heading_error(0.0, left, 0.09) < -0.1
    assert repelled_heading_error(0.0, right, 0.09) > 0.1
    closer = repelled_heading_error(0.0, scan_with_hit(1.0, 0.01), 0.09)
    assert closer < repelled_heading_error(0.0, left, 0.09)  # the closer, the harder


def test_obstacles_behind_do_not_steer():
    assert repelled_heading_error(0.2, scan_with_hit(2.5, 0.01), 0.09) == 0.2
