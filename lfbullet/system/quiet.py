"""Silence C libraries that write to the process's stderr (file descriptor 2) directly.

pybullet prints a build banner when imported and FFmpeg (inside OpenCV) a codec-tag notice for
every WebM writer; neither goes through Python's sys.stderr, so a command's error output would
no longer be the one line it meant. Lowest layer: imports nothing of ours.
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Iterator


@contextlib.contextmanager
def quiet_output(*fds: int) -> Iterator[None]:
    """Point file descriptors ``fds`` (default 1 and 2) at the null device during the block."""
    fds = fds or (1, 2)
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(fd) for fd in fds]
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        for fd in fds:
            os.dup2(devnull, fd)
        yield
    finally:
        for fd, copy in zip(fds, saved, strict=True):
            os.dup2(copy, fd)
            os.close(copy)
        os.close(devnull)
