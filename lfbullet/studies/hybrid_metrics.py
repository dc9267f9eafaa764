"""Metrics of the hybrid-formation study, from a run's ground-truth trajectory (offline only).

- formation (shape) error: per tick, the RMS distance of the working robots from their slots
  after the best rigid fit of the slot pattern onto them (2-D Procrustes, rotation and
  translation), so it needs no leader — the team's leader changes when one fails;
- recovery time (issue 26: "formation error under 1.5 × pre-failure"): how long after a fault
  until the 1 s mean of the formation error is under 1.5 × the *band the team held before the
  fault* for good — the end of the last excursion over that threshold in the ``horizon_s``
  (15 s) after the fault, so a consequence that shows seconds after the fault (a follower
  wedged once the new leader is elected) counts. The band is the largest 1 s mean over the
  ``window_s`` before the fault (the error the team was holding just then, wherever it was,
  not the open start), and at least ``floor_m`` (a fixed tolerance: the error a team that lost
  nothing shows passing obstacles, so that a fault in the open is not judged against the few
  millimetres of the open start). A fault that changes nothing is recovered at once (0 s);
- the paper's fitness: control steps to the goal + w_rr · robot contacts + w_ro · obstacle,
  wall and moving-obstacle contacts (docs/hybrid.md).
"""

from __future__ import annotations

import itertools
import math

import numpy as np

COLLISION_WEIGHT = 20.0  # w_rr = w_ro, as the stacks' online PSO predicts it


def shape_error(xy: np.ndarray, slots: np.ndarray, working: np.ndarray) -> np.ndarray:
    """(T,) RMS distance (m) of the working robots from the best-fitted slot pattern.

    ``xy`` (T, N, 2) positions, ``slots`` (N, 2) formation offsets, ``working`` (T, N) bool.
    """
    w = working.astype(float)[..., None]
    count = np.maximum(w.sum(axis=1), 1.0)  # (T, 1)
    p_mean = (w * xy).sum(axis=1) / count
    q_mean = (w * slots[None]).sum(axis=1) / count
    p = (xy - p_mean[:, None]) * w
    q = (slots[None] - q_mean[:, None]) * w
    dot = np.sum(p * q, axis=(1, 2))
    cross = np.sum(q[..., 0] * p[..., 1] - q[..., 1] * p[..., 0], axis=1)
    angle = np.arctan2(cross, dot)
    c, s = np.cos(angle)[:, None], np.sin(angle)[:, None]
    fitted = np.stack([c * q[..., 0] - s * q[..., 1], s * q[..., 0] + c * q[..., 1]], axis=-1)
    residual = np.sum(((p - fitted) * w) ** 2, axis=(1, 2)) / count[:, 0]
    return np.sqrt(residual)


PERMUTED_MAX = 7  # up to this many robots every assignment of robots to slots is tried


def pattern_error(xy: np.ndarray, pattern: np.ndarray) -> np.ndarray:
    """(T,) RMS distance (m) of ``xy`` (T, k, 2) from ``pattern`` (k, 2) placed by the best
    rotation and translation *and* the best assignment of robots to its slots — the shape of a
    team that may re-form (a new leader takes the tip and hands out the slots by distance), where
    who stands on which slot is the team's choice. Every assignment is tried up to
    :data:`PERMUTED_MAX` robots (beyond, robot i on slot i)."""
    k = xy.shape[1]
    if k == 0:
        return np.zeros(xy.shape[0])
    orders = (
        np.array(list(itertools.permutations(range(k))))
        if k <= PERMUTED_MAX
        else np.arange(k)[None]
    )
    p = xy - xy.mean(axis=1, keepdims=True)  # (T, k, 2)
    q = pattern[orders] - pattern.mean(axis=0)  # (M, k, 2)
    dot = np.einsum("tkd,mkd->tm", p, q)
    cross = np.einsum("tk,mk->tm", p[..., 1], q[..., 0]) - np.einsum(
        "tk,mk->tm", p[..., 0], q[..., 1]
    )
    # min over the rotation of |p - R q|^2 = |p|^2 + |q|^2 - 2 sqrt(dot^2 + cross^2)
    norms = np.sum(p**2, axis=(1, 2))[:, None] + np.sum(q**2, axis=(1, 2))[None, :]
    residual = np.maximum(norms - 2.0 * np.hypot(dot, cross), 0.0).min(axis=1) / k
    return np.sqrt(residual)


def team_error(
    xy: np.ndarray, slots: np.ndarray, working: np.ndarray, tip: int | None
) -> np.ndarray:
    """(T,) formation error of the working robots (``working`` (T, N)), tick by tick, against
    the pattern they hold: with ``tip`` None (a team that keeps its slots) their own
    ``slots``; else the pattern a re-forming team of that many takes about the slot of robot
    ``tip`` (the robot that led when the first robot failed;
    :func:`lfbullet.agents.reform.reformed_pattern`). Either way robots may stand on any slot
    of the pattern (:func:`pattern_error`)."""
    from lfbullet.agents.reform import reformed_pattern

    error = np.zeros(xy.shape[0])
    everyone = [(float(x), float(y)) for x, y in slots]
    for row in np.unique(working, axis=0):
        ticks = np.all(working == row, axis=1)
        if tip is None or bool(row.all()):
            pattern = slots[row]
        else:
            pattern = np.array(reformed_pattern(everyone, everyone[tip], int(row.sum())))
        error[ticks] = pattern_error(xy[ticks][:, row], pattern.reshape(-1, 2))
    return error


def moving_mean(values: np.ndarray, window: int) -> np.ndarray:
    """Trailing mean over ``window`` samples (shorter at the start)."""
    sums = np.cumsum(np.concatenate([[0.0], values]))
    idx = np.arange(1, len(values) + 1)
    start = np.maximum(0, idx - window)
    return (sums[idx] - sums[start]) / (idx - start)


RECOVERY_WINDOW_S = 5.0  # the pre-fault band: the last 5 s before the fault
RECOVERY_FLOOR_M = 0.05  # the band is at least this (fault-free runs: mean 0.04 m, 1 s peaks 0.07)
RECOVERY_HORIZON_S = 15.0  # excursions looked for up to this long after the fault (10 s + 5 s)


def recovery_time(
    t: np.ndarray,
    error: np.ndarray,
    fault_s: float,
    dt: float,
    horizon_s: float = RECOVERY_HORIZON_S,
    window_s: float = RECOVERY_WINDOW_S,
    floor_m: float = RECOVERY_FLOOR_M,
) -> tuple[float, float]:
    """(seconds after ``fault_s`` at which the last excursion of the 1 s mean of ``error`` over
    1.5 × the pre-fault band within ``horizon_s`` ends — 0 if there is none, inf if it is still
    over at the horizon (or the run's end) —, that band).

    The band is the largest 1 s mean of ``error`` over the ``window_s`` before ``fault_s``
    (from the start if the fault is earlier), and at least ``floor_m``."""
    smooth = moving_mean(error, max(1, int(round(1.0 / dt))))
    before = (t >= fault_s - window_s - 1e-9) & (t < fault_s - 1e-9)
    band = float(np.max(smooth[before])) if np.any(before) else 0.0
    reference = max(band, floor_m)
    inside = np.flatnonzero((t >= fault_s - 1e-9) & (t <= fault_s + horizon_s + 1e-9))
    if not len(inside):
        return 0.0, reference
    over = inside[smooth[inside] > 1.5 * reference]
    if not len(over):
        return 0.0, reference
    last = int(over[-1])
    if last == inside[-1]:
        return math.inf, reference
    return float(t[last + 1] - fault_s), reference


def seed_fitness(time_s: float, control_dt: float, collisions: dict[str, int]) -> float:
    """l_dn + w_rr l_rrn + w_ro l_ron of a whole run (steps = control ticks to the goal)."""
    robot = collisions.get("robot", 0)
    obstacle = sum(v for k, v in collisions.items() if k != "robot")
    return time_s / control_dt + COLLISION_WEIGHT * (robot + obstacle)
