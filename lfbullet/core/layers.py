"""The package's layers, lowest first: the one table that tests/unit/test_layering.py enforces and
docs/architecture.md shows (its "Layers" block is :func:`layer_table`, checked by a test).

A module may import from its own layer or below, never from above; the units (the entries of
:data:`LAYERS`) of one layer import each other one way only, and so do the modules of one unit.
"""

from __future__ import annotations

from pathlib import Path

# (unit, what it holds), by layer, lowest first.
LAYERS: dict[int, tuple[tuple[str, str], ...]] = {
    1: (
        ("lfbullet.core", "value types, seeds, field schema, geometry, stack registry, SE(2)"),
        ("lfbullet.system", "bounded file reads, atomic writes, locks, progress, parallel runs"),
        ("lfbullet.version", "the package version"),
    ),
    2: (
        ("lfbullet.pso", "particle swarm optimisation: the swarm and its variants"),
        ("lfbullet.estimation", "on-board pose estimators: odometry, GPS, Kalman filters"),
        ("lfbullet.perception", "on-board tracking of movers; team mates in the ring"),
        ("lfbullet.control", "on-board control laws: wheels, formations, fuzzy, flocking, ..."),
        ("lfbullet.planning", "on-board planners: route PSO, obstacle memory, polynomial, A*"),
    ),
    3: (("lfbullet.world", "world files -> frozen WorldSpec, checks, tuned controller files"),),
    4: (("lfbullet.sim", "the engines (dynamic pybullet, kinematic numpy), radio and faults"),),
    5: (("lfbullet.agents", "the on-board stacks a world names; radio messages; budgets"),),
    6: (("lfbullet.simulation", "the observe -> decide -> act loop, batches, the recorder"),),
    7: (
        ("lfbullet.metrics", "mission, swarm and step-response metrics of a recorded run"),
        ("lfbullet.results", "results.json and trajectory.csv; lfbullet.run"),
        ("lfbullet.render", "top-down pictures, plots and videos (the only OpenCV code)"),
        ("lfbullet.envs", "Gymnasium and PettingZoo environments"),
    ),
    8: (
        ("lfbullet.tuning", "off-board PSO tuning of controllers by simulation"),
        ("lfbullet.studies", "the papers' experiments, as functions returning their tables"),
        ("lfbullet.bench", "benchmarks behind scripts/bench.py"),
    ),
    9: (("lfbullet.cli", "the command line: parses, prints, exits"),),
    10: (("lfbullet", "the public API: load_world, Simulation, run"),),
}

# Where the layer order puts a unit that is not a package of its own (one module).
ROOT_MODULES = ("lfbullet.version", "lfbullet.cli")


def units() -> dict[str, int]:
    """Every unit by name -> its layer."""
    return {name: layer for layer, entries in LAYERS.items() for name, _ in entries}


def _shown(name: str) -> str:
    """A unit as the tree shows it: ``sim/``, ``cli.py``, ``__init__.py``."""
    if name == "lfbullet":
        return "__init__.py"
    short = name.removeprefix("lfbullet.")
    return f"{short}.py" if name in ROOT_MODULES else f"{short}/"


def layer_table() -> str:
    """The layer table as docs/architecture.md shows it (a fenced block, lowest layer first)."""
    rows = [
        f"{layer:>2}  lfbullet/{_shown(name):<14} {doc}"
        for layer, entries in LAYERS.items()
        for name, doc in entries
    ]
    return "```\n" + "\n".join(rows) + "\n```"


DOC_PATH = Path(__file__).resolve().parents[2] / "docs" / "architecture.md"
BEGIN, END = "<!-- layer table: python -m lfbullet.core.layers -->", "<!-- end of layer table -->"


def main() -> int:
    """Rewrite the layer table of docs/architecture.md (between its two marker lines)."""
    text = DOC_PATH.read_text(encoding="utf-8")
    head, _, rest = text.partition(BEGIN)
    _, _, tail = rest.partition(END)
    DOC_PATH.write_text(f"{head}{BEGIN}\n{layer_table()}\n{END}{tail}", encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
