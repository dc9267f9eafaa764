"""Command-line entry points; scripts/run_world.py and the ``lfbullet`` script call main().

``lfbullet [WORLD] [options]`` runs a world — a file, or a bundled world by name (``lfbullet
u_trap``; ``lfbullet --list-worlds`` lists them); ``lfbullet render RUN_DIR [options]``
re-renders a finished run's topdown.png and video (any camera) from its trajectory.

Exit codes: 0 the run completed (whatever the mission's outcome); 2 bad input, one line naming
the file and field (also: the --out directory is in use by another run); 1 an internal error
(one line; the traceback goes to ``error.log`` in the run directory) or a failed run (a pose
became non-finite; partial results are written); 130 interrupted by Ctrl-C or SIGTERM (the
results so far are written and marked ``interrupted``).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import signal
import sys
import time
import traceback
from collections.abc import Callable
from pathlib import Path

from lfbullet.system.arguments import ArgumentParser
from lfbullet.system.files import (
    DATA_ROOT,
    DEFAULT_WORLD,
    AmbiguousWorld,
    bundled_worlds,
    read_limited_text,
    resolve_world_file,
    world_first_sentence,
)
from lfbullet.system.run_lock import RunDirBusy, RunDirLock
from lfbullet.world import WorldError, load_world
from lfbullet.world.errors import one_line
from lfbullet.world.load import no_such_world
from lfbullet.world.safe_yaml import MAX_FILE_BYTES
from lfbullet.world.spec import MAX_DURATION_S, WorldSpec
from lfbullet.world.stack_checks import world_warnings

EXIT_INTERRUPTED = 130  # the shell's convention for a process ended by SIGINT (128 + 2)


class UsageError(Exception):
    """Bad command-line input; reported as one line with exit code 2."""


def _parser() -> argparse.ArgumentParser:
    p = ArgumentParser(
        prog="lfbullet",
        description="Run an lfbullet world file, or a bundled world by name (--list-worlds).",
        epilog="Re-render a finished run's topdown.png and video with any camera: lfbullet render "
        "RUN_DIR [--video FILE] [--camera ...] (lfbullet render --help). Exit codes: 0 done, "
        "2 bad input, 1 internal error or failed run, 130 interrupted.",
    )
    p.add_argument(
        "world",
        nargs="?",
        default=str(DEFAULT_WORLD),
        help="world YAML file, or a bundled world's name (see --list-worlds)",
    )
    p.add_argument("--list-worlds", action="store_true", help="list the bundled worlds and exit")
    p.add_argument("--seed", type=int, help="root seed (overrides the world's)")
    p.add_argument(
        "--planner", choices=("opso", "gpso", "gpso_inertia", "dpso"), help="leader's swarm variant"
    )
    p.add_argument("--duration", type=float, help="longest run, sim seconds")
    p.add_argument("--out", type=Path, help="run directory (default runs/<world>-<seed>/)")
    p.add_argument("--gui", action="store_true", help="open the pybullet GUI")
    p.add_argument(
        "--profile-memory",
        action="store_true",
        help="measure each agent's peak memory per tick (tracemalloc; slower)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress line")
    p.add_argument(
        "--video",
        type=Path,
        help="after the run, render it to this .webm (VP9) or .mp4 (H.264 with the video extra)",
    )
    _video_options(p)
    return p


def _video_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--camera", help="overhead, chase:NAME or robot:NAME (default: world's)")
    p.add_argument("--fps", type=int, help="video frames per second of sim time")
    p.add_argument("--size", help="video frame size WxH, even, e.g. 640x480")
    p.add_argument("--renderer", choices=("auto", "tiny", "egl"), help="pybullet renderer")
    p.add_argument("--workers", type=int, help="render processes (default: up to 2 cores)")


def _render_parser() -> argparse.ArgumentParser:
    p = ArgumentParser(
        prog="lfbullet render", description="Re-render a finished run's pictures and video."
    )
    p.add_argument("run_dir", type=Path, help="a run directory (results.json, trajectory.csv)")
    p.add_argument(
        "--video", type=Path, help="video path, .webm or .mp4 (default RUN_DIR/video.webm)"
    )
    _video_options(p)
    return p


def resolve_world(name: str) -> Path:
    """The world file ``name`` means: a file at that path, else a bundled world by its listed
    name (``u_trap``, ``swarm/mataric_n5``, ``mataric_n5`` when unambiguous, with or without
    ``.yaml`` or ``worlds/``, from any directory; a folder named like it never hides it), else a
    UsageError."""
    try:
        path = resolve_world_file(name)
    except AmbiguousWorld as error:
        raise UsageError(str(error)) from None
    if path.exists() or os.path.islink(path):
        return path
    raise UsageError(no_such_world(name))


def list_worlds() -> int:
    """``lfbullet --list-worlds``: each bundled world's name and the first sentence of what it
    shows, whole, wrapped to the terminal under a hanging indent (continuation lines start
    with spaces; a name never does)."""
    import shutil
    import textwrap

    worlds = bundled_worlds()
    width = max(map(len, worlds), default=0)
    columns = max(shutil.get_terminal_size((100, 24)).columns, width + 40)
    for name, path in worlds.items():
        lines = textwrap.wrap(
            world_first_sentence(path),
            columns - 1,
            initial_indent=f"{name:<{width}}  ",
            subsequent_indent=" " * (width + 2),
            break_on_hyphens=False,
            break_long_words=False,
        )
        print("\n".join(lines) if lines else name)
    return 0


def check_video_target(video: Path | None) -> None:
    """Refuse an unusable --video path before any simulation work (not after the run)."""
    if video is None:
        return
    if video.is_dir():
        raise UsageError(f"--video: {video} is a directory; give a file, e.g. {video / 'run.webm'}")
    folder = video.parent
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise UsageError(f"--video: cannot create {folder}: {error.strerror}") from None
    if not os.access(folder, os.W_OK | os.X_OK):
        raise UsageError(f"--video: {folder} is not writable")


def video_settings(world: WorldSpec, args: argparse.Namespace):  # noqa: ANN201
    """The video settings of the world file and the command line, or a UsageError."""
    from lfbullet.render.replay import video_settings as settings
    from lfbullet.render.video import codec_for

    if args.workers is not None and args.workers < 1:
        raise UsageError(f"--workers: must be at least 1, got {args.workers}")
    if args.video is not None:
        try:
            codec = codec_for(args.video)
        except ValueError as error:
            raise UsageError(f"--video: {error}") from None
        if codec == "mpeg4":
            print(
                f"lfbullet: warning: --video {one_line(str(args.video))}: no H.264 encoder here "
                "(pip install 'lfbullet[video]'), so this .mp4 is MPEG-4 Part 2, which browsers "
                "do not play; .webm (VP9) plays everywhere",
                file=sys.stderr,
            )
    try:
        return settings(world, args.camera, args.size, args.fps, args.renderer)
    except ValueError as error:
        raise UsageError(str(error)) from None


def write_pictures(
    out_dir: Path,
    world: WorldSpec,
    trajectory,  # noqa: ANN001 - lfbullet.simulation.recorder.Trajectory
    planner: str | None,
    video: Path | None,
    settings,  # noqa: ANN001 - lfbullet.render.replay.VideoSettings
    workers: int | None,
) -> tuple[str, bool]:
    """topdown.png always; the video and its video.json sidecar when ``video`` is given.

    Returns the line to print and whether Ctrl-C / SIGTERM cut the video short (the frames
    rendered so far are kept)."""
    from lfbullet.render.replay import export_video
    from lfbullet.results.document import atomic_write, json_text
    from lfbullet.results.runner import write_pictures as write_topdown

    write_topdown(out_dir, world, trajectory, planner)
    if video is None:
        return "", False
    report = export_video(world, trajectory, video, settings, workers)
    atomic_write(out_dir / "video.json", json_text(video_record(out_dir, report)))
    cut = ", interrupted" if report.interrupted else ""
    line = (
        f"; video {video} ({report.frames} frames, {report.codec}, {report.camera}, "
        f"{report.renderer}, {report.wall_time_s:.1f} s{cut})"
    )
    return line, report.interrupted


def video_record(out_dir: Path, report) -> dict:  # noqa: ANN001 - replay.VideoReport
    """video.json's new content: the latest video's report at the top level and, under
    ``videos``, every video rendered from this run (one entry per file, the latest last), so a
    re-render keeps the earlier video's record."""
    import json

    latest = dataclasses.asdict(report)
    earlier: list = []
    try:
        old = json.loads(read_limited_text(out_dir / "video.json", MAX_FILE_BYTES))
    except (ValueError, OSError):  # none yet, or unreadable: start the list anew
        old = None
    if isinstance(old, dict):
        listed = old.get("videos")
        earlier = listed if isinstance(listed, list) else [{k: v for k, v in old.items()}]
    videos = [v for v in earlier if isinstance(v, dict) and v.get("path") != latest["path"]]
    return {**latest, "videos": [*videos, latest]}


def apply_overrides(world: WorldSpec, args: argparse.Namespace) -> WorldSpec:
    """The world with the command line's --duration and --planner applied."""
    if args.duration is not None:
        if not (0.0 < args.duration <= MAX_DURATION_S):
            raise UsageError(
                f"--duration: must be in (0, {MAX_DURATION_S:g}] s, got {args.duration}"
            )
        world = dataclasses.replace(
            world, sim=dataclasses.replace(world.sim, duration_s=args.duration)
        )
    if args.planner is not None:
        agents = dict(world.agents)
        changed = False
        for role, spec in agents.items():
            if hasattr(spec.params, "planner"):
                params = dataclasses.replace(spec.params, planner=args.planner)
                agents[role] = dataclasses.replace(spec, params=params)
                changed = True
        if not changed:
            raise UsageError(f"--planner: {world.source}: no agent in this world runs a planner")
        world = dataclasses.replace(world, agents=agents)
    return world


class _Progress:
    """A single self-overwriting status line on a terminal, at most twice a second."""

    def __init__(self, duration_s: float, enabled: bool) -> None:
        self.duration_s = duration_s
        self.enabled = enabled
        self._last = 0.0

    def __call__(self, sim_t: float, wall_s: float) -> None:
        if not self.enabled or wall_s - self._last < 0.5 or wall_s < 2.0:
            return
        self._last = wall_s
        rtf = sim_t / wall_s if wall_s > 0 else 0.0
        sys.stderr.write(f"\r  t = {sim_t:7.1f} / {self.duration_s:.0f} s   {rtf:6.1f}x real time ")
        sys.stderr.flush()

    def done(self) -> None:
        if self.enabled and self._last:
            sys.stderr.write("\n")


def run_world(args: argparse.Namespace) -> int:
    if args.list_worlds:
        return list_worlds()
    world_file = resolve_world(args.world)
    world = load_world(world_file, seed_override=args.seed)
    world = apply_overrides(world, args)
    for warning in world_warnings(world):
        print(f"lfbullet: warning: {world.source}: {one_line(warning)}", file=sys.stderr)
    if args.gui and world.sim.engine == "kinematic":
        raise UsageError(f"--gui: {args.world} runs sim.engine kinematic; the GUI needs dynamic")
    check_video_target(args.video)
    settings = video_settings(world, args)
    check_display(args.gui)
    out_dir = args.out or Path("runs") / f"{world.name}-{world.seed}"
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise UsageError(f"--out: cannot create {out_dir}: {error.strerror}") from error
    with RunDirLock(out_dir, kind="run"):  # never into a tuning's folder (issue 25)
        return _run_locked(args, world, world_file, settings, out_dir)


def _run_locked(args, world, world_file, settings, out_dir) -> int:  # noqa: ANN001
    """The run itself, once the input is known good and ``out_dir`` is locked."""
    # Imported only once the input is known good: pybullet prints a banner when it loads, and a
    # bad world file should get exactly one line.
    from lfbullet.results.document import atomic_write, write_run
    from lfbullet.simulation.loop import Simulation
    from lfbullet.simulation.outcome import NON_FINITE, RunOptions

    progress = _Progress(world.sim.duration_s, sys.stderr.isatty() and not args.quiet)
    started = time.perf_counter()
    try:
        with Simulation(world, RunOptions(gui=args.gui, trace_memory=args.profile_memory)) as sim:
            result = sim.run(progress)
    finally:
        progress.done()
    parameters = {
        "world_file": _shown_path(world_file),
        "planner": args.planner,
        "duration_s": world.sim.duration_s,
    }
    document = write_run(out_dir, result, parameters)
    # Keep the world beside its results so the run can be re-rendered or re-run later.
    atomic_write(out_dir / "world.yaml", read_limited_text(world_file, MAX_FILE_BYTES))
    if result.stop_reason == NON_FINITE:
        print(
            f"lfbullet: {world.source}: the run failed at t = {result.sim_time_s:.2f} s: a "
            f"robot's pose became NaN or infinite (the physics blew up); results in {out_dir}/",
            file=sys.stderr,
        )
        return 1
    print(
        one_line(
            f"{world.name} seed {world.seed}: {outcome_text(document['team'])}; stopped by "
            f"{result.stop_reason} at {result.sim_time_s:.1f} s sim "
            f"({time.perf_counter() - started:.1f} s wall); collisions "
            f"{sum(document['team']['collisions'].values())}; results in {out_dir}/"
        ),
        flush=True,
    )
    pictures, cut = write_pictures(  # an interrupted run still gets the video of what it ran
        out_dir, world, result.trajectory, args.planner, args.video, settings, args.workers
    )
    print(one_line(f"  topdown.png{pictures}"))
    return EXIT_INTERRUPTED if result.interrupted or cut else 0


def outcome_text(team: dict) -> str:
    """The mission's outcome, worded the same whatever stopped the run (the stop reason is
    printed apart from it): ``goal reached in 41.2 s``, ``goal not reached`` or ``no goal``."""
    if team.get("success") is None:
        return "no goal"
    if not team["success"]:
        return "goal not reached"
    reached = team.get("time_to_goal_s")
    return "goal reached" if reached is None else f"goal reached in {reached:.1f} s"


def _shown_path(path: Path) -> str:
    """``path`` relative to the repository (or the installed bundled data) when it lies inside
    it (results of two checkouts, or of one run from two folders, then name the same world
    file), else as given."""
    try:
        return path.resolve().relative_to(DATA_ROOT.resolve()).as_posix()
    except ValueError:
        return str(path)


def check_display(gui: bool) -> None:
    """UsageError for ``--gui`` where no window can open (Linux without an X display): the
    pybullet GUI would otherwise die with a raw X error after the world was built."""
    if gui and sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
        raise UsageError("--gui: no display to open a window on (DISPLAY is not set); drop --gui")


def render_run(args: argparse.Namespace) -> int:
    """``lfbullet render RUN_DIR``: topdown.png and a video from a finished run's files."""
    from lfbullet.render.rundir import load_run

    try:
        run = load_run(args.run_dir)
    except (FileNotFoundError, ValueError) as error:
        raise UsageError(str(error)) from None
    video = args.video or args.run_dir / "video.webm"
    check_video_target(video)
    settings = video_settings(run.world, args)
    with RunDirLock(args.run_dir):
        pictures, cut = write_pictures(
            args.run_dir, run.world, run.trajectory, run.planner, video, settings, args.workers
        )
    print(one_line(f"{args.run_dir}: topdown.png{pictures}"))
    return EXIT_INTERRUPTED if cut else 0


def _terminate(signum: int, frame: object) -> None:
    """SIGTERM handler: end the run as Ctrl-C does (results kept, marked interrupted)."""
    raise KeyboardInterrupt


def bad_input(error: Exception) -> int:
    """Report bad input as every command does: one line ``lfbullet: file: field: message`` on
    stderr; returns the exit code, 2."""
    print(f"lfbullet: {one_line(str(error))}", file=sys.stderr)
    return 2


def run_study(study: Callable[[], object]) -> int:
    """A study script's ending: print what ``study()`` returns (its StudySummary) and exit 0, or
    report a bad world file (:class:`WorldError`) with :func:`bad_input` and exit 2."""
    try:
        summary = study()
    except WorldError as error:
        return bad_input(error)
    print(summary)
    return 0


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    rendering = bool(argv) and argv[0] == "render"
    args = _render_parser().parse_args(argv[1:]) if rendering else _parser().parse_args(argv)
    previous = signal.signal(signal.SIGTERM, _terminate)
    try:
        return render_run(args) if rendering else run_world(args)
    except (WorldError, UsageError, RunDirBusy) as error:
        return bad_input(error)
    except KeyboardInterrupt:  # outside the loop (loading, writing): nothing half-written
        print("lfbullet: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:  # stdout closed early (e.g. piped into head): results are written
        sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - keep interpreter shutdown quiet
        return 0
    except Exception as error:  # noqa: BLE001 - the one place internal errors become exit 1
        log = Path(getattr(args, "out", None) or getattr(args, "run_dir", "runs")) / "error.log"
        try:
            log.parent.mkdir(parents=True, exist_ok=True)
            log.write_text(traceback.format_exc())
            where = f" (traceback in {log})"
        except OSError:
            where = ""
        message = one_line(f"{type(error).__name__}: {error}{where}")
        print(f"lfbullet: internal error: {message}", file=sys.stderr)
        return 1
    finally:
        signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":
    sys.exit(main())
