"""Vectorised estimators for a batch of robots running the same stack: one row per robot.

Each row is one robot's own filter fed only that robot's readings (on-board semantics are
unchanged); the arithmetic of all rows is done at once in numpy. They are the vectorised
variants of :class:`~lfbullet.estimation.odometry.WheelOdometry` (the arc-increment model,
:func:`~lfbullet.estimation.models.arc_step`) and of
:class:`~lfbullet.estimation.kalman.EkfEncoderGps` (the same EKF: Σ⁻ = F_x Σ F_xᵀ + F_u R_t F_uᵀ,
then a Joseph-form update with each GPS fix), written without filterpy so that a thousand
filters cost one numpy call per step.
"""

from __future__ import annotations

import math

import numpy as np

from lfbullet.core.robot_model import DiffDriveGeometry
from lfbullet.core.types import wrap_angles
from lfbullet.estimation.kalman import EkfEncoderGpsParams
from lfbullet.estimation.odometry import OdometryParams


class BatchWheelArcs:
    """Per-robot wheel arc increments (Δs_r, Δs_l) in metres from cumulative encoder ticks."""

    def __init__(self, n: int, wheel_radius_m: float) -> None:
        self.wheel_radius_m = wheel_radius_m
        self._last = np.zeros((n, 2), dtype=np.int64)  # [left, right]

    def step(self, ticks: np.ndarray, ticks_per_rev: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        delta = ticks - self._last
        self._last = ticks.copy()
        arcs = self.wheel_radius_m * (2.0 * math.pi * delta / ticks_per_rev[:, None])
        return arcs[:, 1], arcs[:, 0]

    def reset_rows(self, rows: np.ndarray) -> None:
        """Rows whose ticks count from zero again."""
        self._last[rows] = 0


def _arc_step(
    pose: np.ndarray, ds_r: np.ndarray, ds_l: np.ndarray, axle_m: float
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`~lfbullet.estimation.models.arc_step` for rows of (x, y, yaw); also returns φ."""
    ds = 0.5 * (ds_r + ds_l)
    dyaw = (ds_r - ds_l) / axle_m
    phi = pose[:, 2] + 0.5 * dyaw
    out = np.empty((len(pose), 3))
    out[:, 0] = pose[:, 0] + ds * np.cos(phi)
    out[:, 1] = pose[:, 1] + ds * np.sin(phi)
    out[:, 2] = pose[:, 2] + dyaw
    return out, phi


def _wrapped(pose: np.ndarray) -> np.ndarray:
    """A copy of rows of (x, y, yaw) with the yaws wrapped into (-pi, pi]."""
    out = pose.copy()
    out[:, 2] = wrap_angles(pose[:, 2])
    return out


class BatchOdometry:
    """Wheel odometry of every robot of a batch (drifts without bound, as the scalar one)."""

    def __init__(
        self, params: OdometryParams, geometry: DiffDriveGeometry, start: np.ndarray
    ) -> None:
        radius, self.axle_m = params.resolve(geometry)
        self._arcs = BatchWheelArcs(len(start), radius)
        self._pose = np.array(start, dtype=float)  # yaw unwrapped

    def update(self, ticks: np.ndarray, ticks_per_rev: np.ndarray, gps: np.ndarray) -> np.ndarray:
        """(G, 3) poses after this tick's encoder counts (``gps`` is not used)."""
        ds_r, ds_l = self._arcs.step(ticks, ticks_per_rev)
        self._pose, _ = _arc_step(self._pose, ds_r, ds_l, self.axle_m)
        return _wrapped(self._pose)

    def reset_rows(self, rows: np.ndarray, start: np.ndarray) -> None:
        """Restart ``rows`` at poses ``start`` (len(rows), 3), their ticks counting from zero."""
        self._arcs.reset_rows(rows)
        self._pose[rows] = start


class BatchEkf:
    """The encoder + GPS EKF of every robot of a batch; rows without a fix only predict."""

    def __init__(
        self, params: EkfEncoderGpsParams, geometry: DiffDriveGeometry, start: np.ndarray
    ) -> None:
        if params.gps_std_m <= 0.0:
            raise ValueError(f"gps_std_m must be positive, got {params.gps_std_m}")
        radius, self.axle_m = params.resolve(geometry)
        n = len(start)
        self.k = params.k
        self._gps_var = params.gps_std_m**2
        self._arcs = BatchWheelArcs(n, radius)
        self.x = np.array(start, dtype=float)
        self.P = np.repeat(np.diag(params.initial_var)[None], n, axis=0)
        self._p0 = self.P[0].copy() if n else np.zeros((3, 3))
        # The Jacobians' and the noise's constant entries, kept between ticks (each tick
        # writes the entries that change).
        self._f_x = np.repeat(np.eye(3)[None], n, axis=0)
        self._f_u = np.zeros((n, 3, 2))
        self._f_u[:, 2, 0], self._f_u[:, 2, 1] = 1.0 / self.axle_m, -1.0 / self.axle_m
        self._r_t = np.zeros((n, 2, 2))
        self._gps_cov = self._gps_var * np.eye(2)
        self._eye3 = np.eye(3)
        self._i_kh = np.repeat(self._eye3[None], n, axis=0)  # its third column stays (0, 0, 1)

    def update(self, ticks: np.ndarray, ticks_per_rev: np.ndarray, gps: np.ndarray) -> np.ndarray:
        """(G, 3) poses: predict with the encoders, correct x, y where ``gps`` is not NaN."""
        ds_r, ds_l = self._arcs.step(ticks, ticks_per_rev)
        b = self.axle_m
        x, phi = _arc_step(self.x, ds_r, ds_l, b)
        ds = 0.5 * (ds_r + ds_l)
        c, s = np.cos(phi), np.sin(phi)
        f_x, f_u, r_t = self._f_x, self._f_u, self._r_t
        f_x[:, 0, 2] = -ds * s
        f_x[:, 1, 2] = ds * c
        g = ds / (2.0 * b)
        f_u[:, 0, 0], f_u[:, 0, 1] = 0.5 * c - g * s, 0.5 * c + g * s
        f_u[:, 1, 0], f_u[:, 1, 1] = 0.5 * s + g * c, 0.5 * s - g * c
        r_t[:, 0, 0], r_t[:, 1, 1] = self.k * np.abs(ds_r), self.k * np.abs(ds_l)
        q = f_u @ r_t @ f_u.transpose(0, 2, 1)
        self.P = f_x @ self.P @ f_x.transpose(0, 2, 1) + q
        x[:, 2] = wrap_angles(x[:, 2])
        self.x = x
        fix = ~np.isnan(gps[:, 0])
        if fix.all():
            self._correct(slice(None), gps)
        elif fix.any():
            self._correct(np.flatnonzero(fix), gps[fix])
        return _wrapped(self.x)

    def reset_rows(self, rows: np.ndarray, start: np.ndarray) -> None:
        """Restart ``rows`` at poses ``start`` with the initial covariance, ticks from zero."""
        self._arcs.reset_rows(rows)
        self.x[rows] = start
        self.P[rows] = self._p0

    def _correct(self, rows: np.ndarray | slice, z: np.ndarray) -> None:
        """Joseph-form update of ``rows`` (indices, or every row) with fixes ``z`` (H picks
        x, y; R = σ² I)."""
        p = self.P[rows]
        s = p[:, :2, :2] + self._gps_cov
        gain = p[:, :, :2] @ np.linalg.inv(s)  # K = P Hᵀ S⁻¹, (G, 3, 2)
        residual = z - self.x[rows, :2]
        self.x[rows] += np.einsum("gij,gj->gi", gain, residual)
        i_kh = self._i_kh[: len(p)]  # only its first two columns are written
        np.subtract(self._eye3[:, :2], gain, out=i_kh[:, :, :2])  # I - K H (H picks x, y)
        joseph = i_kh @ p @ i_kh.transpose(0, 2, 1)
        self.P[rows] = joseph + self._gps_var * gain @ gain.transpose(0, 2, 1)


BATCH_ESTIMATORS: dict[str, type] = {"odometry": BatchOdometry, "ekf_encoders_gps": BatchEkf}
