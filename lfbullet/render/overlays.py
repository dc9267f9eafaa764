"""OpenCV overlays on rendered frames: trails, names, goal, HUD and collision flashes.

Overlays are drawn from a run's recorded :class:`~lfbullet.simulation.recorder.Trajectory` alone,
through the camera's own matrices (:func:`lfbullet.render.camera.project`), so the model classes
know nothing about pictures and any past run can be re-rendered with any camera.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from lfbullet.core.robot_model import EPUCK, SENSOR_HEIGHT_M
from lfbullet.render import style
from lfbullet.render.camera import project
from lfbullet.sim.sensors import RAY_ORIGIN_M, ring_yaws
from lfbullet.simulation.recorder import Trajectory
from lfbullet.world.spec import WorldSpec

FLASH_S = 0.5  # how long a collision flash lasts
TRAIL_Z_M = 0.002  # trails lie just above the floor
LABEL_Z_M = 0.06  # names float above the robots


@dataclass(frozen=True)
class OverlayData:
    """What the overlays show for a whole run; picklable, for render workers."""

    names: tuple[str, ...]
    colors: tuple[style.Color, ...]
    t: np.ndarray  # (T,) tick times
    xy: np.ndarray  # (T, N, 2) true positions
    yaw: np.ndarray  # (T, N) true headings
    estimate_xy: np.ndarray  # (T, N, 2) estimated positions, NaN where none
    modes: tuple[tuple[str, ...], ...]  # T ticks of N modes
    goal: tuple[float, float, float] | None  # x, y, tolerance
    contact_t: np.ndarray  # (C,)
    contact_xy: np.ndarray  # (C, 2)
    playback_rate: float  # sim seconds per second of video
    ring: np.ndarray | None  # (T, N, R) logged ring ranges (Trajectory.ring), or None
    ring_yaws: tuple[np.ndarray, ...]  # each robot's ray yaws in its own frame (empty: no ring)
    ring_max_m: tuple[float, ...]  # each robot's ring range (0: no ring)
    robot_radius_m: float = 0.037  # body radius, to put names clear of the robots

    @classmethod
    def of(cls, world: WorldSpec, traj: Trajectory, playback_rate: float = 1.0) -> OverlayData:
        goal = world.goal
        rings = [world.sensors_for(r.role).ring for r in world.robots]
        return cls(
            ring=traj.ring,
            ring_yaws=tuple(np.zeros(0) if s is None else ring_yaws(s) for s in rings),
            ring_max_m=tuple(0.0 if s is None else s.range_m for s in rings),
            names=tuple(r.name for r in world.robots),
            colors=tuple(style.robot_color(i) for i in range(len(world.robots))),
            t=traj.t,
            xy=traj.pose[:, :, :2],
            yaw=traj.pose[:, :, 2],
            estimate_xy=traj.estimate[:, :, :2],
            modes=tuple(tuple(m) for m in traj.modes),
            goal=(*goal.position, goal.tolerance) if goal else None,
            contact_t=np.array([c.t for c in traj.contacts]),
            contact_xy=np.array([c.xy for c in traj.contacts]).reshape(-1, 2),
            playback_rate=playback_rate,
            robot_radius_m=EPUCK.body_radius_m,
        )


def _on_floor(xy: np.ndarray, z: float) -> np.ndarray:
    return np.column_stack([xy, np.full(len(xy), z)])


def draw(
    image: np.ndarray,
    data: OverlayData,
    t: float,
    view: np.ndarray,
    projection: np.ndarray,
    camera_robot: int = -1,
    bodies: np.ndarray | None = None,
    rays_robot: int = -1,
) -> None:
    """Draw every overlay for sim time ``t`` onto ``image`` (H, W, 3) in place.

    Floor overlays (goal, trails, collision rings, the rays of ``rays_robot``'s latest ring
    scan) go under the robots: the pixels of ``bodies`` (an (H, W) mask of robot pixels) are
    restored after drawing them. Names, the collision border and the HUD go on top.
    """
    size = (image.shape[1], image.shape[0])
    rendered = image.copy() if bodies is not None else None
    k = max(1, int(np.searchsorted(data.t, t + 1e-9, side="right")))
    n = len(data.names)

    def proj(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return project(points, view, projection, size)

    if data.goal is not None:
        gx, gy, tol = data.goal
        angles = np.linspace(0.0, 2.0 * np.pi, 33)
        ring = np.column_stack([gx + tol * np.cos(angles), gy + tol * np.sin(angles)])
        px, ok = proj(_on_floor(ring, TRAIL_Z_M))
        style.polyline(image, px, ok, style.GOAL, 2)
        (c,), (c_ok,) = proj(np.array([[gx, gy, TRAIL_Z_M]]))
        if c_ok:
            cv2.drawMarker(
                image, tuple(np.round(c).astype(int)), style.GOAL, cv2.MARKER_CROSS, 12, 2
            )
    for i in range(n):
        est = data.estimate_xy[:k, i]
        est = est[~np.isnan(est[:, 0])]
        if len(est) > 1:
            px, ok = proj(_on_floor(est, TRAIL_Z_M))
            style.polyline(image, px, ok, style.lighter(data.colors[i], 0.55), 1)
        px, ok = proj(_on_floor(data.xy[:k, i], TRAIL_Z_M))
        style.polyline(image, px, ok, data.colors[i], 2)
    if rays_robot >= 0:
        _rays(image, data, k, rays_robot, proj)
    recent = (data.contact_t <= t + 1e-9) & (data.contact_t > t - FLASH_S)
    px, ok = proj(_on_floor(data.contact_xy[recent], TRAIL_Z_M))
    for p in np.round(px[ok]).astype(int):
        cv2.circle(image, tuple(p), max(8, image.shape[0] // 25), style.COLLISION, 2, cv2.LINE_AA)
    if rendered is not None:
        image[bodies] = rendered[bodies]
    if recent.any():  # a red frame border while a collision is recent
        h, w = image.shape[:2]
        cv2.rectangle(image, (0, 0), (w - 1, h - 1), style.COLLISION, max(4, h // 60))
    _names(image, data, k, camera_robot, proj)
    _hud(image, data, t, k, proj)


RAY_Z_M = SENSOR_HEIGHT_M  # the ring's height above the floor


def _rays(image: np.ndarray, data: OverlayData, k: int, i: int, proj) -> None:  # noqa: ANN001
    """Robot i's latest ring scan up to tick k - 1: each ray from the rim to its reading, a dot
    where it hit something. Nothing when the run logged no rays or robot i has no ring."""
    yaws = data.ring_yaws[i]
    if data.ring is None or not len(yaws):
        return
    scanned = np.flatnonzero(np.isfinite(data.ring[:k, i, 0]))
    if not len(scanned):
        return
    tick = scanned[-1]
    ranges = data.ring[tick, i, : len(yaws)].astype(float)
    x, y = data.xy[k - 1, i]
    heading = data.yaw[k - 1, i] + yaws
    direction = np.column_stack([np.cos(heading), np.sin(heading)])
    start = np.array([x, y]) + RAY_ORIGIN_M * direction
    end = start + ranges[:, None] * direction
    color = style.lighter(data.colors[i], 0.3)
    for a, b in zip(_on_floor(start, RAY_Z_M), _on_floor(end, RAY_Z_M), strict=True):
        (pa, pb), ok = proj(np.array([a, b]))
        if ok.all():
            cv2.line(image, _px(pa), _px(pb), color, 1, cv2.LINE_AA)
    hit = ranges < data.ring_max_m[i] - 1e-6
    px, ok = proj(_on_floor(end[hit], RAY_Z_M))
    for p in px[ok]:
        cv2.circle(image, _px(p), 3, style.COLLISION, -1, cv2.LINE_AA)


def _px(p: np.ndarray) -> tuple[int, int]:
    return int(round(p[0])), int(round(p[1]))


def _names(image: np.ndarray, data: OverlayData, k: int, camera_robot: int, proj) -> None:  # noqa: ANN001
    """Each robot's name centred above its body (clear of it on screen), sized to the frame."""
    scale = 0.45 if image.shape[0] < 400 else 0.5
    top = data.xy[k - 1].copy()
    centre, ok = proj(_on_floor(top, LABEL_Z_M))
    side, side_ok = proj(_on_floor(top + (data.robot_radius_m, 0.0), LABEL_Z_M))
    for i in range(len(data.names)):
        if not (ok[i] and side_ok[i]) or i == camera_robot:
            continue
        x, y = np.round(centre[i]).astype(int)
        radius_px = int(np.hypot(*(side[i] - centre[i])))
        w, _ = style.text_size(data.names[i], scale, 2)
        org = (int(x - w // 2), int(y - radius_px - 6))
        style.outlined_text(image, data.names[i], org, scale, data.colors[i])


def _hud(image: np.ndarray, data: OverlayData, t: float, k: int, proj=None) -> None:  # noqa: ANN001
    """A band across the top of the frame: the sim time and playback rate, then each robot's
    current mode, packed side by side (the overhead camera keeps this band clear of the arena).

    The video's clock is sim time (frames fall at k / fps of sim time), so the rate says how
    many sim seconds one second of video shows — not how fast the simulation ran.
    """
    h_img, w_img = image.shape[:2]
    scale = 0.4 if h_img < 400 else 0.5
    line_h = style.text_size("Ag", scale)[1] + 6
    rows: list[list[tuple[str, style.Color]]] = [
        [(f"sim t = {t:6.2f} s   playback {data.playback_rate:g}x", style.WHITE)]
    ]
    modes = data.modes[k - 1]
    used = w_img  # start a new row for the modes
    for name, mode, c in zip(data.names, modes, data.colors, strict=True):
        item = (f"{name}: {mode}", style.lighter(c, 0.35))
        width = style.text_size(item[0], scale)[0] + 18
        if used + width > w_img - 6:
            rows.append([])
            used = 0
        rows[-1].append(item)
        used += width
    height = min(line_h * len(rows) + 6, h_img)
    widest = max(sum(style.text_size(s, scale)[0] + 18 for s, _ in row) for row in rows)
    roi = image[:height, : min(widest + 6, w_img)]
    roi[:] = (0.45 * roi).astype(np.uint8)
    for j, row in enumerate(rows):
        x = 6
        for label, color in row:
            style.text(image, label, (x, line_h * (j + 1)), scale, color, halo=None)
            x += style.text_size(label, scale)[0] + 18
