"""Tiny picklable task functions for the evaluation tests (importable by Ray workers, which do
not see pytest's test-module paths)."""

from __future__ import annotations

import os


def square(x: int) -> int:
    return x * x


def square_but_not_three(x: int) -> int:
    if x == 3:
        raise ValueError(f"three is not allowed (got {x})")
    return x * x


def die_on_two(x: int) -> int:
    if x == 2:
        os._exit(3)  # a worker that dies, as a segfaulting simulation would
    return x


def note_pid_and_sleep(folder: str) -> None:
    """Write this worker's pid into ``folder``, then sit for a minute (a long simulation)."""
    import time
    from pathlib import Path

    (Path(folder) / str(os.getpid())).touch()
    time.sleep(60)
