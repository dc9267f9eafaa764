"""What a run is asked for and what it gives back: RunOptions, the stop reasons, RunResult, one
array-level tick (BatchTick), and the error of a Simulation used after close()."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfbullet.simulation.recorder import Trajectory
from lfbullet.world.spec import WorldSpec

# Stop reason of a run whose true pose became NaN or infinite (the run failed; exit 1).
NON_FINITE = "non_finite_pose"


# Every stop_reason a run can end with (docs/results.md lists them; a test checks).
STOP_REASONS = (
    "leader_at_goal",
    "all_at_goal",
    "any_at_goal",
    "duration",
    "agent_failed",
    NON_FINITE,
    "interrupted",
)


class SimulationClosed(ValueError):
    """observe(), decide(), act(), step() or run() on a Simulation after its close()."""


@dataclass(frozen=True)
class RunOptions:
    gui: bool = False
    trace_memory: bool = False
    # False: keep only contact episodes (no trajectory, no spool files; run() is unavailable).
    record: bool = True
    # False: every robot ticks its own agent, never a batch (a benchmark that times agents' ticks).
    batch: bool = True


@dataclass(frozen=True)
class BatchTick:
    """One tick of :meth:`Simulation.step_arrays`, rows in world order."""

    wheels: np.ndarray  # (N, 2) commanded [left, right] wheel speeds, rad/s
    estimates: np.ndarray  # (N, 3) pose beliefs (NaN rows: none)
    modes: np.ndarray  # (N,) mode names


@dataclass(frozen=True)
class RunResult:
    world: WorldSpec
    seed: int
    trajectory: Trajectory
    budgets: dict[str, dict[str, float]]
    completed: bool
    interrupted: bool
    stop_reason: str
    sim_time_s: float
    wall_time_s: float
    agent_status: dict[str, str]
    radio: dict[str, int]
    warnings: tuple[str, ...] = ()  # what agents noted during the run, each once
