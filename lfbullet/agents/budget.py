"""Per-agent compute accounting: iterations, CPU time and peak memory of each tick
(docs/architecture.md §7).

The runner wraps every ``Agent.tick`` in :meth:`Budget.measure`. Peak memory uses tracemalloc,
which slows Python down, so it is measured only when the run asks for it (``--profile-memory``).
"""

from __future__ import annotations

import time
import tracemalloc
from collections.abc import Callable
from dataclasses import dataclass
from typing import TypeVar

from lfbullet.core.types import AgentOutput

T = TypeVar("T")


@dataclass
class AgentBudget:
    ticks: int = 0
    iterations: int = 0
    cpu_s: float = 0.0
    peak_memory_bytes: int = 0

    def summary(self) -> dict[str, float]:
        """Results-file view: totals, per-tick CPU (ms) and peak memory (kB) if measured."""
        out: dict[str, float] = {"iterations": self.iterations}
        if self.ticks:
            out["cpu_ms_per_tick"] = round(1e3 * self.cpu_s / self.ticks, 4)
        if self.peak_memory_bytes:
            out["peak_memory_kb"] = round(self.peak_memory_bytes / 1024.0, 2)
        return out


class Budget:
    """Accounts the ticks of every agent of a run."""

    def __init__(self, names: list[str], trace_memory: bool = False) -> None:
        self.per_agent = {name: AgentBudget() for name in names}
        self.trace_memory = trace_memory
        if trace_memory and not tracemalloc.is_tracing():
            tracemalloc.start()

    def measure(self, name: str, tick: Callable[[], AgentOutput]) -> AgentOutput:
        account = self.per_agent[name]
        if self.trace_memory:
            tracemalloc.reset_peak()
            base = tracemalloc.get_traced_memory()[0]
        start = time.perf_counter()
        output = tick()
        account.cpu_s += time.perf_counter() - start
        if self.trace_memory:
            peak = tracemalloc.get_traced_memory()[1] - base
            account.peak_memory_bytes = max(account.peak_memory_bytes, peak)
        account.ticks += 1
        account.iterations += int(output.stats.get("iterations", 0))
        return output

    def measure_batch(self, names: list[str], tick: Callable[[], T]) -> T:
        """Account one tick of a batch of robots: its CPU time shared equally by its robots."""
        start = time.perf_counter()
        result = tick()
        share = (time.perf_counter() - start) / len(names)
        for name in names:
            account = self.per_agent[name]
            account.cpu_s += share
            account.ticks += 1
        return result

    def close(self) -> None:
        if self.trace_memory and tracemalloc.is_tracing():
            tracemalloc.stop()
