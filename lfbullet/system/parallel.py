"""One evaluation interface for many independent simulations.

Studies, seed sweeps and parameter tuning call :func:`evaluate` with a picklable function and a
list of tasks; results come back in task order whatever the backend, so a study's output does
not depend on scheduling. Backends: ``serial`` (debugging, tests), ``process`` (the default:
a local process pool, at most one worker per available core) and ``ray`` (a local Ray instance,
or the cluster ``RAY_ADDRESS`` names; ``pip install 'lfbullet[ray]'``).

Tasks must be self-contained data (worlds as :class:`~lfbullet.world.spec.WorldSpec` values,
not paths): a worker on another machine has neither the caller's working directory nor its
files. A task that raises does not stop the others: with ``errors="return"`` its slot in the
result list holds a :class:`TaskFailure` (the task's description, the exception and its
traceback); with ``errors="raise"`` (the default) every task still runs and then one
:class:`EvaluationError` lists the failures. ``progress="label"`` draws
``label: 12/40 runs, 0:35 elapsed, ETA 1:10`` on stderr when it is a terminal.

Scripts add the same ``--backend`` / ``--workers`` options with :func:`add_parallel_arguments`.
"""

from __future__ import annotations

import argparse
import os
import reprlib
import signal
import traceback
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass
from typing import Any, Literal, TypeVar

from lfbullet.system.interrupts import take_caught
from lfbullet.system.progress import RunCounter
from lfbullet.system.ray_cluster import (
    ANSI_ESCAPES,
    RAY_ADDRESS_VARIABLE,
    _check_cluster,
    join_ray_cluster,
    ray_address,
    start_local_ray,
)

Task = TypeVar("Task")
Result = TypeVar("Result")
Backend = Literal["serial", "process", "ray"]
BACKENDS: tuple[Backend, ...] = ("serial", "process", "ray")
ErrorPolicy = Literal["raise", "return"]

_SHORT = reprlib.Repr()
_SHORT.maxstring, _SHORT.maxother, _SHORT.maxlist, _SHORT.maxtuple = 60, 60, 8, 8


@dataclass(frozen=True)
class TaskFailure:
    """A task that raised: which one, its parameters, the exception and where it was raised."""

    index: int
    task: str
    """A short description of the task's parameters (``describe(task)`` or a shortened repr)."""
    error: str
    """``ExceptionType: message``."""
    traceback: str

    def __str__(self) -> str:
        return f"task {self.index} ({self.task}) failed: {self.error}"


class EvaluationError(RuntimeError):
    """Some tasks of an evaluation raised (``errors="raise"``); all of them ran to the end."""

    def __init__(self, failures: Sequence[TaskFailure], total: int) -> None:
        self.failures = tuple(failures)
        more = f" (and {len(failures) - 1} more)" if len(failures) > 1 else ""
        super().__init__(f"{len(failures)} of {total} tasks failed; {failures[0]}{more}")


@dataclass(frozen=True)
class _Raised:
    """What a worker sends back instead of a result when the task raised."""

    error: str
    traceback: str


@dataclass(frozen=True)
class _Outcome:
    """One task's result, or its failure."""

    value: Any
    failure: _Raised | None


def _guarded(fn: Callable[[Any], Any], task: Any) -> _Outcome:
    """Run ``fn(task)`` in a worker; an exception becomes a value, so the pool lives on."""
    try:
        return _Outcome(fn(task), None)
    except Exception as exc:  # any task error is reported, none is fatal
        return _Outcome(None, _Raised(f"{type(exc).__name__}: {exc}", traceback.format_exc()))


def _ignore_sigint() -> None:
    """Pool workers leave Ctrl-C to the caller (a tuner finishes its iteration, then stops);
    a SIGTERM sent to the whole group ends a worker outright (not the caller's handler, which a
    forked worker inherits and which would only end its current run early)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def available_cores() -> int:
    """The cores this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def default_workers() -> int:
    """Worker processes to use by default: one per available core."""
    return available_cores()


def resolve_workers(requested: int | None, cores: int | None = None) -> int:
    """The worker count to use: ``requested`` capped by the available ``cores`` (more processes
    than cores only add switching and memory), all cores when ``requested`` is None."""
    cores = available_cores() if cores is None else cores
    if requested is None:
        return cores
    if requested < 1:
        raise ValueError(f"workers must be at least 1, got {requested}")
    return min(requested, cores)


def evaluate(
    fn: Callable[[Task], Result],
    tasks: Sequence[Task],
    backend: Backend = "process",
    workers: int | None = None,
    *,
    progress: str | Callable[[int, int], None] | None = None,
    errors: ErrorPolicy = "raise",
    describe: Callable[[Task], str] | None = None,
) -> list[Any]:
    """``[fn(t) for t in tasks]`` on the chosen backend, in task order.

    ``workers`` is capped by the available cores (process) or the Ray cluster's CPUs (ray).
    ``errors="return"`` puts a :class:`TaskFailure` in the slot of each task that raised;
    ``"raise"`` raises :class:`EvaluationError` after all tasks ran. ``describe(task)`` names a
    task's parameters in failures (default: a shortened repr). ``progress`` labels the
    progress line (none when None or when stderr is not a terminal); a callable instead gets
    ``(runs done, total)`` after each run.
    """
    if backend not in BACKENDS:
        raise ValueError(f"unknown backend {backend!r}; choose serial, process or ray")
    if errors not in ("raise", "return"):
        raise ValueError(f"errors must be 'raise' or 'return', got {errors!r}")
    if not tasks:
        return []
    counter = RunCounter(progress, len(tasks))
    try:
        if backend == "ray":
            outcomes = _run_ray(fn, tasks, workers, counter)
        else:
            n = resolve_workers(workers)
            if backend == "serial" or n == 1 or len(tasks) == 1:
                outcomes = _run_serial(fn, tasks, counter)
            else:
                outcomes = _run_pool(fn, tasks, min(n, len(tasks)), counter)
    finally:
        counter.close()
    name = describe if describe is not None else _SHORT.repr
    results: list[Any] = []
    failures: list[TaskFailure] = []
    for i, outcome in enumerate(outcomes):
        if outcome.failure is None:
            results.append(outcome.value)
            continue
        failure = TaskFailure(i, name(tasks[i]), outcome.failure.error, outcome.failure.traceback)
        failures.append(failure)
        results.append(failure)
    if failures and errors == "raise":
        raise EvaluationError(failures, len(tasks))
    return results


def _run_serial(fn: Callable, tasks: Sequence, counter: RunCounter) -> list[_Outcome]:
    """In this process, one after another; a run that ended early on Ctrl-C / SIGTERM (it keeps
    its results, :mod:`lfbullet.system.interrupts`) stops the rest with KeyboardInterrupt."""
    outcomes = []
    take_caught()  # one caught before this evaluation (an earlier run in a notebook) is old
    for task in tasks:
        outcomes.append(_guarded(fn, task))
        counter.advance()
        if take_caught():
            raise KeyboardInterrupt
    return outcomes


def _run_pool(fn: Callable, tasks: Sequence, n: int, counter: RunCounter) -> list[_Outcome]:
    """A local process pool; a worker that dies (segfault, OOM kill) fails its tasks."""
    outcomes: list[_Outcome | None] = [None] * len(tasks)
    pool = ProcessPoolExecutor(max_workers=n, initializer=_ignore_sigint)
    try:
        index: dict[Future, int] = {pool.submit(_guarded, fn, t): i for i, t in enumerate(tasks)}
        pending = set(index)
        while pending:
            finished, pending = wait(pending, return_when=FIRST_COMPLETED)
            for future in finished:
                error = future.exception()
                if error is None:
                    outcomes[index[future]] = future.result()
                else:  # the worker itself failed (died, or the task could not be pickled)
                    detail = f"{type(error).__name__}: {error}"
                    outcomes[index[future]] = _Outcome(None, _Raised(detail, ""))
                counter.advance()
    except BaseException:
        workers = list((getattr(pool, "_processes", None) or {}).values())  # gone after shutdown
        pool.shutdown(wait=False, cancel_futures=True)
        _stop_workers(workers)
        raise
    pool.shutdown(wait=True)
    return outcomes  # type: ignore[return-value]


def _stop_workers(workers: list[Any]) -> None:
    """Terminate a pool's worker processes (the pool's own list: no public API before Python
    3.14): on Ctrl-C / SIGTERM the caller stops now, and a worker's run in progress (minutes,
    for a trapped robot) and the tasks queued to it would otherwise go on after the script has
    exited. Workers write nothing; results come back to the caller, which keeps its own."""
    for process in workers:
        if process.is_alive():
            process.terminate()


def _run_ray(
    fn: Callable, tasks: Sequence, workers: int | None, counter: RunCounter
) -> list[_Outcome]:
    """Ray tasks, at most ``workers`` in flight (default: the cluster's CPUs)."""
    try:
        import ray
    except ImportError as error:
        raise RuntimeError(
            "backend 'ray' needs the ray extra: pip install 'lfbullet[ray]'"
        ) from error
    if not ray.is_initialized():
        address = ray_address()
        if address:  # join the cluster --ray-address or RAY_ADDRESS names
            join_ray_cluster(address)
        else:
            start_local_ray(available_cores() if workers is None else resolve_workers(workers))
    cpus = max(1, int(ray.cluster_resources().get("CPU", 1)))
    limit = resolve_workers(workers, cores=cpus)
    remote = ray.remote(_guarded)
    fn_ref = ray.put(fn)
    _check_cluster(fn_ref)
    outcomes: list[_Outcome | None] = [None] * len(tasks)
    index: dict[Any, int] = {}
    queue = iter(enumerate(tasks))
    try:
        for i, task in queue:
            index[remote.remote(fn_ref, task)] = i
            if len(index) >= limit:
                break
        while index:
            (ref,), _ = ray.wait(list(index), num_returns=1)
            i = index.pop(ref)
            try:
                outcomes[i] = ray.get(ref)
            except Exception as exc:  # a crashed Ray worker fails its task only
                outcomes[i] = _Outcome(None, _ray_failure(exc))
            counter.advance()
            for j, task in queue:
                index[remote.remote(fn_ref, task)] = j
                break
    except BaseException:
        for ref in index:
            ray.cancel(ref)
        raise
    return outcomes  # type: ignore[return-value]


def _ray_failure(exc: Exception) -> _Raised:
    """A Ray-level error (worker died, argument not importable) as one line + the full text."""
    text = ANSI_ESCAPES.sub("", str(exc))
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    return _Raised(f"{type(exc).__name__}: {lines[-1] if lines else ''}", text)


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


class _RayAddress(argparse.Action):
    """``--ray-address ADDRESS``: sets RAY_ADDRESS for this process (and what it starts), so every
    evaluate() of the script joins that cluster."""

    def __call__(self, parser, namespace, values, option_string=None) -> None:  # type: ignore[no-untyped-def]
        address = str(values).strip()
        if not address or not address.isprintable():
            parser.error(f"{option_string}: expected a Ray address such as ray://HOST:10001")
        os.environ[RAY_ADDRESS_VARIABLE] = address
        setattr(namespace, self.dest, address)


def add_parallel_arguments(parser: argparse.ArgumentParser, workers: int | None = None) -> None:
    """``--backend process|ray|serial`` and ``--workers N`` (capped by the cores), the same in
    every script; read them back with ``evaluate(..., backend=args.backend,
    workers=args.workers)``."""
    parser.add_argument(
        "--backend",
        choices=BACKENDS,
        default="process",
        help="process: local process pool (default); ray: a private local Ray instance, or the "
        "cluster --ray-address or RAY_ADDRESS names; serial: one process (debugging)",
    )
    parser.add_argument(
        "--ray-address",
        action=_RayAddress,
        metavar="ADDRESS",
        help="with --backend ray: join this Ray cluster (ray://HOST:10001, HOST:6379 or auto; "
        "the same as RAY_ADDRESS=ADDRESS; docs/parallel.md)",
    )
    default = "all available cores" if workers is None else f"{workers}"
    parser.add_argument(
        "--workers",
        type=_positive_int,
        default=workers,
        help=f"parallel simulations (default: {default}; capped by the cores available, "
        f"{available_cores()} here)",
    )
