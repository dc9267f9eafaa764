"""Shared look of every picture: robot palette, marker colours, legible text (RGB, 0..255).

Images are RGB uint8 arrays throughout lfbullet/render; only video.py converts to OpenCV's BGR
when writing files.
"""

from __future__ import annotations

import contextlib
import unicodedata
from collections.abc import Iterator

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


MAX_LABEL_CHARS = 2000  # far more than any picture shows; a megabyte description is cut here

# Characters OpenCV's Hershey fonts lack whose ASCII spelling reads the same (NFKD then does
# the accents: é -> e, ﬁ -> fi, ² -> 2). Greek letters are spelled out, as in a formula.
_ASCII_SPELLING = str.maketrans(
    {
        "ß": "ss", "æ": "ae", "Æ": "AE", "ø": "o", "Ø": "O", "œ": "oe", "Œ": "OE", "đ": "d",
        "Đ": "D", "ł": "l", "Ł": "L", "þ": "th", "Þ": "Th", "ð": "d", "Ð": "D", "ı": "i",
        "–": "-", "—": "-", "‒": "-", "−": "-", "‐": "-", "‑": "-", "‘": "'", "’": "'",
        "‚": ",", "“": '"', "”": '"', "„": '"', "«": '"', "»": '"', "‹": "<", "›": ">",
        "…": "...", "•": "*", "·": ".", "×": "x", "÷": "/", "±": "+/-", "≤": "<=", "≥": ">=",
        "≠": "!=", "≈": "~", "→": "->", "←": "<-", "↔": "<->", "⇒": "=>", "°": " deg",
        "µ": "u", "€": "EUR", "£": "GBP", "¥": "JPY", "©": "(c)", "®": "(R)", "™": "TM",
        "α": "alpha", "β": "beta", "γ": "gamma", "δ": "delta", "Δ": "Delta", "ε": "eps",
        "θ": "theta", "λ": "lambda", "μ": "mu", "π": "pi", "σ": "sigma", "Σ": "Sigma",
        "τ": "tau", "φ": "phi", "ψ": "psi", "ω": "omega", "Ω": "Omega",
    }
)  # fmt: skip


def drawable(label: object) -> str:
    """``label`` as OpenCV can draw it: printable ASCII only, and never more than
    :data:`MAX_LABEL_CHARS`.

    OpenCV's Hershey fonts know ASCII only, and cv2.getTextSize crashes the process (SIGSEGV)
    on a string Python cannot encode to UTF-8 — a lone UTF-16 surrogate such as the ``"\\ud800"``
    a YAML escape gives. So every label goes through here: accented and other letters with an
    ASCII spelling are drawn readable (``Größe`` -> ``Grosse``, ``é`` -> ``e``, ``ω`` ->
    ``omega``, ``–`` -> ``-``), line breaks, tabs and control characters as spaces, and
    whatever is left (``日本``, a surrogate) as ``?``. results.json keeps the original text.
    """
    value = str(label)
    if len(value) > MAX_LABEL_CHARS:
        value = value[: MAX_LABEL_CHARS - 3] + "..."
    if value.isascii() and value.isprintable():
        return value
    out = []
    for ch in value.translate(_ASCII_SPELLING):
        if ch.isascii():
            out.append(ch if ch.isprintable() else " ")
            continue
        if 0xD800 <= ord(ch) <= 0xDFFF:  # a lone surrogate: no character at all
            out.append("?")
            continue
        if unicodedata.category(ch) in ("Zs", "Zl", "Zp", "Cc"):
            out.append(" ")
            continue
        base = unicodedata.normalize("NFKD", ch).encode("ascii", "ignore").decode("ascii")
        out.append(base if base and base.isprintable() else "?")
    return "".join(out)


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

    OpenCV's Hershey fonts are ASCII only: the label is drawn in its :func:`drawable` form. Text
    that would run off the image is reported to :func:`clipped_text` recorders (figures must
    fit).
    """
    label = drawable(label)
    if _CLIP_RECORDERS:
        (w, h), base = cv2.getTextSize(label, FONT, scale, thickness + (2 if halo else 0))
        x, y = org
        if x < 0 or y - h < 0 or x + w > image.shape[1] or y + base > image.shape[0]:
            _CLIP_RECORDERS[-1].append(label)
    if halo is not None:
        cv2.putText(image, label, org, FONT, scale, halo, thickness + 2, cv2.LINE_AA)
    cv2.putText(image, label, org, FONT, scale, color, thickness, cv2.LINE_AA)


def outlined_text(
    image: np.ndarray, label: str, org: tuple[int, int], scale: float, color: Color
) -> None:
    """A label that reads on any background: a dark outline under a light fill of ``color``."""
    text(image, label, org, scale, lighter(color, 0.35), 1, halo=INK)


_CLIP_RECORDERS: list[list[str]] = []


@contextlib.contextmanager
def clipped_text() -> Iterator[list[str]]:
    """Collect, during the block, every label :func:`text` drew partly outside its image."""
    clipped: list[str] = []
    _CLIP_RECORDERS.append(clipped)
    try:
        yield clipped
    finally:
        _CLIP_RECORDERS.pop()


def fit_scale(label: str, max_width: int, scale: float, thickness: int = 1) -> float:
    """The largest scale up to ``scale`` (down to 0.3) at which ``label`` is ``max_width`` wide
    at most, so long titles shrink instead of running off the picture."""
    while scale > 0.3 and text_size(label, scale, thickness)[0] > max_width:
        scale -= 0.05
    return scale


def wrap(label: str, max_width: int, scale: float, thickness: int = 1) -> list[str]:
    """``label`` broken at spaces into lines at most ``max_width`` pixels wide (where it can)."""
    lines: list[str] = []
    for word in label.split():
        if lines and text_size(f"{lines[-1]} {word}", scale, thickness)[0] <= max_width:
            lines[-1] = f"{lines[-1]} {word}"
        else:
            lines.append(word)
    return lines or [""]


def text_size(label: str, scale: float = 0.45, thickness: int = 1) -> tuple[int, int]:
    """(width, height) in pixels of ``label`` drawn by :func:`text`."""
    (w, h), _ = cv2.getTextSize(drawable(label), FONT, scale, thickness)
    return w, h


def polyline(image: np.ndarray, px: np.ndarray, ok: np.ndarray, color: Color, width: int) -> None:
    """Draw pixel points (P, 2) as antialiased open polylines, broken wherever ``ok`` is False."""
    parts = np.split(px, np.flatnonzero(~ok))
    runs = parts[:1] + [p[1:] for p in parts[1:]]  # each later part starts at a break point
    lines = [np.round(r).astype(np.int32) for r in runs if len(r) > 1]
    if lines:
        cv2.polylines(image, lines, False, color, width, cv2.LINE_AA)


def dashed_polyline(
    image: np.ndarray, px: np.ndarray, ok: np.ndarray, color: Color, width: int, dash_px: int = 10
) -> None:
    """Like :func:`polyline`, drawn as dashes ``dash_px`` long with gaps as long, so a reference
    curve drawn over another one leaves it visible."""
    good = ok[:-1] & ok[1:]
    a, b = px[:-1][good], px[1:][good]
    seg = np.hypot(*(b - a).T)
    start = np.concatenate([[0.0], np.cumsum(seg)[:-1]])
    for p0, p1, s0, length in zip(a, b, start, seg, strict=True):
        if length <= 0:
            continue
        # Cut the segment where the dash pattern (period 2 * dash_px) switches on and off.
        cuts = np.arange((s0 // dash_px + 1) * dash_px, s0 + length, dash_px)
        marks = np.concatenate([[s0], cuts, [s0 + length]])
        for m0, m1 in zip(marks[:-1], marks[1:], strict=True):
            if int((0.5 * (m0 + m1)) // dash_px) % 2 == 0:
                q0 = p0 + (p1 - p0) * (m0 - s0) / length
                q1 = p0 + (p1 - p0) * (m1 - s0) / length
                cv2.line(
                    image,
                    tuple(np.round(q0).astype(int)),
                    tuple(np.round(q1).astype(int)),
                    color,
                    width,
                    cv2.LINE_AA,
                )
