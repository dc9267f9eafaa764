"""Where the full loop's time goes: cProfile of one run of the loop suite's world
(:func:`lfbullet.bench.loop.bench_world`), each stage's share of ``Simulation.run``.

A stage's time is the time spent in its functions entered from outside them (pstats' per-caller
cumulative times), so a stage that calls itself is counted once:

- physics: the engine's ``step_control_period`` (pybullet's ``stepSimulation`` and its
  substeps on the dynamic engine);
- sensors: ``Sensors.read_arrays`` (rays, encoders, GPS, accelerometer), of which the plan-view
  ray casting (``lfbullet/sim/raycast.py``);
- agents: the batches' ticks (``AgentBudget.measure_batch``), of which the estimator
  (``lfbullet/estimation/batch.py``);
- the rest: truth read, wheel commands, contacts, the recorder and the loop itself.

cProfile's own cost falls on every Python call, so the Python-heavy stages (sensors, agents)
read larger than unprofiled, and physics (one C call per substep) smaller.
"""

from __future__ import annotations

import cProfile
import pstats
from collections.abc import Callable
from dataclasses import dataclass

from lfbullet.bench.loop import bench_world
from lfbullet.simulation.loop import Simulation

Key = tuple[str, int, str]


@dataclass(frozen=True)
class Stage:
    label: str
    wanted: Callable[[Key], bool]


def _function(path: str, name: str) -> Callable[[Key], bool]:
    return lambda key: key[0].replace("\\", "/").endswith(path) and key[2] == name


def _module(path: str) -> Callable[[Key], bool]:
    return lambda key: key[0].replace("\\", "/").endswith(path)


def _engine_step(key: Key) -> bool:
    return "lfbullet/sim/" in key[0].replace("\\", "/") and key[2] == "step_control_period"


STAGES = (
    Stage("physics", _engine_step),
    Stage("sensors", _function("lfbullet/sim/sensors.py", "read_arrays")),
    Stage("of which plan-view ray casting", _module("lfbullet/sim/raycast.py")),
    Stage("agents", _function("lfbullet/agents/budget.py", "measure_batch")),
    Stage("of which the estimator", _module("lfbullet/estimation/batch.py")),
)
REST = "truth read, wheel commands, contacts, recorder, loop"
COUNTS = (5, 100)


def entered(stats: pstats.Stats, wanted: Callable[[Key], bool]) -> float:
    """Seconds spent in the functions ``wanted`` picks, entered from functions it does not."""
    table = stats.stats  # type: ignore[attr-defined]  # {key: (cc, nc, tt, ct, callers)}
    total = 0.0
    for key, (_, _, _, cumulative, callers) in table.items():
        if wanted(key):  # the profile's first call has no caller: its own cumulative time
            total += (
                sum(t[3] for c, t in callers.items() if not wanted(c)) if callers else cumulative
            )
    return total


def shares(n: int, duration_s: float) -> dict[str, float]:
    """Each stage's share (%) of the profiled run of ``n`` robots for ``duration_s``."""
    world = bench_world(n, duration_s)
    profiler = cProfile.Profile()
    with Simulation(world) as sim:
        profiler.enable()
        sim.run()
        profiler.disable()
    stats = pstats.Stats(profiler)
    total = entered(stats, _function("lfbullet/simulation/loop.py", "run"))
    seconds = {s.label: entered(stats, s.wanted) for s in STAGES}
    top = sum(v for k, v in seconds.items() if not k.startswith("of which"))
    seconds[REST] = total - top
    return {label: 100.0 * value / total for label, value in seconds.items()}


def run(quick: bool) -> str:
    duration = 2.0 if quick else 20.0
    columns = {n: shares(n, duration) for n in COUNTS}
    rows = [
        "## Where the full loop's time goes",
        "",
        f"cProfile of one {duration:g} s run of the loop suite's world (go-to-goal robots, "
        "16-ray ring, 240 Hz physics, 20 Hz control), share of `Simulation.run`'s time:",
        "",
        "| part | " + " | ".join(f"N = {n}" for n in COUNTS) + " |",
        "|---|" + "---:|" * len(COUNTS),
    ]
    for label in [s.label for s in STAGES] + [REST]:
        rows.append(
            f"| {label} | " + " | ".join(f"{columns[n][label]:.1f} %" for n in COUNTS) + " |"
        )
    return "\n".join(rows) + "\n"
