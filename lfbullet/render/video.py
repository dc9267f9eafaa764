"""Streaming frames to a video file, and saving PNG images.

The container and codec follow the file's extension (:func:`codec_for`):

- ``.webm``: VP9, written by the FFmpeg inside opencv-python-headless; plays in every browser
  and in current slide software — the format to use for a paper's web page or a talk;
- ``.mp4``: H.264 (yuv420p) when the ``video`` extra (imageio-ffmpeg) is installed, which plays
  everywhere; otherwise MPEG-4 Part 2 (``mp4v``), which desktop players open but browsers do not.

:class:`VideoRecorder` writes each frame as it comes (nothing is buffered) into a hidden
temporary file beside the target and renames it into place when the context exits, however it
exits: after an exception or Ctrl-C the frames written so far form a playable video.
:class:`NullRecorder` has the same interface and does nothing, so callers need no
``if record:`` branches; :func:`open_recorder` picks one.
"""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path
from types import TracebackType
from typing import Protocol

import cv2
import numpy as np

from lfbullet.system.quiet import quiet_output

VIDEO_SUFFIXES = (".webm", ".mp4")


def has_h264() -> bool:
    """Whether the optional H.264 encoder (``pip install 'lfbullet[video]'``) is installed."""
    return importlib.util.find_spec("imageio_ffmpeg") is not None


def codec_for(path: str | os.PathLike[str]) -> str:
    """The codec a video at ``path`` is written with: ``vp9``, ``h264`` or ``mpeg4``.

    ValueError for an extension other than .webm or .mp4, so a typo fails before a run.
    """
    suffix = Path(path).suffix.lower()
    if suffix == ".webm":
        return "vp9"
    if suffix == ".mp4":
        return "h264" if has_h264() else "mpeg4"
    raise ValueError(f"video file must end in .webm (VP9) or .mp4, got '{Path(path).name}'")


class _Encoder(Protocol):
    def write(self, rgb: np.ndarray) -> None: ...

    def close(self) -> None: ...


class _OpenCvEncoder:
    """VP9 in WebM or MPEG-4 Part 2 in MP4 through cv2.VideoWriter (BGR frames)."""

    FOURCC = {"vp9": "VP90", "mpeg4": "mp4v"}

    def __init__(self, path: Path, codec: str, fps: float, size: tuple[int, int]) -> None:
        # FFmpeg's WebM muxer takes no codec tags and says so on stderr for every writer.
        with quiet_output(2):
            self._writer = cv2.VideoWriter(
                str(path), cv2.VideoWriter.fourcc(*self.FOURCC[codec]), fps, size
            )
        if not self._writer.isOpened():
            raise OSError(f"cannot open a {codec} video writer for {path}")

    def write(self, rgb: np.ndarray) -> None:
        self._writer.write(cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))

    def close(self) -> None:
        self._writer.release()


class _H264Encoder:
    """H.264 in MP4 through imageio-ffmpeg's bundled ffmpeg binary (RGB frames on a pipe)."""

    def __init__(self, path: Path, fps: float, size: tuple[int, int]) -> None:
        import imageio_ffmpeg

        self._gen = imageio_ffmpeg.write_frames(
            str(path),
            size,
            fps=fps,
            codec="libx264",
            pix_fmt_in="rgb24",
            pix_fmt_out="yuv420p",
            macro_block_size=2,
            ffmpeg_log_level="error",
            output_params=["-preset", "veryfast", "-crf", "23", "-movflags", "+faststart"],
        )
        self._gen.send(None)

    def write(self, rgb: np.ndarray) -> None:
        self._gen.send(np.ascontiguousarray(rgb))

    def close(self) -> None:
        self._gen.close()


class VideoRecorder:
    """Context manager streaming RGB uint8 frames of one size to a .webm or .mp4 file.

    Width and height must be even (the codecs encode 2x2 chroma blocks). A frame of another
    size raises ValueError rather than being dropped silently, as cv2.VideoWriter would.
    """

    active = True

    def __init__(self, path: str | os.PathLike[str], fps: float, size: tuple[int, int]) -> None:
        width, height = size
        if width <= 0 or height <= 0 or width % 2 or height % 2:
            raise ValueError(f"video size must be positive and even, got {width}x{height}")
        if not fps > 0:
            raise ValueError(f"video fps must be positive, got {fps}")
        self.path = Path(path)
        self.codec = codec_for(self.path)
        self.fps = float(fps)
        self.size = (width, height)
        self.frames = 0
        # Beside the target, unique to this process: two writers never share a temp file.
        self._tmp = self.path.with_name(f".{self.path.stem}.{os.getpid()}.part{self.path.suffix}")
        self._writer: _Encoder | None = None

    def __enter__(self) -> VideoRecorder:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        if self.codec == "h264":
            self._writer = _H264Encoder(self._tmp, self.fps, self.size)
        else:
            self._writer = _OpenCvEncoder(self._tmp, self.codec, self.fps, self.size)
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
        self._writer.write(frame)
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
        self._writer.close()
        self._writer = None
        os.replace(self._tmp, self.path)


class NullRecorder:
    """A recorder that records nothing: the stand-in when no video is asked for."""

    active = False
    frames = 0
    codec = "none"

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
    tmp = target.with_name(f".{target.name}.{os.getpid()}.tmp")  # unique to this writer
    tmp.write_bytes(data.tobytes())
    os.replace(tmp, target)
    return target
