"""``lfbullet.run``: one world, one seed, to its stop condition -> the results document."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from lfbullet.results.document import build_results, write_run
from lfbullet.simulation.loop import RunOptions, Simulation
from lfbullet.world import WorldSpec, as_world


def run(
    world: WorldSpec | str | os.PathLike[str],
    seed: int | None = None,
    out: str | os.PathLike[str] | None = None,
    options: RunOptions | None = None,
) -> dict[str, Any]:
    """Run ``world`` (a WorldSpec or a world file; ``seed`` None keeps the world's own seed)
    and return its results document (the results.json contract, docs/architecture.md);
    with ``out`` the run's results.json and trajectory.csv are written there as well."""
    spec = as_world(world, seed)
    with Simulation(spec, options or RunOptions()) as sim:
        result = sim.run()
    parameters = {"world_file": spec.source, "duration_s": spec.sim.duration_s}
    if out is None:
        return build_results(result, parameters)
    return write_run(Path(out), result, parameters)
