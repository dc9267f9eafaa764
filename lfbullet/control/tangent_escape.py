"""Tangent escape: a desired velocity that would push into a sensed obstacle slides along it.

A motor-schema sum of a goal urge and Braitenberg repulsion (Arkin 1989) has a standstill where
the two cancel: a robot whose line to the goal runs through a post presses on the post and
stays there. Bug-style planners leave such a point by following the obstacle's boundary
(Lumelsky & Stepanov, "Path-planning strategies for a point mobile automaton moving amidst
unknown obstacles of arbitrary shape", Algorithmica 2, 1987; the tangent of Kamon, Rivlin &
Rimon, "TangentBug", IJRR 17(9), 1998). Here the boundary's normal is read from the IR ring:
with readings I_k on rays at angles a_k (robot frame),

    n̂ = Σ_k I_k (cos a_k, sin a_k) / ||·||        (towards the obstacle)

and, while Σ_k I_k is above a threshold and the desired velocity v points into the obstacle
(v · n̂ > 0), v is turned onto the tangent, perpendicular to n̂, keeping its length. When
v is nearly along n̂ (the obstacle dead ahead: no tangential part to keep) a side is picked
(``side``: +1 left, −1 right) and kept by the caller while the obstacle is sensed, so the
robot goes round instead of dithering. Pure numpy.
"""

from __future__ import annotations

import numpy as np


def obstacle_direction(intensity: np.ndarray, angles: np.ndarray) -> tuple[np.ndarray, float]:
    """(n̂, Σ I): the unit direction towards the sensed obstacle (robot frame) and the total
    reading (n̂ = 0 when nothing is sensed)."""
    total = float(np.sum(intensity))
    vector = np.array([intensity @ np.cos(angles), intensity @ np.sin(angles)])
    norm = float(np.hypot(*vector))
    return (vector / norm if norm > 1e-9 else np.zeros(2)), total


def tangent_side(velocity: np.ndarray, normal: np.ndarray, prefer: float) -> float:
    """The side (+1 left of n̂, −1 right) the tangential part of ``velocity`` lies on, or
    ``prefer`` when it has almost none (head-on: |sin| below 0.2)."""
    speed = float(np.hypot(*velocity))
    cross = float(normal[0] * velocity[1] - normal[1] * velocity[0])
    if speed < 1e-9 or abs(cross) < 0.2 * speed:
        return prefer
    return 1.0 if cross > 0.0 else -1.0


def slide(velocity: np.ndarray, normal: np.ndarray, side: float) -> np.ndarray:
    """``velocity`` turned along the obstacle's tangent on ``side`` (same length) when it
    points into the obstacle, else unchanged."""
    if float(velocity @ normal) <= 0.0:
        return velocity
    tangent = side * np.array([-normal[1], normal[0]])
    return float(np.hypot(*velocity)) * tangent
