"""SE(2) helpers against poses worked out by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lfbullet.core import se2
from lfbullet.core.types import Pose2D


def test_a_quarter_turn_maps_forward_to_left():
    assert se2.rotate(math.pi / 2, 1.0, 0.0) == pytest.approx((0.0, 1.0))
    assert se2.rotate(math.pi, 0.3, -0.2) == pytest.approx((-0.3, 0.2))


def test_a_slot_behind_a_leader_facing_north_is_south_of_it():
    # leader at (1, 2) facing +y; a slot 0.2 m behind and 0.1 m to the left (leader frame)
    x, y = se2.slot_in_world(Pose2D(1.0, 2.0, math.pi / 2), (-0.2, 0.1))
    assert (x, y) == pytest.approx((1.0 - 0.1, 2.0 - 0.2))


def test_a_slot_relative_to_another_slot():
    # the reference robot holds slot (0.1, 0) and sits at the origin facing -x (yaw pi): slot
    # (0.1, 0.3) is 0.3 m to the reference's left, i.e. at y = -0.3
    x, y = se2.slot_in_world((0.0, 0.0, math.pi), (0.1, 0.3), (0.1, 0.0))
    assert (x, y) == pytest.approx((0.0, -0.3))


def test_compose_and_inverse():
    a = (1.0, -1.0, math.pi / 2)
    b = (0.5, 0.0, math.pi / 2)
    # 0.5 m ahead of a robot facing +y is 0.5 m north of it; the headings add to pi
    assert se2.compose(a, b) == pytest.approx((1.0, -0.5, math.pi))
    assert se2.compose(a, se2.inverse(a)) == pytest.approx((0.0, 0.0, 0.0), abs=1e-12)
    # seen from a (at (1, -1) facing +y) the world origin lies 1 m ahead (north) and 1 m to the
    # left (west), and the world's x axis points to a's right
    assert se2.inverse(a)[:2] == pytest.approx((1.0, 1.0))
    assert se2.inverse(a)[2] == pytest.approx(-math.pi / 2)


def test_to_local_undoes_to_world():
    pose = (0.3, -0.7, 2.5)
    x, y = se2.to_world(pose, 0.12, -0.05)
    assert se2.to_local(pose, x, y) == pytest.approx((0.12, -0.05))


def test_arrays_broadcast_over_ticks_and_match_scalars():
    yaw = np.array([0.0, math.pi / 2, -2.0])
    x, y = se2.slot_in_world((np.zeros(3), np.ones(3), yaw), (-0.15, 0.05))
    for k in range(3):
        assert (x[k], y[k]) == pytest.approx(se2.slot_in_world((0.0, 1.0, yaw[k]), (-0.15, 0.05)))
    assert se2.compose((0.0, 0.0, np.array([3.0])), (0.0, 0.0, 0.5))[2] == pytest.approx(
        [3.5 - 2 * math.pi]
    )
