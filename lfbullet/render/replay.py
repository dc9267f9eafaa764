"""Render a run's video from its recorded trajectory, in worker processes.

A 640x480 TinyRenderer frame costs about 0.1 s, so frames are not rendered inside the control
loop. After a run, each worker rebuilds the scene once
(:class:`~lfbullet.sim.scene_renderer.SceneRenderer`) and renders chunks of frames with their
overlays; the parent streams the chunks, in order, into one
:class:`~lfbullet.render.video.VideoRecorder`. A bounded window of chunks in flight keeps memory
flat, and workers ignore SIGINT so Ctrl-C reaches the parent alone, whose recorder then closes a
playable file.
"""

from __future__ import annotations

import collections
import itertools
import multiprocessing
import os
import signal
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lfbullet.render import overlays, style
from lfbullet.render.camera import CameraChoice, CameraTrack, parse_camera, track
from lfbullet.render.timeline import Timeline, timeline
from lfbullet.render.video import NullRecorder, VideoRecorder, open_recorder
from lfbullet.sim.scene_renderer import SceneRenderer
from lfbullet.simulation.recorder import Trajectory
from lfbullet.world.spec import WorldSpec

CHUNK_FRAMES = 15
MAX_FPS = 240
MAX_SIDE_PX = 4096


@dataclass(frozen=True)
class VideoSettings:
    camera: CameraChoice
    size: tuple[int, int]
    fps: int
    renderer: str


def parse_size(text: str) -> tuple[int, int]:
    """``WxH`` -> (W, H); ValueError unless both are even and in [2, MAX_SIDE_PX]."""
    w, sep, h = text.lower().partition("x")
    if not sep or not w.isdigit() or not h.isdigit():
        raise ValueError(f"size must look like 640x480, got '{text}'")
    return check_size((int(w), int(h)))


def check_size(size: tuple[int, int]) -> tuple[int, int]:
    w, h = size
    if not (2 <= w <= MAX_SIDE_PX and 2 <= h <= MAX_SIDE_PX) or w % 2 or h % 2:
        raise ValueError(f"size {w}x{h}: width and height must be even, 2..{MAX_SIDE_PX} px")
    return w, h


def video_settings(
    world: WorldSpec,
    camera: str | None = None,
    size: str | None = None,
    fps: int | None = None,
    renderer: str | None = None,
) -> VideoSettings:
    """The world's render block with command-line overrides.

    ValueError names where the bad value came from: ``--size: ...`` for an override,
    ``worlds/x.yaml: render.size: ...`` for the world file.
    """

    def where(option: str, override: object) -> str:
        return f"--{option}" if override is not None else f"{world.source}: render.{option}"

    try:
        choice = parse_camera(camera or world.render.camera, world)
    except ValueError as error:
        raise ValueError(f"{where('camera', camera)}: {error}") from None
    try:
        frame_size = parse_size(size) if size is not None else check_size(world.render.size)
    except ValueError as error:
        raise ValueError(f"{where('size', size)}: {error}") from None
    rate = world.render.fps if fps is None else fps
    if not (0 < rate <= MAX_FPS):
        raise ValueError(f"{where('fps', fps)}: must be in 1..{MAX_FPS}, got {rate}")
    return VideoSettings(choice, frame_size, rate, renderer or world.render.renderer)


@dataclass(frozen=True)
class VideoReport:
    """What an export produced; written beside the run as video.json."""

    path: str
    codec: str  # vp9, h264, mpeg4 (see lfbullet.render.video.codec_for), none without a file
    frames: int
    fps: int
    size: tuple[int, int]
    camera: str
    renderer: str
    workers: int
    wall_time_s: float
    interrupted: bool


@dataclass(frozen=True)
class _Job:
    world: WorldSpec
    frames: Timeline
    track: CameraTrack
    overlay: overlays.OverlayData
    camera_robot: int  # the on-board camera's robot (its name label is hidden), or -1
    rays_robot: int  # the chase or on-board camera's robot (its ring rays are drawn), or -1
    renderer: str


class _Worker:
    """One process's scene and the frames it renders."""

    def __init__(self, job: _Job) -> None:
        self.job = job
        colors = [
            tuple(c / 255.0 for c in style.robot_color(i)) for i in range(len(job.world.robots))
        ]
        self.scene = SceneRenderer(job.world, colors, job.renderer)

    def render(self, lo: int, hi: int) -> tuple[str, np.ndarray]:
        job, out = self.job, []
        for k in range(lo, hi):
            self.scene.place(job.frames.poses[k], job.frames.moving[k])
            view = job.track.views[k]
            image, bodies = self.scene.render_layers(view, job.track.projection, job.track.size)
            overlays.draw(
                image,
                job.overlay,
                float(job.frames.t[k]),
                view,
                job.track.projection,
                job.camera_robot,
                bodies,
                job.rays_robot,
            )
            out.append(image)
        return self.scene.renderer, np.stack(out)


_WORKER: _Worker | None = None


def _init_worker(job: _Job) -> None:
    global _WORKER
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)  # pybullet's C code prints banners on stdout; workers have nothing to say
    _WORKER = _Worker(job)


def _render_chunk(bounds: tuple[int, int]) -> tuple[str, np.ndarray]:
    assert _WORKER is not None
    return _WORKER.render(*bounds)


def render_workers() -> int:
    return max(1, min(2, os.cpu_count() or 1))


def _stream(  # noqa: ANN001
    job: _Job, chunks: list[tuple[int, int]], workers: int, recorder, used: list[str]
) -> None:
    """Render ``chunks`` in order into ``recorder``; each chunk's renderer name is appended to
    ``used`` as it arrives (so an interrupted video still records what rendered it)."""
    if workers <= 1:
        worker = _Worker(job)
        try:
            for lo, hi in chunks:
                renderer, block = worker.render(lo, hi)
                used.append(renderer)
                for frame in block:
                    recorder.write(frame)
        finally:
            worker.scene.close()
        return
    # spawn, not fork: the parent may hold native threads (OpenCV, an EGL driver) whose locks a
    # forked child would inherit held. Callers' scripts therefore need an __main__ guard.
    context = multiprocessing.get_context("spawn")
    # Workers start with SIGINT blocked (the mask is inherited across exec; their initializer
    # then ignores it), so a Ctrl-C while they start cannot print their tracebacks; the parent
    # takes it once the pool is up, where leaving the with-block stops the workers.
    blocked = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        pool = context.Pool(workers, initializer=_init_worker, initargs=(job,))
    except BaseException:
        signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
        raise
    with pool:
        signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
        todo = iter(chunks)
        pending = collections.deque(
            pool.apply_async(_render_chunk, (bounds,))
            for bounds in itertools.islice(todo, 2 * workers)
        )
        while pending:
            renderer, block = pending.popleft().get()
            used.append(renderer)
            bounds = next(todo, None)
            if bounds is not None:
                pending.append(pool.apply_async(_render_chunk, (bounds,)))
            for frame in block:
                recorder.write(frame)


def export_video(
    world: WorldSpec,
    traj: Trajectory,
    path: str | os.PathLike[str] | None,
    settings: VideoSettings,
    workers: int | None = None,
) -> VideoReport:
    """Render ``traj`` to ``path`` (None: nothing, through a null recorder) and report on it.

    Ctrl-C while rendering stops early; the file then holds the frames written so far, and
    the report says ``interrupted``. With more than one worker, processes are spawned, so a
    calling script needs the usual ``if __name__ == "__main__":`` guard.
    """
    started = time.perf_counter()
    frames = timeline(traj, settings.fps)
    job = _Job(
        world=world,
        frames=frames,
        track=track(settings.camera, world, frames.t, frames.poses, settings.size),
        overlay=overlays.OverlayData.of(world, traj),
        camera_robot=settings.camera.robot if settings.camera.kind == "robot" else -1,
        rays_robot=settings.camera.robot,
        renderer=settings.renderer,
    )
    chunks = [
        (lo, min(lo + CHUNK_FRAMES, frames.frames)) for lo in range(0, frames.frames, CHUNK_FRAMES)
    ]
    workers = min(workers or render_workers(), len(chunks))
    recorder: VideoRecorder | NullRecorder = open_recorder(path, settings.fps, settings.size)
    interrupted, used = False, list[str]()
    with recorder:
        try:
            if recorder.active:
                _stream(job, chunks, workers, recorder, used)
        except KeyboardInterrupt:
            interrupted = True
    # The renderer that drew the frames; before the first chunk arrives, the one asked for.
    renderer = used[-1] if used else (settings.renderer if recorder.active else "none")
    if interrupted and recorder.active and recorder.frames == 0 and path is not None:
        Path(path).unlink(missing_ok=True)  # stopped before a frame: no placeholder video
    return VideoReport(
        path=str(Path(path)) if path is not None else "",
        codec=recorder.codec,
        frames=recorder.frames,
        fps=settings.fps,
        size=settings.size,
        camera=settings.camera.label,
        renderer=renderer,
        workers=workers if recorder.active else 0,
        wall_time_s=round(time.perf_counter() - started, 3),
        interrupted=interrupted,
    )
