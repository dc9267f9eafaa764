"""``render_mode="rgb_array"`` for the environments: the world from the overhead camera, rendered
off-screen by the same scene renderer and camera matrices as the videos."""

from __future__ import annotations

import numpy as np

from lfbullet.render import style
from lfbullet.render.camera import parse_camera, track
from lfbullet.sim.scene_renderer import SceneRenderer
from lfbullet.simulation.loop import Simulation


class Frames:
    """Off-screen frames of a running Simulation (the scene is built on the first frame)."""

    def __init__(self, size: tuple[int, int] = (320, 240), camera: str = "overhead") -> None:
        self.size, self.camera = size, camera
        self._scene: SceneRenderer | None = None

    def frame(self, sim: Simulation) -> np.ndarray:
        """(H, W, 3) uint8 RGB image of the robots and moving obstacles where they are now."""
        world = sim.world
        if self._scene is None:
            colors = [tuple(c / 255.0 for c in style.robot_color(i)) for i in range(len(sim.names))]
            self._scene = SceneRenderer(world, colors, "tiny")
        truth = sim.truth
        poses = np.column_stack([truth.xy, truth.yaw])
        assert sim.engine is not None
        self._scene.place(poses, sim.engine.moving_obstacle_positions())
        view = track(
            parse_camera(self.camera, world), world, np.array([sim.t]), poses[None], self.size
        )
        return self._scene.render(view.views[0], view.projection, self.size)

    def close(self) -> None:
        if self._scene is not None:
            self._scene.close()
            self._scene = None
