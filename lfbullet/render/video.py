"""Streaming frames to an .mp4 with OpenCV, and saving PNG images (issue 3, item 2).

:class:`VideoRecorder` writes each frame as it comes (nothing is buffered) into a hidden
temporary file beside the target and renames it into place when the context exits, however it
exits: after an exception or Ctrl-C the frames written so far form a playable video.
:class:`NullRecorder` has the same interface and does nothing, so callers need no
``if record:`` branches; :func:`open_recorder` picks one.
"""

from __future__ import annotations

import os
from pathlib import Path
from types import TracebackType

import cv2
import numpy as np

FOURCC = "mp4v"  # MPEG-4 part 2: the encoder opencv-python-headless ships with


class VideoRecorder:
    """Context manager streaming RGB uint8 frames of one size to an .mp4 file.

    Width and height must be even (MPEG-4 encodes 2x2 chroma blocks). A frame of another size
    raises ValueError rather than being dropped silently, as cv2.VideoWriter would.
    """

    active = True

    def __init__(self, path: str | os.PathLike[str], fps: float, size: tuple[int, int]) -> None:
        width, height = size
        if width <= 0 or height <= 0 or width % 2 or height % 2:
            raise ValueError(f"video size must be positive and even, got {width}x{height}")
        if not fps > 0:
            raise ValueError(f"video fps must be positive, got {fps}")
        self.path = Path(path)
        self.fps = float(fps)
        self.size = (width, height)
        self.frames = 0
        self._tmp = self.path.with_name(f".{self.path.stem}.part{self.path.suffix or '.mp4'}")
        self._writer: cv2.VideoWriter | None = None

    def __enter__(self) -> VideoRecorder:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        writer = cv2.VideoWriter(
            str(self._tmp), cv2.VideoWriter_fourcc(*FOURCC), self.fps, self.size
        )
        if not writer.isOpened():
            raise OSError(f"cannot open a video writer for {self.path}")
        self._writer = writer
        return self

    def write(self, frame: np.ndarray) -> None:
        """Append one (H, W, 3) RGB uint8 frame."""
        if self._writer is None:
            raise RuntimeError("VideoRecorder.write outside its with-block")
        width, height = self.size
        if frame.shape != (height, width, 3) or frame.dtype != np.uint8:
            raise ValueError(
                f"frame must be ({height}, {width}, 3) uint8, got {frame.shape} {frame.dtype}"
            )
        self._writer.write(cv2.cvtColor(frame, cv2.COLOR_RGB2BGR))
        self.frames += 1

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        """Finish the file whatever happened; an empty video gets one black frame to be valid."""
        if self._writer is None:
            return
        if self.frames == 0:
            width, height = self.size
            self._writer.write(np.zeros((height, width, 3), np.uint8))
        self._writer.release()
        self._writer = None
        os.replace(self._tmp, self.path)


class NullRecorder:
    """A recorder that records nothing: the stand-in when no video is asked for."""

    active = False
    frames = 0

    def __enter__(self) -> NullRecorder:
        return self

    def write(self, frame: np.ndarray) -> None:
        """Discard the frame."""

    def __exit__(self, *exc: object) -> None:
        return None


def open_recorder(
    path: str | os.PathLike[str] | None, fps: float, size: tuple[int, int]
) -> VideoRecorder | NullRecorder:
    """A :class:`VideoRecorder` for ``path``, or a :class:`NullRecorder` when ``path`` is None."""
    return NullRecorder() if path is None else VideoRecorder(path, fps, size)


def save_png(path: str | os.PathLike[str], image: np.ndarray) -> Path:
    """Write an RGB uint8 image as PNG atomically (temp file + rename); returns the path."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    ok, data = cv2.imencode(".png", cv2.cvtColor(image, cv2.COLOR_RGB2BGR))
    if not ok:
        raise OSError(f"cannot encode {target} as PNG")
    tmp = target.with_name(f".{target.name}.tmp")
    tmp.write_bytes(data.tobytes())
    os.replace(tmp, target)
    return target
