"""Shared look of every picture: robot palette, marker colours, legible text (RGB, 0..255).

Images are RGB uint8 arrays throughout lfbullet/render; only video.py converts to OpenCV's BGR
when writing files.
"""

from __future__ import annotations

import cv2
import numpy as np

Color = tuple[int, int, int]

# Tableau-10 without its red (kept for collisions) and grey (kept for obstacles).
ROBOT_COLORS: tuple[Color, ...] = (
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (188, 189, 34),
    (23, 190, 207),
)
GOAL: Color = (230, 171, 2)
COLLISION: Color = (214, 39, 40)
FAULT: Color = (148, 0, 211)
OBSTACLE: Color = (150, 150, 158)
MOVING: Color = (45, 45, 52)  # near black: every hue is taken by a robot
WALL: Color = (90, 90, 97)
FLOOR: Color = (245, 245, 240)
INK: Color = (30, 30, 30)
WHITE: Color = (255, 255, 255)
FONT = cv2.FONT_HERSHEY_SIMPLEX


def robot_color(i: int) -> Color:
    """Robot i's colour, the same in videos, top-down pictures and plots."""
    return ROBOT_COLORS[i % len(ROBOT_COLORS)]


def lighter(color: Color, amount: float = 0.5) -> Color:
    """``color`` blended towards white by ``amount`` in [0, 1]."""
    r, g, b = (int(round(c + (255 - c) * amount)) for c in color)
    return r, g, b


def text(
    image: np.ndarray,
    label: str,
    org: tuple[int, int],
    scale: float = 0.45,
    color: Color = INK,
    thickness: int = 1,
    halo: Color | None = WHITE,
) -> None:
    """Antialiased text with its baseline-left corner at ``org``; a halo keeps it legible.

    OpenCV's Hershey fonts are ASCII only; other characters are shown as '?'.
    """
    label = label.encode("ascii", "replace").decode("ascii")
    if halo is not None:
        cv2.putText(image, label, org, FONT, scale, halo, thickness + 2, cv2.LINE_AA)
    cv2.putText(image, label, org, FONT, scale, color, thickness, cv2.LINE_AA)


def outlined_text(
    image: np.ndarray, label: str, org: tuple[int, int], scale: float, color: Color
) -> None:
    """A label that reads on any background: a dark outline under a light fill of ``color``."""
    text(image, label, org, scale, lighter(color, 0.35), 1, halo=INK)


def text_size(label: str, scale: float = 0.45, thickness: int = 1) -> tuple[int, int]:
    """(width, height) in pixels of ``label`` drawn by :func:`text`."""
    (w, h), _ = cv2.getTextSize(label, FONT, scale, thickness)
    return w, h


def polyline(image: np.ndarray, px: np.ndarray, ok: np.ndarray, color: Color, width: int) -> None:
    """Draw pixel points (P, 2) as antialiased open polylines, broken wherever ``ok`` is False."""
    parts = np.split(px, np.flatnonzero(~ok))
    runs = parts[:1] + [p[1:] for p in parts[1:]]  # each later part starts at a break point
    lines = [np.round(r).astype(np.int32) for r in runs if len(r) > 1]
    if lines:
        cv2.polylines(image, lines, False, color, width, cv2.LINE_AA)
