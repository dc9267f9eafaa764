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

import numpy as np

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
    """Accounts the ticks of every agent of a run (counters kept as arrays over robots, so a
    batch of thousands of robots is accounted in one step)."""

    def __init__(self, names: list[str], trace_memory: bool = False) -> None:
        self.names = list(names)
        self._index = {name: i for i, name in enumerate(self.names)}
        n = len(self.names)
        self._ticks = np.zeros(n, dtype=np.int64)
        self._iterations = np.zeros(n, dtype=np.int64)
        self._cpu_s = np.zeros(n)
        self._peak = np.zeros(n, dtype=np.int64)
        self.trace_memory = trace_memory
        if trace_memory and not tracemalloc.is_tracing():
            tracemalloc.start()

    @property
    def per_agent(self) -> dict[str, AgentBudget]:
        """Every agent's account so far, by name (a snapshot)."""
        return {
            name: AgentBudget(int(ticks), int(iterations), float(cpu), int(peak))
            for name, ticks, iterations, cpu, peak in zip(
                self.names,
                self._ticks.tolist(),
                self._iterations.tolist(),
                self._cpu_s.tolist(),
                self._peak.tolist(),
                strict=True,
            )
        }

    def measure(self, name: str, tick: Callable[[], AgentOutput]) -> AgentOutput:
        i = self._index[name]
        if self.trace_memory:
            tracemalloc.reset_peak()
            base = tracemalloc.get_traced_memory()[0]
        start = time.perf_counter()
        output = tick()
        self._cpu_s[i] += time.perf_counter() - start
        if self.trace_memory:
            peak = tracemalloc.get_traced_memory()[1] - base
            self._peak[i] = max(int(self._peak[i]), peak)
        self._ticks[i] += 1
        self._iterations[i] += int(output.stats.get("iterations", 0))
        return output

    def measure_batch(self, rows: np.ndarray, tick: Callable[[], T]) -> T:
        """Account one tick of a batch of robots (indices ``rows`` into the names): its CPU
        time shared equally by its robots."""
        start = time.perf_counter()
        result = tick()
        share = (time.perf_counter() - start) / len(rows)
        if len(rows) == len(self._ticks):  # the batch is the whole team: no row indexing
            self._cpu_s += share
            self._ticks += 1
        else:
            self._cpu_s[rows] += share
            self._ticks[rows] += 1
        return result

    def close(self) -> None:
        if self.trace_memory and tracemalloc.is_tracing():
            tracemalloc.stop()
