"""An exclusive lock on a run directory, so two runs never write into the same one.

The lock is ``flock`` on ``RUN_DIR/.lock`` (which holds the owner's pid): the kernel drops it
when the process ends, however it ends, so a crashed run never leaves a stale lock. The file
itself stays (removing it would let a third run lock a new file while a second still holds the
old one).

A directory also knows what wrote it: ``RunDirLock(directory, kind)`` records ``kind`` (``run``
for a world's run, ``tuning`` for scripts/tune.py) in ``RUN_DIR/.written-by`` and refuses a
directory another kind wrote (both write a ``world.yaml``: a run into a tuning folder would
replace the copy its --resume reads). A folder written before the record existed is known by
its files.
"""

from __future__ import annotations

import fcntl
import os
from pathlib import Path
from types import TracebackType

LOCK_NAME = ".lock"
KIND_NAME = ".written-by"
# What each kind writes that no other does: how a folder without a .written-by is recognised.
KIND_FILES = {
    "run": ("results.json", "trajectory.csv"),
    "tuning": ("checkpoint.json", "tuning.yaml", "tuned.yaml"),
}
WRITERS = {"run": "a world's run (lfbullet / scripts/run_world.py)", "tuning": "scripts/tune.py"}


class RunDirBusy(Exception):
    """Another process holds the run directory's lock; ``str()`` is one line."""


class RunDirLock:
    """Context manager holding the lock of ``directory`` (created if missing) while it is open;
    with ``kind``, also refusing (RunDirBusy) a directory another kind of run wrote."""

    def __init__(self, directory: Path, kind: str | None = None) -> None:
        if kind is not None and kind not in KIND_FILES:
            raise ValueError(f"unknown run kind {kind!r}; known: {sorted(KIND_FILES)}")
        self.directory = Path(directory)
        self.kind = kind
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
        if self.kind is not None:
            try:
                self._claim(self.kind)
            except BaseException:
                self.__exit__(None, None, None)
                raise
        return self

    def _claim(self, kind: str) -> None:
        """Refuse a directory another kind wrote; record ``kind`` in a new one."""
        owner = written_by(self.directory)
        if owner is not None and owner != kind:
            raise RunDirBusy(
                f"{self.directory} holds the output of {WRITERS.get(owner, owner)}; "
                f"{WRITERS[kind]} would overwrite its files (world.yaml): choose another --out"
            )
        if owner is None:
            marker = self.directory / KIND_NAME
            with open(marker, "w", encoding="ascii") as f:
                f.write(f"{kind}\n")

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        if self._fd is not None:
            os.close(self._fd)  # closing drops the flock
            self._fd = None


def written_by(directory: Path) -> str | None:
    """The kind of run that wrote ``directory`` (its .written-by record, else its files), or
    None for an empty or foreign directory."""
    directory = Path(directory)
    try:
        recorded = (directory / KIND_NAME).read_text(encoding="ascii", errors="replace").strip()
    except OSError:
        recorded = ""
    if recorded:
        return recorded
    for kind, files in KIND_FILES.items():
        if any((directory / name).exists() for name in files):
            return kind
    return None
