"""``lfbullet.run``: one world, one seed, to its stop condition -> the results document; and
the run folder the command line and ``run(..., out=...)`` both write."""

from __future__ import annotations

import contextlib
import os
from pathlib import Path
from typing import Any

from lfbullet.results.document import atomic_write, build_results, write_run
from lfbullet.simulation.loop import Simulation
from lfbullet.simulation.outcome import RunOptions, RunResult
from lfbullet.simulation.recorder import Trajectory
from lfbullet.system.files import UnreadableFile, read_limited_text
from lfbullet.world import WorldSpec, as_world
from lfbullet.world.safe_yaml import MAX_FILE_BYTES


def run(
    world: WorldSpec | str | os.PathLike[str],
    seed: int | None = None,
    out: str | os.PathLike[str] | None = None,
    options: RunOptions | None = None,
) -> dict[str, Any]:
    """Run ``world`` (a WorldSpec, a world file or a bundled world's name such as
    ``"static_simple"``; ``seed`` None keeps the world's own seed) and return its results
    document (the results.json contract, docs/architecture.md); with ``out`` the run folder
    the command line writes is written there too: results.json, trajectory.csv, world.yaml (when
    the world came from a file), topdown.png and the swarm plots."""
    spec = as_world(world, seed)
    with Simulation(spec, options or RunOptions()) as sim:
        result = sim.run()
    parameters = {"world_file": spec.source, "duration_s": spec.sim.duration_s}
    if out is None:
        return build_results(result, parameters)
    return write_run_folder(Path(out), spec, result, parameters)


def write_run_folder(
    out_dir: Path, world: WorldSpec, result: RunResult, parameters: dict[str, Any]
) -> dict[str, Any]:
    """results.json and trajectory.csv, then world.yaml (the world file's text, so the run can
    be re-rendered or re-run) and the pictures; returns the results document."""
    out_dir.mkdir(parents=True, exist_ok=True)
    document = write_run(out_dir, result, parameters)
    with contextlib.suppress(UnreadableFile):  # a world built in code has no file to keep
        atomic_write(out_dir / "world.yaml", read_limited_text(world.source, MAX_FILE_BYTES))
    write_pictures(out_dir, world, result.trajectory, parameters.get("planner"))
    return document


def write_pictures(
    out_dir: Path, world: WorldSpec, trajectory: Trajectory, planner: str | None = None
) -> None:
    """topdown.png and, for swarm teams, one metric plot per team (swarm_<team>.png)."""
    from lfbullet.render.swarm_plots import save_swarm_plots
    from lfbullet.render.topdown import topdown
    from lfbullet.render.video import save_png

    save_png(out_dir / "topdown.png", topdown(world, trajectory, planner))
    save_swarm_plots(out_dir, world, trajectory)
