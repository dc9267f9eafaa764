"""Plane rigid motions SE(2): rotating a vector, composing and inverting poses, and placing a
formation slot (given in a leader's frame) in the world frame.

A pose is a :class:`~lfbullet.core.types.Pose2D` or an ``(x, y, yaw)`` tuple: the frame's origin
and heading in the world. Every function takes floats or numpy arrays of matching shapes (poses
broadcast over robots or ticks); floats use :mod:`math`, arrays numpy. The conventions are those
of docs/architecture.md §3 (REP-103: x forward, y left; yaw counter-clockwise from world x).
"""

from __future__ import annotations

import math
from typing import TypeVar

import numpy as np

from lfbullet.core.types import Pose2D, wrap_angle, wrap_angles

Num = TypeVar("Num", float, np.ndarray)
Pose = Pose2D | tuple  # (x, y, yaw) of floats or of arrays


def _parts(pose: Pose) -> tuple:
    return (pose.x, pose.y, pose.yaw) if isinstance(pose, Pose2D) else tuple(pose)


def _cos_sin(yaw: Num) -> tuple[Num, Num]:
    if isinstance(yaw, np.ndarray):
        return np.cos(yaw), np.sin(yaw)
    return math.cos(yaw), math.sin(yaw)  # type: ignore[return-value]


def rotate(yaw: Num, x: Num, y: Num) -> tuple[Num, Num]:
    """The vector (x, y) of a frame turned by ``yaw``, in the outer frame."""
    c, s = _cos_sin(yaw)
    return c * x - s * y, s * x + c * y


def to_world(pose: Pose, x: Num, y: Num) -> tuple[Num, Num]:
    """The point (x, y) of the frame ``pose``, in the world frame."""
    px, py, yaw = _parts(pose)
    c, s = _cos_sin(yaw)
    return px + c * x - s * y, py + s * x + c * y


def to_local(pose: Pose, x: Num, y: Num) -> tuple[Num, Num]:
    """The world point (x, y) in the frame ``pose`` (the inverse of :func:`to_world`)."""
    px, py, yaw = _parts(pose)
    c, s = _cos_sin(yaw)
    dx, dy = x - px, y - py
    return c * dx + s * dy, -s * dx + c * dy


def compose(a: Pose, b: Pose) -> tuple:
    """a ∘ b: the pose ``b`` (given in frame ``a``) in the world; yaw wrapped to (-π, π]."""
    a, b = _parts(a), _parts(b)
    x, y = to_world(a, b[0], b[1])
    return x, y, _wrap(a[2] + b[2])


def inverse(a: Pose) -> tuple:
    """The pose of the world frame seen from ``a``: compose(a, inverse(a)) is the identity."""
    a = _parts(a)
    x, y = to_local(a, 0.0 * a[0], 0.0 * a[1])
    return x, y, _wrap(-a[2])


def slot_in_world(
    leader: Pose,
    slot: tuple[Num, Num],
    leader_slot: tuple[float, float] = (0.0, 0.0),
) -> tuple[Num, Num]:
    """Where the robot of formation ``slot`` belongs when the leader, whose own slot is
    ``leader_slot`` (the origin in leader-follower formations), is at ``leader``."""
    return to_world(leader, slot[0] - leader_slot[0], slot[1] - leader_slot[1])


def _wrap(angle: Num) -> Num:
    if isinstance(angle, np.ndarray):
        return wrap_angles(angle)
    return wrap_angle(angle)  # type: ignore[return-value]
