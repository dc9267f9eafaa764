"""A window showing frames as they come: the RL envs' ``render_mode="human"``.

A window needs a screen and an OpenCV built with a GUI backend. :func:`can_show` says whether
this machine has both; where it has not (a headless server, ``opencv-python-headless``),
:class:`FrameWindow` shows nothing, so an env made with ``render_mode="human"`` still runs.
"""

from __future__ import annotations

import os
import sys

import cv2
import numpy as np


def can_show() -> bool:
    """True when a window can open: a display (``DISPLAY`` / ``WAYLAND_DISPLAY`` on Linux) and
    an OpenCV whose build names a GUI backend."""
    if sys.platform.startswith("linux") and not (
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    ):
        return False
    for line in cv2.getBuildInformation().splitlines():
        if line.strip().startswith("GUI:"):
            return line.split(":", 1)[1].strip().upper() not in ("", "NONE")
    return False


class FrameWindow:
    """One named window; :meth:`show` draws an RGB frame in it (nothing where
    :func:`can_show` is false)."""

    def __init__(self, title: str) -> None:
        self.title = title
        self.enabled = can_show()
        self._open = False

    def show(self, frame: np.ndarray) -> None:
        if not self.enabled:
            return
        cv2.imshow(self.title, cv2.cvtColor(frame, cv2.COLOR_RGB2BGR))
        cv2.waitKey(1)
        self._open = True

    def close(self) -> None:
        if self._open:
            cv2.destroyWindow(self.title)
            self._open = False
