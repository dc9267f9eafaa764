"""Plan-view contact geometry of robot discs against closed-form cases (no pybullet)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lfbullet.sim import contact

R = 0.037
SKIN = contact.SKIN_M


def test_circle_gap_is_centre_distance_minus_both_radii():
    gap = contact.circle_gaps(np.array([[1.0, 2.0]]), R, np.array([[4.0, 6.0]]), np.array([0.5]))
    assert gap == pytest.approx([5.0 - 0.5 - R])


@pytest.mark.parametrize(
    ("local", "expected"),
    [
        ((0.3, 0.0), 0.3 - 0.1 - R),  # off the +x face
        ((0.0, -0.5), 0.5 - 0.2 - R),  # off the -y face
        ((0.1 + 3.0, 0.2 + 4.0), 5.0 - R),  # off a corner: distance to the corner
        ((0.0, 0.0), -0.1 - R),  # centre inside: the nearest face is 0.1 away
    ],
)
def test_box_gap_in_a_turned_box(local, expected):
    yaw = 0.7
    centre = np.array([0.5, -0.2])
    c, s = math.cos(yaw), math.sin(yaw)
    world = centre + np.array([c * local[0] - s * local[1], s * local[0] + c * local[1]])
    gap = contact.box_gaps(world[None], R, centre[None], np.array([[0.1, 0.2]]), np.array([yaw]))
    assert gap == pytest.approx([expected])


def test_disc_sweeping_into_a_circle_stops_a_skin_short_of_touching():
    start, disp = np.array([[-1.0, 0.0]]), np.array([[2.0, 0.0]])
    share = contact.sweep_circles(start, disp, R, np.zeros((1, 2)), np.array([0.1]))
    assert share == pytest.approx([(1.0 - 0.1 - R - SKIN) / 2.0])


def test_disc_sweeping_onto_a_box_face():
    share = contact.sweep_boxes(
        np.array([[0.05, 1.0]]),
        np.array([[0.0, -1.0]]),
        R,
        np.zeros((1, 2)),
        np.array([[0.1, 0.2]]),
        np.zeros(1),
    )
    assert share == pytest.approx([1.0 - 0.2 - R - SKIN])


def test_disc_sweeping_onto_a_turned_box_corner():
    """A square turned 45 degrees has a corner on the x axis at 0.1 sqrt(2)."""
    share = contact.sweep_boxes(
        np.array([[1.0, 0.0]]),
        np.array([[-1.0, 0.0]]),
        R,
        np.zeros((1, 2)),
        np.array([[0.1, 0.1]]),
        np.array([math.pi / 4]),
    )
    assert share == pytest.approx([1.0 - 0.1 * math.sqrt(2) - R - SKIN])


@given(offset=st.floats(-0.2 - R + 1e-4, 0.2 + R - 1e-4))
@settings(max_examples=60, deadline=None)
def test_passing_a_corner_meets_the_rounded_corner(offset):
    """A disc moving along -x at height ``offset`` past a box [-0.1, 0.1] x [-0.2, 0.2]:
    beside a face it stops at x = 0.1 + r, past the corner at the corner circle's crossing."""
    share = contact.sweep_boxes(
        np.array([[1.0, offset]]),
        np.array([[-1.0, 0.0]]),
        R,
        np.zeros((1, 2)),
        np.array([[0.1, 0.2]]),
        np.zeros(1),
    )
    over = abs(offset) - 0.2
    x_contact = 0.1 + (R if over <= 0 else math.sqrt(R * R - over * over))
    assert share == pytest.approx([1.0 - x_contact - SKIN], abs=1e-9)


def test_disc_passing_clear_of_a_box_is_not_stopped():
    share = contact.sweep_boxes(
        np.array([[1.0, 0.2 + R + 1e-3]]),
        np.array([[-2.0, 0.0]]),
        R,
        np.zeros((1, 2)),
        np.array([[0.1, 0.2]]),
        np.zeros(1),
    )
    assert share == pytest.approx([1.0])


def test_box_normal_points_out_of_the_nearest_face():
    yaw = 0.3
    inside = np.array([[0.09 * math.cos(yaw), 0.09 * math.sin(yaw)]])  # near the +x face
    normal = contact.box_normals(inside, np.zeros((1, 2)), np.array([[0.1, 0.2]]), np.array([yaw]))
    assert normal == pytest.approx(np.array([[math.cos(yaw), math.sin(yaw)]]))
