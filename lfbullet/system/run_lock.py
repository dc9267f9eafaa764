"""An exclusive lock on a run directory, so two runs never write into the same one.

The lock is ``flock`` on the run directory itself (Linux locks a directory's file descriptor
like a file's): the kernel drops it when the process ends, however it ends, so a crashed run
never leaves a stale lock, and a finished run leaves no lock file behind (issue 30). A refusal
names the holder's pid, read from ``/proc/locks``. On a file system that cannot lock a
directory the lock falls back to ``RUN_DIR/.lock``, which then stays (removing it would let a
third run lock a new file while a second still holds the old one). A ``.lock`` an older version
left is removed once no process holds it.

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
    """Context manager holding the lock of ``directory`` (which must exist) while it is open;
    with ``kind``, also refusing (RunDirBusy) a directory another kind of run wrote."""

    def __init__(self, directory: Path, kind: str | None = None) -> None:
        if kind is not None and kind not in KIND_FILES:
            raise ValueError(f"unknown run kind {kind!r}; known: {sorted(KIND_FILES)}")
        self.directory = Path(directory)
        self.kind = kind
        self._fd: int | None = None

    def __enter__(self) -> RunDirLock:
        fd = os.open(self.directory, os.O_RDONLY | os.O_DIRECTORY)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            owner = _flock_owner(fd)
            os.close(fd)
            raise self._busy(owner) from None
        except OSError:  # a file system that cannot lock a directory: the lock file
            os.close(fd)
            self._fd = self._lock_file()
        else:
            self._fd = fd
            try:
                self._remove_old_lock_file()
            except BaseException:
                self.__exit__(None, None, None)
                raise
        if self.kind is not None:
            try:
                self._claim(self.kind)
            except BaseException:
                self.__exit__(None, None, None)
                raise
        return self

    def _busy(self, owner: str | None) -> RunDirBusy:
        holder = f" (pid {owner})" if owner else ""
        return RunDirBusy(
            f"{self.directory} is in use by another lfbullet run{holder}; "
            "wait for it to finish or choose another --out"
        )

    def _lock_file(self) -> int:
        """The fallback: flock on ``RUN_DIR/.lock``, which holds the owner's pid."""
        fd = os.open(self.directory / LOCK_NAME, os.O_RDWR | os.O_CREAT, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            owner = os.read(fd, 32).decode("ascii", "replace").strip()
            os.close(fd)
            raise self._busy(owner) from None
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode("ascii"))
        return fd

    def _remove_old_lock_file(self) -> None:
        """Remove a ``.lock`` an older version left; refuse the directory if a process (of
        that version) still holds it."""
        path = self.directory / LOCK_NAME
        try:
            fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW)
        except OSError:
            return
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            owner = os.read(fd, 32).decode("ascii", "replace").strip()
            raise self._busy(owner) from None
        except OSError:
            return
        finally:
            os.close(fd)
        path.unlink(missing_ok=True)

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


def _flock_owner(fd: int) -> str | None:
    """The pid holding a flock on ``fd``'s inode, from /proc/locks (None if unknown)."""
    info = os.fstat(fd)
    inode = f"{os.major(info.st_dev):02x}:{os.minor(info.st_dev):02x}:{info.st_ino}"
    try:
        with open("/proc/locks", encoding="ascii", errors="replace") as handle:
            lines = handle.read().splitlines()
    except OSError:
        return None
    for line in lines:
        fields = line.split()
        if "FLOCK" in fields and inode in fields:
            pid = fields[fields.index(inode) - 1]
            if pid.isdigit():
                return pid
    return None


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
