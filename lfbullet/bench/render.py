"""Video export speed against bare ``getCameraImage`` (the renderer's own cost per frame).

A run of the default world (two robots, two obstacles) is recorded once; it is then exported
at 320x240 and 640x480, 30 fps, overhead camera, with the default worker count, and with
pybullet's EGL renderer when its plugin loads (llvmpipe on a machine without a GPU). The
baseline, measured in the same process, is one bare ``getCameraImage`` call per frame of the
same scene and camera on one core, with no overlays and no encoding. Targets: export wall time
at most the run's duration at 320x240 and at most twice it at 640x480.
"""

from __future__ import annotations

import dataclasses
import tempfile
import time
from pathlib import Path

import numpy as np

from lfbullet.render import style
from lfbullet.render.camera import parse_camera, track
from lfbullet.render.replay import export_video, render_workers, video_settings
from lfbullet.sim.scene_renderer import SceneRenderer
from lfbullet.simulation.loop import Simulation
from lfbullet.system.files import DEFAULT_WORLD
from lfbullet.world import load_world
from lfbullet.world.spec import WorldSpec

SIZES = ((320, 240), (640, 480))
TARGET_RATIO = {(320, 240): 1.0, (640, 480): 2.0}
FPS = 30


def bare_ms_per_frame(world: WorldSpec, size: tuple[int, int], renderer: str, n: int) -> float:
    """Mean ms of one bare getCameraImage of the world at ``size`` (overhead camera)."""
    colors = [tuple(c / 255 for c in style.robot_color(i)) for i in range(len(world.robots))]
    scene = SceneRenderer(world, colors, renderer)
    try:
        poses = np.array([[r.pose.x, r.pose.y, r.pose.yaw] for r in world.robots])
        cam = track(parse_camera("overhead", world), world, np.zeros(1), poses[None], size)
        scene.render(cam.views[0], cam.projection, size)  # warm-up
        start = time.perf_counter()
        for _ in range(n):
            scene.render(cam.views[0], cam.projection, size)
        return 1e3 * (time.perf_counter() - start) / n
    finally:
        scene.close()


def _egl_available(world: WorldSpec) -> bool:
    try:
        SceneRenderer(world, [], "egl").close()
    except RuntimeError:
        return False
    return True


def run(quick: bool) -> str:
    duration = 10.0 if quick else 60.0
    world = load_world(DEFAULT_WORLD)
    world = dataclasses.replace(
        world, sim=dataclasses.replace(world.sim, duration_s=duration, stop="duration")
    )
    with Simulation(world) as sim:
        result = sim.run()
    renderers = ["tiny"] + (["egl"] if _egl_available(world) else [])
    workers = render_workers()
    rows = [
        "## Video export vs bare getCameraImage",
        "",
        f"Default world, {duration:g} s run, {FPS} fps, overhead camera with overlays, "
        f"{workers} worker process(es). Bare: one getCameraImage per frame on one core, no "
        "overlays, no encoding. Ratio: export wall time / run duration (target in brackets).",
        "",
        "| renderer | size | frames | bare ms/frame | bare total s | export wall s "
        "| wall ms/frame | ratio (target) |",
        "|---|---|---:|---:|---:|---:|---:|---:|",
    ]
    with tempfile.TemporaryDirectory() as tmp:
        for renderer in renderers:
            for size in SIZES:
                bare = bare_ms_per_frame(world, size, renderer, 10 if quick else 30)
                settings = video_settings(
                    world, size=f"{size[0]}x{size[1]}", fps=FPS, renderer=renderer
                )
                report = export_video(world, result.trajectory, Path(tmp) / "v.mp4", settings)
                ratio = report.wall_time_s / result.sim_time_s
                rows.append(
                    f"| {report.renderer} | {size[0]}x{size[1]} | {report.frames} | {bare:.1f} "
                    f"| {bare * report.frames / 1e3:.1f} | {report.wall_time_s:.1f} "
                    f"| {1e3 * report.wall_time_s / report.frames:.1f} "
                    f"| {ratio:.2f} ({TARGET_RATIO[size]:g}) |"
                )
    return "\n".join(rows) + "\n"
