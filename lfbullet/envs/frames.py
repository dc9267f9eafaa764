"""The environments' render modes: ``"rgb_array"``, the world from the overhead camera rendered
off-screen by the same scene renderer and camera matrices as the videos, and ``"human"``, those
frames shown in a window as the env steps (nothing is shown, or rendered, on a machine without a
screen: :func:`lfbullet.render.window.can_show`)."""

from __future__ import annotations

import numpy as np

from lfbullet.render import style
from lfbullet.render.camera import parse_camera, track
from lfbullet.render.window import FrameWindow
from lfbullet.sim.scene_renderer import SceneRenderer
from lfbullet.simulation.loop import Simulation


class Frames:
    """Off-screen frames of a running Simulation (the scene is built on the first frame)."""

    def __init__(self, size: tuple[int, int] = (320, 240), camera: str = "overhead") -> None:
        self.size, self.camera = size, camera
        self._scene: SceneRenderer | None = None
        self._window: FrameWindow | None = None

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

    def show(self, sim: Simulation) -> None:
        """Show this tick's frame in the window (``render_mode="human"``); nothing is rendered
        where no window can open."""
        if self._window is None:
            self._window = FrameWindow(f"lfbullet: {sim.world.name}")
        if self._window.enabled:
            self._window.show(self.frame(sim))

    def new_episode(self) -> None:
        """Build the scene anew on the next frame (an episode with a drawn goal and start)."""
        if self._scene is not None:
            self._scene.close()
            self._scene = None

    def close(self) -> None:
        if self._window is not None:
            self._window.close()
            self._window = None
        if self._scene is not None:
            self._scene.close()
            self._scene = None
