"""Errors to a waypoint: distance and heading error, and the heading error bent away from ring
hits (the route planner's and the step probe's waypoint driving)."""

from __future__ import annotations

import math

import numpy as np

from lfbullet.core.types import Pose2D, RangeScan, wrap_angle


def waypoint_errors(
    pose: Pose2D, waypoint: tuple[float, float], reverse: bool = False
) -> tuple[float, float]:
    """(e_d, e_θ) to a waypoint: distance and heading error to face it (docs/algorithms.md §7).

    With ``reverse`` a waypoint behind the robot (|e_θ| > π/2) gives e_d = -distance and e_θ
    folded into (-π/2, π/2]: the rule base then backs up (row N, column Z) instead of turning
    round, so an overshoot is corrected as an overshoot.
    """
    dx, dy = waypoint[0] - pose.x, waypoint[1] - pose.y
    distance = math.hypot(dx, dy)
    error = wrap_angle(math.atan2(dy, dx) - pose.yaw)
    if reverse and abs(error) > 0.5 * math.pi:
        return -distance, wrap_angle(error - math.pi)
    return distance, error


def repelled_heading_error(error: float, scan: RangeScan | None, keep_m: float) -> float:
    """Heading error to a waypoint bent away from ring hits closer than ``keep_m`` (rad).

    The unit vector to the waypoint plus, for each hit in the forward half-plane, a push
    straight away from it growing as ((keep - r) / keep)² (a Khatib-style repulsion, ALGORITHMS
    §8.1, in the robot frame): fed to the fuzzy rules, a close obstacle beside the path turns the
    robot away and, through a larger |e_θ|, slows it — the rules then keep the distance.
    """
    if scan is None or keep_m <= 0.0:
        return error
    near = scan.hits & (scan.ranges < keep_m) & (np.abs(scan.angles) <= 0.5 * math.pi)
    if not np.any(near):
        return error
    push = ((keep_m - scan.ranges[near]) / keep_m) ** 2
    fx = math.cos(error) - float(np.sum(push * np.cos(scan.angles[near])))
    fy = math.sin(error) - float(np.sum(push * np.sin(scan.angles[near])))
    return math.atan2(fy, fx)
