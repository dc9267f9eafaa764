"""One evaluation interface for many independent simulations (DESIGN §9).

Studies, seed sweeps and parameter tuning call :func:`evaluate` with a picklable function and a
list of tasks; results come back in task order whatever the backend, so a study's output does
not depend on scheduling. Backends: ``serial`` (debugging, tests), ``process`` (the default:
a local process pool, one worker per core) and ``ray`` (clusters; ``pip install lfbullet[ray]``).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from typing import Literal, TypeVar

Task = TypeVar("Task")
Result = TypeVar("Result")
Backend = Literal["serial", "process", "ray"]


def default_workers() -> int:
    """Worker processes to use: the cores this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def evaluate(
    fn: Callable[[Task], Result],
    tasks: Sequence[Task],
    backend: Backend = "process",
    workers: int | None = None,
) -> list[Result]:
    """``[fn(t) for t in tasks]``, computed on the chosen backend, in task order."""
    if not tasks:
        return []
    workers = workers or default_workers()
    if backend == "serial" or (backend == "process" and (workers == 1 or len(tasks) == 1)):
        return [fn(task) for task in tasks]
    if backend == "process":
        with ProcessPoolExecutor(max_workers=min(workers, len(tasks))) as pool:
            return list(pool.map(fn, tasks, chunksize=1))
    if backend == "ray":
        try:
            import ray
        except ImportError as error:
            raise RuntimeError(
                "backend 'ray' needs the ray extra: pip install 'lfbullet[ray]'"
            ) from error
        if not ray.is_initialized():
            ray.init(ignore_reinit_error=True, log_to_driver=False)
        remote = ray.remote(fn)
        return ray.get([remote.remote(task) for task in tasks])
    raise ValueError(f"unknown backend {backend!r}; choose serial, process or ray")
