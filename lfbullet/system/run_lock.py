"""An exclusive lock on a run directory, so two runs never write into the same one.

The lock is ``flock`` on ``RUN_DIR/.lock`` (which holds the owner's pid): the kernel drops it
when the process ends, however it ends, so a crashed run never leaves a stale lock. The file
itself stays (removing it would let a third run lock a new file while a second still holds the
old one).
"""

from __future__ import annotations

import fcntl
import os
from pathlib import Path
from types import TracebackType

LOCK_NAME = ".lock"


class RunDirBusy(Exception):
    """Another process holds the run directory's lock; ``str()`` is one line."""


class RunDirLock:
    """Context manager holding the lock of ``directory`` (created if missing) while it is open."""

    def __init__(self, directory: Path) -> None:
        self.directory = Path(directory)
        self._fd: int | None = None

    def __enter__(self) -> RunDirLock:
        path = self.directory / LOCK_NAME
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            owner = os.read(fd, 32).decode("ascii", "replace").strip() or "unknown"
            os.close(fd)
            raise RunDirBusy(
                f"{self.directory} is in use by another lfbullet run (pid {owner}); "
                "wait for it to finish or choose another --out"
            ) from None
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode("ascii"))
        self._fd = fd
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        if self._fd is not None:
            os.close(self._fd)  # closing drops the flock
            self._fd = None
