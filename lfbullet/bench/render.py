"""Video export speed against bare ``getCameraImage`` (the renderer's own cost per frame).

A run of the default world (two robots, two obstacles) is recorded once; it is then exported
at 320x240 and 640x480, 30 fps, overhead camera, with the default worker count, and with
pybullet's EGL renderer when its plugin loads (llvmpipe on a machine without a GPU). The
baseline, measured in the same process, is one bare ``getCameraImage`` call per frame of the
same scene and camera on one core, with no overlays and no encoding, timed on this process's
CPU time (what one idle core gives). The export is timed on the wall clock (the target's
terms) and on the CPU time of this process and its render workers (the wall clock on a shared
machine also counts the time other processes held the cores). Targets: export wall time at
most the run's duration at 320x240 and at most twice it at 640x480. ``--quick``: a 2 s run,
320x240, TinyRenderer, rendered in-process.
"""

from __future__ import annotations

import dataclasses
import resource
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lfbullet.render import style
from lfbullet.render.camera import parse_camera, track
from lfbullet.render.replay import export_video, render_workers, video_settings
from lfbullet.sim.scene_renderer import SceneRenderer
from lfbullet.simulation.loop import Simulation
from lfbullet.simulation.recorder import Trajectory
from lfbullet.system.files import DEFAULT_WORLD
from lfbullet.world import load_world
from lfbullet.world.spec import WorldSpec

SIZES = ((320, 240), (640, 480))
TARGET_RATIO = {(320, 240): 1.0, (640, 480): 2.0}
FPS = 30


def bare_ms_per_frame(world: WorldSpec, size: tuple[int, int], renderer: str, n: int) -> float:
    """Mean CPU ms of one bare getCameraImage of the world at ``size`` (overhead camera)."""
    colors = [tuple(c / 255 for c in style.robot_color(i)) for i in range(len(world.robots))]
    scene = SceneRenderer(world, colors, renderer)
    try:
        poses = np.array([[r.pose.x, r.pose.y, r.pose.yaw] for r in world.robots])
        cam = track(parse_camera("overhead", world), world, np.zeros(1), poses[None], size)
        scene.render(cam.views[0], cam.projection, size)  # warm-up
        start = time.process_time()
        for _ in range(n):
            scene.render(cam.views[0], cam.projection, size)
        return 1e3 * (time.process_time() - start) / n
    finally:
        scene.close()


def cpu_seconds() -> float:
    """CPU time of this process and of its finished child processes (the render workers)."""
    own, children = (
        resource.getrusage(who) for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)
    )
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def _egl_available(world: WorldSpec) -> bool:
    try:
        SceneRenderer(world, [], "egl").close()
    except RuntimeError:
        return False
    return True


@dataclass(frozen=True)
class ExportFigures:
    renderer: str
    frames: int
    bare_ms: float
    wall_s: float
    cpu_s: float


def recorded_run(duration_s: float) -> tuple[WorldSpec, Trajectory, float]:
    """The default world run for ``duration_s``: (world, trajectory, sim seconds)."""
    world = load_world(DEFAULT_WORLD)
    world = dataclasses.replace(
        world, sim=dataclasses.replace(world.sim, duration_s=duration_s, stop="duration")
    )
    with Simulation(world) as sim:
        result = sim.run()
    return world, result.trajectory, result.sim_time_s


def measure_export(
    world: WorldSpec,
    trajectory: Trajectory,
    renderer: str,
    size: tuple[int, int],
    workers: int,
    bare_frames: int,
) -> ExportFigures:
    """Bare CPU ms per frame, then the export's wall and CPU seconds (into a temporary file)."""
    bare = bare_ms_per_frame(world, size, renderer, bare_frames)
    settings = video_settings(world, size=f"{size[0]}x{size[1]}", fps=FPS, renderer=renderer)
    with tempfile.TemporaryDirectory() as tmp:
        cpu = cpu_seconds()
        report = export_video(world, trajectory, Path(tmp) / "v.mp4", settings, workers)
        cpu = cpu_seconds() - cpu
    return ExportFigures(report.renderer, report.frames, bare, report.wall_time_s, cpu)


def run(quick: bool) -> str:
    duration = 2.0 if quick else 60.0
    world, trajectory, sim_s = recorded_run(duration)
    renderers = ["tiny"] + (["egl"] if not quick and _egl_available(world) else [])
    sizes = SIZES[:1] if quick else SIZES
    workers = 1 if quick else render_workers()
    rows = [
        "## Video export vs bare getCameraImage",
        "",
        f"Default world, {duration:g} s run, {FPS} fps, overhead camera with overlays, "
        f"{workers} worker process(es). Bare: one getCameraImage per frame on one core, no "
        "overlays, no encoding, CPU time. Export CPU s: this process and its workers. Ratio: "
        "export wall time / run duration (target in brackets).",
        "",
        "| renderer | size | frames | bare ms/frame | bare total s | export wall s "
        "| wall ms/frame | export CPU s | ratio (target) |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for renderer in renderers:
        for size in sizes:
            f = measure_export(world, trajectory, renderer, size, workers, 10 if quick else 30)
            rows.append(
                f"| {f.renderer} | {size[0]}x{size[1]} | {f.frames} | {f.bare_ms:.1f} "
                f"| {f.bare_ms * f.frames / 1e3:.1f} | {f.wall_s:.1f} "
                f"| {1e3 * f.wall_s / f.frames:.1f} | {f.cpu_s:.1f} "
                f"| {f.wall_s / sim_s:.2f} ({TARGET_RATIO[size]:g}) |"
            )
    return "\n".join(rows) + "\n"
