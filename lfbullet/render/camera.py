"""Cameras for off-screen frames: which view, its matrices per frame, and point projection.

The matrices are computed here in numpy (OpenGL conventions, row-major 4x4) and handed to
:class:`lfbullet.sim.scene_renderer.SceneRenderer`; overlays use the very same matrices through
:func:`project`, so a trail drawn on a frame lies exactly on the rendered floor.
Cameras: ``overhead`` (straight down, fits the arena), ``chase:NAME`` (behind and above a
robot, following its smoothed heading) and ``robot:NAME`` (the robot's URDF camera frame).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.signal import lfilter

from lfbullet.sim.scene_renderer import camera_mount
from lfbullet.world.spec import WorldSpec

KINDS = ("overhead", "chase", "robot")
# The chase camera hangs high and close behind its robot and looks steeply down past it, so the
# robot sits in the lower third of the frame with what lies ahead above it, and a follower
# trailing a formation slot (0.1-0.2 m behind) stays under the camera, out of the picture.
CHASE_BACK_M = 0.28
CHASE_UP_M = 0.65
CHASE_LEAD_M = 0.35
CHASE_SMOOTH_S = 0.4  # time constant of the chase camera's heading filter
ONBOARD_FOV_DEG = 56.0  # the e-puck camera's horizontal field of view is about 56 degrees


@dataclass(frozen=True)
class CameraChoice:
    """A parsed ``--camera`` value: kind and, for chase/robot, the robot's index and name."""

    kind: str
    robot: int = -1
    name: str = ""

    @property
    def label(self) -> str:
        return self.kind if self.kind == "overhead" else f"{self.kind}:{self.name}"


def parse_camera(text: str, world: WorldSpec) -> CameraChoice:
    """``overhead``, ``chase:NAME`` or ``robot:NAME``; ValueError with a one-line reason."""
    kind, _, name = text.partition(":")
    if kind not in KINDS:
        raise ValueError(f"unknown camera '{text}' (use overhead, chase:NAME or robot:NAME)")
    if kind == "overhead":
        if name:
            raise ValueError(f"camera 'overhead' takes no robot name, got '{text}'")
        return CameraChoice("overhead")
    names = [r.name for r in world.robots]
    if name not in names:
        raise ValueError(
            f"camera '{text}': no robot named '{name}' in world '{world.name}' "
            f"(robots: {', '.join(names)})"
        )
    return CameraChoice(kind, names.index(name), name)


def look_at(eye: np.ndarray, target: np.ndarray, up: np.ndarray) -> np.ndarray:
    """(F, 4, 4) view matrices for (F, 3) eyes, targets and ups (gluLookAt)."""
    f = target - eye
    f /= np.linalg.norm(f, axis=1, keepdims=True)
    s = np.cross(f, up)
    s /= np.linalg.norm(s, axis=1, keepdims=True)
    u = np.cross(s, f)
    view = np.zeros((len(eye), 4, 4))
    view[:, 0, :3], view[:, 1, :3], view[:, 2, :3] = s, u, -f
    view[:, 0, 3] = -np.einsum("ij,ij->i", s, eye)
    view[:, 1, 3] = -np.einsum("ij,ij->i", u, eye)
    view[:, 2, 3] = np.einsum("ij,ij->i", f, eye)
    view[:, 3, 3] = 1.0
    return view


def perspective(fov_y_deg: float, aspect: float, near: float, far: float) -> np.ndarray:
    """4x4 OpenGL perspective projection (gluPerspective)."""
    f = 1.0 / math.tan(math.radians(fov_y_deg) / 2.0)
    return np.array(
        [
            [f / aspect, 0.0, 0.0, 0.0],
            [0.0, f, 0.0, 0.0],
            [0.0, 0.0, (far + near) / (near - far), 2.0 * far * near / (near - far)],
            [0.0, 0.0, -1.0, 0.0],
        ]
    )


@dataclass(frozen=True)
class CameraTrack:
    """Per-frame view matrices (F, 4, 4) and one projection (4, 4) for a frame size."""

    views: np.ndarray
    projection: np.ndarray
    size: tuple[int, int]


HUD_BAND = 0.12  # the share of an overhead frame's height kept clear of the arena for the HUD


def _overhead(world: WorldSpec, frames: int, aspect: float) -> tuple[np.ndarray, ...]:
    """Straight down on the arena's centre, high enough that the tops of the walls — the part
    nearest the camera, so the widest in the picture — fit the frame with a small margin."""
    fov = 40.0
    w, h = world.arena.size
    margin = 2.0 * world.arena.wall_thickness + 0.04
    half_y = 0.5 * max(h + margin, (w + margin) / aspect) / (1.0 - HUD_BAND)
    height = half_y / math.tan(math.radians(fov) / 2.0) + world.arena.wall_height
    # Looking at a point north of the centre leaves a band along the top for the HUD.
    shift = HUD_BAND * half_y
    eye = np.tile([0.0, shift, height], (frames, 1))
    target = np.tile([0.0, shift, 0.0], (frames, 1))
    up = np.tile([0.0, 1.0, 0.0], (frames, 1))
    return eye, target, up, np.array([fov, 0.05, 2.0 * height])


def _smoothed_yaw(t: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """Causal first-order low-pass of the unwrapped heading, so the chase view does not jitter."""
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 1.0
    a = math.exp(-dt / CHASE_SMOOTH_S)
    unwrapped = np.unwrap(yaw)
    filtered, _ = lfilter([1.0 - a], [1.0, -a], unwrapped, zi=[a * unwrapped[0]])
    return filtered


def track(
    choice: CameraChoice,
    world: WorldSpec,
    t: np.ndarray,
    poses: np.ndarray,
    size: tuple[int, int],
) -> CameraTrack:
    """The camera's matrices at frame times ``t`` (F,) given robot poses (F, N, 3)."""
    frames, aspect = len(t), size[0] / size[1]
    up = np.tile([0.0, 0.0, 1.0], (frames, 1))
    if choice.kind == "overhead":
        eye, target, up, (fov, near, far) = _overhead(world, frames, aspect)
    elif choice.kind == "chase":
        xy = poses[:, choice.robot, :2]
        yaw = _smoothed_yaw(t, poses[:, choice.robot, 2])
        heading = np.column_stack([np.cos(yaw), np.sin(yaw)])
        eye = np.column_stack([xy - CHASE_BACK_M * heading, np.full(frames, CHASE_UP_M)])
        target = np.column_stack([xy + CHASE_LEAD_M * heading, np.zeros(frames)])
        fov, near, far = 60.0, 0.02, 10.0
    else:
        mx, my, mz = camera_mount()
        xy, yaw = poses[:, choice.robot, :2], poses[:, choice.robot, 2]
        c, s = np.cos(yaw), np.sin(yaw)
        eye = np.column_stack([xy[:, 0] + mx * c - my * s, xy[:, 1] + mx * s + my * c])
        eye = np.column_stack([eye, np.full(frames, mz)])
        target = eye + np.column_stack([c, s, np.zeros(frames)])
        fov_x = math.radians(ONBOARD_FOV_DEG)
        fov = math.degrees(2.0 * math.atan(math.tan(fov_x / 2.0) / aspect))
        near, far = 0.003, 10.0
    return CameraTrack(look_at(eye, target, up), perspective(fov, aspect, near, far), size)


def project(
    points: np.ndarray, view: np.ndarray, projection: np.ndarray, size: tuple[int, int]
) -> tuple[np.ndarray, np.ndarray]:
    """Pixel coordinates (P, 2) of world points (P, 3), and which lie in front of the camera."""
    homogeneous = np.column_stack([points, np.ones(len(points))])
    clip = homogeneous @ (projection @ view).T
    w = clip[:, 3]
    in_front = w > 1e-6
    ndc = clip[:, :2] / np.where(in_front, w, 1.0)[:, None]
    width, height = size
    px = np.column_stack([(ndc[:, 0] + 1.0) * 0.5 * width, (1.0 - ndc[:, 1]) * 0.5 * height])
    return px, in_front
