"""The follower's mover detector: hits where an older scan's rays saw free space."""

from __future__ import annotations

import numpy as np

from lfbullet.agents.formation_follower import MoverDetector
from lfbullet.types import Pose2D, RangeScan

RIM, REACH, RADIUS = 0.037, 0.3, 0.037
ANGLES = np.linspace(-np.pi, np.pi, 64, endpoint=False)


def scan_of_disc(pose: Pose2D, centre: tuple[float, float]) -> RangeScan:
    """Exact ring scan (64 rays) of one disc seen from ``pose``."""
    heading = ANGLES + pose.yaw
    d = np.column_stack([np.cos(heading), np.sin(heading)])
    o = np.array([pose.x, pose.y]) + RIM * d
    q = np.asarray(centre) - o
    b = np.sum(q * d, axis=1)
    disc = b * b - (q * q).sum(axis=1) + RADIUS**2
    r = b - np.sqrt(np.maximum(disc, 0.0))
    hits = (disc > 0.0) & (r > 0.0) & (r < REACH)
    return RangeScan(ANGLES, np.where(hits, r, REACH), hits, REACH, RIM)


def run(poses: list[Pose2D], centres: list[tuple[float, float]]) -> np.ndarray:
    detector = MoverDetector(lag=5, depth=0.02, width=0.01, margin=0.01)
    flagged = np.zeros((0, 2))
    for pose, centre in zip(poses, centres, strict=True):
        flagged = detector.update(scan_of_disc(pose, centre), pose)
    return flagged


def test_a_static_disc_is_not_flagged_while_the_robot_drives_and_turns_past_it():
    poses = [Pose2D(-0.2 + 0.01 * k, 0.0, 0.05 * k) for k in range(12)]
    assert len(run(poses, [(0.0, 0.12)] * 12)) == 0


def test_a_disc_moving_into_space_the_ring_saw_free_is_flagged_where_it_is():
    pose = Pose2D(0.0, 0.0, 0.0)
    centres = [(0.1, 0.25 - 0.01 * k) for k in range(12)]  # crossing towards the robot
    flagged = run([pose] * 12, centres)
    assert len(flagged) > 0
    assert np.all(np.hypot(*(flagged - np.array(centres[-1])).T) < RADIUS + 1e-6)
