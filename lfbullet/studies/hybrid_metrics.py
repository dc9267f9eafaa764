"""Metrics of the hybrid-formation study, from a run's ground-truth trajectory (offline only).

- formation (shape) error: per tick, the RMS distance of the working robots from their slots
  after the best rigid fit of the slot pattern onto them (2-D Procrustes, rotation and
  translation), so it needs no leader — the team's leader changes when one fails;
- recovery time: after a fault, how long until the 1 s mean of the formation error is back
  under 1.5 × its mean before the fault (from 5 s on, or from half the fault time if that
  is earlier) and stays there for ``hold_s``;
- the paper's fitness: control steps to the goal + w_rr · robot contacts + w_ro · obstacle,
  wall and moving-obstacle contacts (docs/hybrid.md).
"""

from __future__ import annotations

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


def moving_mean(values: np.ndarray, window: int) -> np.ndarray:
    """Trailing mean over ``window`` samples (shorter at the start)."""
    sums = np.cumsum(np.concatenate([[0.0], values]))
    idx = np.arange(1, len(values) + 1)
    start = np.maximum(0, idx - window)
    return (sums[idx] - sums[start]) / (idx - start)


def recovery_time(
    t: np.ndarray, error: np.ndarray, fault_s: float, dt: float, hold_s: float = 5.0
) -> tuple[float, float]:
    """(seconds after ``fault_s`` until the error is back under 1.5 × its pre-fault mean and
    stays there for ``hold_s`` or to the run's end, that pre-fault mean); inf if never."""
    before = (t >= min(5.0, 0.5 * fault_s)) & (t < fault_s)
    reference = float(np.mean(error[before])) if np.any(before) else float(np.mean(error))
    bad = moving_mean(error, max(1, int(round(1.0 / dt)))) > 1.5 * reference
    hold = max(1, int(round(hold_s / dt)))
    for k in np.flatnonzero(t >= fault_s):
        if not bad[k : k + hold].any():
            return float(t[k] - fault_s), reference
    return math.inf, reference


def seed_fitness(time_s: float, control_dt: float, collisions: dict[str, int]) -> float:
    """l_dn + w_rr l_rrn + w_ro l_ron of a whole run (steps = control ticks to the goal)."""
    robot = collisions.get("robot", 0)
    obstacle = sum(v for k, v in collisions.items() if k != "robot")
    return time_s / control_dt + COLLISION_WEIGHT * (robot + obstacle)
