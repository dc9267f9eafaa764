"""Benchmarks run by ``scripts/bench.py``; each module exposes ``run(quick: bool) -> str``.

A benchmark returns a markdown section (tables with the machine-independent baseline it is
compared against, measured in the same run) for BENCHMARKS.md.
"""

import importlib.util

SUITES: tuple[str, ...] = (
    "loop",
    "profile",
    "scale",
    "pso",
    "fuzzy",
    "render",
    "route",
    "swarm",
    "noise",
    "tuning",
)


def installed(module: str) -> bool:
    """Whether the optional peer ``module`` (pyswarms, irsim: the ``bench`` extra) is importable;
    a suite leaves its column empty and says so when it is not."""
    return importlib.util.find_spec(module) is not None
