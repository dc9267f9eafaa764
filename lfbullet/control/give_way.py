"""Who gives way when two team leaders meet: head-on, crossing or overtaking (pure numpy).

The rule of the road at sea (International Regulations for Preventing Collisions at Sea,
IMO 1972, rules 13–15) sorts an encounter by the other vessel's course relative to one's own:

- head-on (reciprocal courses, |Δψ| > 3π/4), or overtaking (|Δψ| < π/4 with the other dead
  ahead, |bearing| < π/8): each passes the other on its own side away from it
  (:func:`~lfbullet.control.flocking.detour_side`), the crossing rule's sideways detour;
- crossing (any other course, converging ones included): the vessel that has the other on its
  right (starboard) gives way and must not cross ahead of it; the other stands on (keeps its
  course and speed).

A leader knows the other leader only from its pings (range, bearing), so its course is
estimated: each ping is put in the world frame with the leader's own pose estimate, and the
course is the direction from the mean of the oldest to the mean of the newest pings of a
``window_s`` history (:class:`RivalTrack`). The giving-way leader waits (speed 0) until the
other leader is ``clear_m`` past its line of travel on the left, i.e. it passes behind it.
"""

from __future__ import annotations

import math
from collections import deque
from typing import Literal

import numpy as np

from lfbullet.core.types import Pose2D, wrap_angles

Encounter = Literal["head_on", "give_way", "stand_on"]


def encounter(bearing: float, relative_course: float | None) -> Encounter:
    """The encounter with another leader heard at ``bearing`` (own frame, left positive) whose
    course differs from one's own by ``relative_course`` (None: unknown, taken as head-on)."""
    if relative_course is None:
        return "head_on"
    turn = abs(float(wrap_angles(np.array(relative_course))))
    if turn > 0.75 * math.pi or (turn < 0.25 * math.pi and abs(bearing) < 0.125 * math.pi):
        return "head_on"
    return "give_way" if bearing < 0.0 else "stand_on"


def has_crossed(range_m: float, bearing: float, clear_m: float) -> bool:
    """The other leader is ``clear_m`` or more to the left of one's line of travel, or behind."""
    return range_m * math.sin(bearing) >= clear_m or abs(bearing) >= 0.5 * math.pi


class RivalTrack:
    """World-frame ping positions of other leaders over the last ``window_s``; their courses."""

    def __init__(self, window_s: float, min_speed_mps: float = 0.01) -> None:
        self.window_s = window_s
        self.min_speed = min_speed_mps
        self.t = 0.0
        self.history: dict[str, deque[tuple[float, float, float]]] = {}

    def update(self, pose: Pose2D, pings: dict[str, tuple[float, float]], dt: float) -> None:
        """Fold in this tick's pings (name -> (range, bearing)) from the own ``pose`` estimate."""
        self.t += dt
        for name, (range_m, bearing) in pings.items():
            angle = pose.yaw + bearing
            point = (self.t, pose.x + range_m * math.cos(angle), pose.y + range_m * math.sin(angle))
            track = self.history.setdefault(name, deque())
            track.append(point)
            while track and self.t - track[0][0] > self.window_s:
                track.popleft()

    def course(self, name: str) -> float | None:
        """The other leader's course (world frame), None until a full window of pings or while
        it moves slower than ``min_speed_mps``."""
        track = self.history.get(name)
        if not track or track[-1][0] - track[0][0] < 0.9 * self.window_s:
            return None
        points = np.array(track)
        quarter = max(1, len(points) // 4)
        old, new = points[:quarter].mean(axis=0), points[-quarter:].mean(axis=0)
        dx, dy = new[1] - old[1], new[2] - old[2]
        if math.hypot(dx, dy) < self.min_speed * (new[0] - old[0]):
            return None
        return math.atan2(dy, dx)
