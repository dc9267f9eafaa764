"""Benchmarks run by ``scripts/bench.py``; each module exposes ``run(quick: bool) -> str``.

A benchmark returns a markdown section (tables with the machine-independent baseline it is
compared against, measured in the same run) for BENCHMARKS.md.
"""

SUITES: tuple[str, ...] = (
    "loop",
    "scale",
    "pso",
    "fuzzy",
    "render",
    "route",
    "swarm",
    "noise",
    "tuning",
)
