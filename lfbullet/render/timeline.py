"""Video frame times and the poses at them, interpolated from a run's control ticks.

Frames fall at ``k / fps`` of sim time for k = 0 .. round(sim_time * fps) - 1; control ticks
come at control_hz, so positions are interpolated linearly and headings along the shorter arc,
which keeps a 30 fps video smooth over a 20 Hz log.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfbullet.simulation.recorder import Trajectory


@dataclass(frozen=True)
class Timeline:
    t: np.ndarray  # (F,) frame times, s
    poses: np.ndarray  # (F, N, 3) robot x, y, yaw
    moving: np.ndarray  # (F, M, 2) moving obstacle centres

    @property
    def frames(self) -> int:
        return len(self.t)


def frame_count(sim_time_s: float, fps: float) -> int:
    """Number of frames a run of ``sim_time_s`` gets at ``fps`` (at least one)."""
    return max(1, int(round(sim_time_s * fps)))


def _interpolate(t: np.ndarray, values: np.ndarray, at: np.ndarray) -> np.ndarray:
    """Linear interpolation of ``values`` (T, ...) sampled at ``t`` onto times ``at`` (F,)."""
    if len(t) == 1:
        return np.repeat(values, len(at), axis=0)
    i = np.clip(np.searchsorted(t, at, side="right") - 1, 0, len(t) - 2)
    f = np.clip((at - t[i]) / np.maximum(t[i + 1] - t[i], 1e-12), 0.0, 1.0)
    f = f.reshape((-1,) + (1,) * (values.ndim - 1))
    return values[i] + f * (values[i + 1] - values[i])


def timeline(traj: Trajectory, fps: float) -> Timeline:
    """Frame times and interpolated poses for a video of ``traj`` at ``fps``."""
    at = np.arange(frame_count(float(traj.t[-1]), fps)) / fps
    pose = traj.pose.copy()
    pose[:, :, 2] = np.unwrap(pose[:, :, 2], axis=0)
    poses = _interpolate(traj.t, pose, at)
    poses[:, :, 2] = np.angle(np.exp(1j * poses[:, :, 2]))
    return Timeline(at, poses, _interpolate(traj.t, traj.moving, at))
