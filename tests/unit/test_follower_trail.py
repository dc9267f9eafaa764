"""The follower's leader trail: the point a given distance behind the leader along its path."""

from __future__ import annotations

import math

from lfbullet.agents.formation_follower import Trail
from lfbullet.core.types import Pose2D


def test_point_behind_follows_the_bend_not_the_straight_line():
    trail = Trail(200, 0.01)
    for i in range(31):  # east 0.3 m, then north 0.3 m: an L-shaped path
        trail.add(-0.3 + 0.01 * i, 0.0)
    for i in range(1, 31):
        trail.add(0.0, 0.01 * i)
    head = Pose2D(0.0, 0.3, math.pi / 2)
    point = trail.behind(head, 0.4)
    assert point is not None
    # 0.4 m back along the path is 0.1 m before the corner, on the east-going leg.
    assert math.isclose(point.x, -0.1, abs_tol=0.011) and abs(point.y) < 1e-9
    assert math.isclose(point.yaw, 0.0, abs_tol=1e-9)
    assert trail.behind(head, 0.7) is None  # the trail is only 0.6 m long


def test_buffer_keeps_the_newest_positions():
    trail = Trail(10, 0.01)
    for i in range(50):
        trail.add(0.01 * i, 0.0)
    assert trail.count == 10 and math.isclose(trail.xy[-1, 0], 0.49)
    assert trail.behind(Pose2D(0.49, 0.0, 0.0), 0.05) is not None
    assert trail.behind(Pose2D(0.49, 0.0, 0.0), 0.2) is None
