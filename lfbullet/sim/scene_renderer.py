"""Off-screen pybullet frames of a world placed from recorded poses.

A :class:`SceneRenderer` owns its own DIRECT client with the walls, obstacles and robots of a
world, but steps no physics: every frame it puts the bodies where a recorded trajectory says
(``resetBasePositionAndOrientation``) and grabs an image. That lets video be rendered after a run,
in worker processes, with any camera. The view and projection matrices come from the caller
(lfbullet/render/camera.py computes them in numpy, so overlays project points the same way).

The floor is not a body here: shading it costs TinyRenderer about 85 % of an overhead frame.
Pixels where nothing was drawn (depth 1) get the floor colour when their view ray points down
at z = 0 and the sky colour otherwise, which looks the same and is about 5x faster.

Each robot also carries a render-only marker body (no collision shape, never in a physics
client): a white arrow on its lid pointing forward and two dark wheels at its sides, so a
viewer can tell which way a robot faces even in a small overhead frame.
"""

from __future__ import annotations

import contextlib
import math
import pkgutil
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from lfbullet.sim import bodies, epuck, robot
from lfbullet.sim.pybullet_quiet import pb
from lfbullet.system.quiet import quiet_output
from lfbullet.world.spec import WorldSpec

RENDERERS = ("auto", "tiny", "egl")
_LIGHT_DIRECTION = (0.4, -0.3, 1.0)
FLOOR_RGB = (226, 226, 221)  # the lit floor as TinyRenderer shaded the floor body
SKY_RGB = (250, 250, 252)
_EMPTY_DEPTH = 1.0 - 1e-6  # the cleared depth buffer reads 0.99999994 (float32)


def gpu_present() -> bool:
    """Whether a GPU device node exists (DRI render node or NVIDIA); EGL is only worth it then."""
    dri = Path("/dev/dri")
    return Path("/dev/nvidia0").exists() or (dri.is_dir() and any(dri.glob("renderD*")))


def camera_mount() -> tuple[float, float, float]:
    """The URDF ``camera`` frame in the robot frame: (x forward, y left, z above the floor), m."""
    return robot.urdf_frames()["camera"].xyz


LID_Z_M = epuck.WHEEL_RADIUS_M + 0.0295  # the shell's top: link frame at axle height + 29.5 mm
MARK_RGBA = (1.0, 1.0, 1.0, 1.0)
WHEEL_RGBA = (0.12, 0.12, 0.12, 1.0)


def _marker_body(client: int) -> int:
    """A visual-only body in the robot frame (origin on the floor under the robot's centre):
    an arrow on the lid (shaft and a wider head at the front) and the two wheels."""
    r, lid = epuck.BODY_RADIUS_M, LID_Z_M + 0.0015
    wheel_y = r + 0.003
    bar = 0.004  # half width of the arrow's strokes
    tip, barb = 0.8 * r, 0.4 * r  # the arrow's tip and the half length of each barb
    parts = [  # (half extents, centre, yaw, colour): a shaft and two barbs meeting at the tip
        ((0.55 * r, bar, 0.0015), (0.25 * r, 0.0, lid), 0.0, MARK_RGBA),
        *(
            (
                (barb, bar, 0.0015),
                (tip + barb * math.cos(a), barb * math.sin(a), lid),
                a,
                MARK_RGBA,
            )
            for a in (math.radians(145.0), math.radians(-145.0))
        ),
        *(
            (
                (epuck.WHEEL_RADIUS_M, 0.003, epuck.WHEEL_RADIUS_M),
                (0.0, side * wheel_y, epuck.WHEEL_RADIUS_M),
                0.0,
                WHEEL_RGBA,
            )
            for side in (1.0, -1.0)
        ),
    ]
    shape = pb.createVisualShapeArray(
        shapeTypes=[pb.GEOM_BOX] * len(parts),
        halfExtents=[list(h) for h, _, _, _ in parts],
        visualFramePositions=[list(c) for _, c, _, _ in parts],
        visualFrameOrientations=[pb.getQuaternionFromEuler([0.0, 0.0, a]) for _, _, a, _ in parts],
        rgbaColors=[list(rgba) for _, _, _, rgba in parts],
        physicsClientId=client,
    )
    return pb.createMultiBody(
        baseMass=0.0, baseCollisionShapeIndex=-1, baseVisualShapeIndex=shape, physicsClientId=client
    )


def _looks_down(view: np.ndarray, projection: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """(H, W) mask of pixels whose view ray meets the floor plane z = 0 in front of the camera."""
    width, height = size
    x = ((np.arange(width) + 0.5) / width * 2.0 - 1.0) / projection[0, 0]
    y = (1.0 - (np.arange(height) + 0.5) / height * 2.0) / projection[1, 1]
    r = view[:3, :3]  # world -> camera rotation; a camera direction d has world z = r[:, 2] . d
    dir_z = r[0, 2] * x[None, :] + r[1, 2] * y[:, None] - r[2, 2]
    eye_z = -(r.T @ view[:3, 3])[2]
    return (dir_z < 0.0) if eye_z > 0.0 else np.zeros((height, width), bool)


class SceneRenderer:
    """A world's bodies in a private DIRECT client, posed per frame and rendered off-screen.

    ``renderer``: ``tiny`` (TinyRenderer, CPU, always there), ``egl`` (pybullet's EGL plugin; a
    software GL such as llvmpipe also works) or ``auto`` (EGL when a GPU is present, else tiny).
    :attr:`renderer` says which one is in use. ``colors`` tints each robot's shell (RGB 0..1).
    """

    def __init__(
        self, world: WorldSpec, colors: Sequence[tuple[float, float, float]], renderer: str = "auto"
    ) -> None:
        if renderer not in RENDERERS:
            raise ValueError(f"renderer must be one of {', '.join(RENDERERS)}, got {renderer!r}")
        self.client = pb.connect(pb.DIRECT)
        c = self.client
        self._plugin = -1
        if renderer == "egl" or (renderer == "auto" and gpu_present()):
            self._plugin = self._load_egl()
            if renderer == "egl" and self._plugin < 0:
                self.close()
                raise RuntimeError("the pybullet EGL renderer plugin could not be loaded")
        self.renderer = "egl" if self._plugin >= 0 else "tiny"
        bodies.build_walls(c, world)
        _, self._moving = bodies.build_obstacles(c, world)
        self._robots = [robot.spawn_robot(c, r.pose.x, r.pose.y, r.pose.yaw) for r in world.robots]
        for handle, rgb in zip(self._robots, colors, strict=False):
            pb.changeVisualShape(handle.body_id, -1, rgbaColor=(*rgb, 1.0), physicsClientId=c)
        self._marks = [_marker_body(c) for _ in self._robots]
        self._robot_bodies = np.array([h.body_id for h in self._robots] + self._marks)

    def _load_egl(self) -> int:
        loader = pkgutil.get_loader("eglRenderer")
        if loader is None:
            return -1
        with quiet_output():
            return pb.loadPlugin(
                loader.get_filename(),  # type: ignore[attr-defined]
                "_eglRendererPlugin",
                physicsClientId=self.client,
            )

    def place(self, poses: np.ndarray, moving: np.ndarray) -> None:
        """Put robot i at ``poses[i]`` = (x, y, yaw) and moving obstacle j at ``moving[j]``."""
        c = self.client
        for handle, mark, (x, y, yaw) in zip(
            self._robots, self._marks, poses.tolist(), strict=True
        ):
            robot.place_robot(c, handle, x, y, yaw)
            pb.resetBasePositionAndOrientation(
                mark, [x, y, 0.0], pb.getQuaternionFromEuler([0.0, 0.0, yaw]), physicsClientId=c
            )
        for body, (x, y) in zip(self._moving, moving.tolist(), strict=False):
            pb.resetBasePositionAndOrientation(
                body.body_id, [x, y, body.z], body.orientation, physicsClientId=c
            )

    def render(self, view: np.ndarray, projection: np.ndarray, size: tuple[int, int]) -> np.ndarray:
        """(H, W, 3) uint8 RGB image for 4x4 view and projection matrices (OpenGL convention)."""
        return self.render_layers(view, projection, size)[0]

    def render_layers(
        self, view: np.ndarray, projection: np.ndarray, size: tuple[int, int]
    ) -> tuple[np.ndarray, np.ndarray]:
        """The RGB image and an (H, W) mask of the pixels showing a robot, so overlays drawn on
        the floor (trails, goal) can be put back under the robots' bodies."""
        width, height = size
        # The EGL plugin names the GL vendor whenever it sets up a frame size; keep it quiet.
        quiet = quiet_output() if self._plugin >= 0 else contextlib.nullcontext()
        with quiet:
            image = pb.getCameraImage(
                width,
                height,
                viewMatrix=view.T.ravel().tolist(),  # pybullet takes column-major matrices
                projectionMatrix=projection.T.ravel().tolist(),
                renderer=pb.ER_BULLET_HARDWARE_OPENGL if self._plugin >= 0 else pb.ER_TINY_RENDERER,
                lightDirection=_LIGHT_DIRECTION,
                shadow=0,
                physicsClientId=self.client,
            )
        image, depth, segmentation = image[2], image[3], image[4]
        rgb = np.asarray(image, dtype=np.uint8).reshape(height, width, 4)[:, :, :3].copy()
        bodies_seen = np.asarray(segmentation).reshape(height, width)
        robots = np.isin(bodies_seen, self._robot_bodies)
        empty = np.asarray(depth).reshape(height, width) >= _EMPTY_DEPTH
        if empty.any():
            floor = _looks_down(view, projection, size)
            rgb[empty & floor] = FLOOR_RGB
            rgb[empty & ~floor] = SKY_RGB
        return rgb, robots

    def close(self) -> None:
        if not pb.isConnected(self.client):
            return
        with quiet_output():
            if self._plugin >= 0:
                pb.unloadPlugin(self._plugin, physicsClientId=self.client)
            pb.disconnect(self.client)
