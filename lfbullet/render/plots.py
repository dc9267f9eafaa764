"""A small, general line-plot helper drawn with OpenCV: series -> RGB image or PNG.

For studies that need a quick, dependency-free figure (localization error vs time, PSO
convergence, step responses)::

    from lfbullet.render.plots import Series, line_plot, save_plot
    save_plot("error.png", [Series("EKF", t, err_ekf), Series("odometry", t, err_odo)],
              title="Localization error", xlabel="t [s]", ylabel="error [m]")

Each :class:`Series` is drawn as a line, markers, both, or a step (zero-order hold) in its own
colour (the robot palette unless given); ``dashed`` draws a reference curve (a paper's values)
that leaves the curve under it visible. NaNs break a line. Axes get "nice" ticks (1, 2, 5 x
10^k) with a light grid; ``logy=True`` uses decade ticks and drops non-positive values; limits
default to the data's range with a small margin. The legend lists the labelled series in a
column right of the axes, so it never covers a curve; a title too long for the width shrinks.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import cv2
import numpy as np

from lfbullet.render import style
from lfbullet.render.video import save_png

MARGIN = {"left": 78, "right": 20, "top": 44, "bottom": 58}
GRID: style.Color = (228, 228, 228)


@dataclass(frozen=True)
class Series:
    """One curve: y against x (equal lengths), with a legend label and a drawing style."""

    label: str
    x: np.ndarray
    y: np.ndarray
    color: style.Color | None = None
    kind: Literal["line", "dashed", "markers", "line+markers", "step", "bars"] = "line"
    width: int = 2
    # Optional whiskers (a 95 % interval, say) drawn at each x from low to high; they belong to
    # this series and take no legend row of their own.
    low: np.ndarray | None = None
    high: np.ndarray | None = None
    bar_width: float = 0.35  # kind "bars": each bar's width in x units, filled from y = 0


def nice_ticks(lo: float, hi: float, max_ticks: int = 7) -> np.ndarray:
    """Round tick values (1, 2 or 5 x 10^k apart) covering [lo, hi], at most ``max_ticks``."""
    if not hi > lo:
        return np.array([lo])
    raw = (hi - lo) / max(1, max_ticks - 1)
    k = math.floor(math.log10(raw))
    step = next(m * 10.0**k for m in (1, 2, 5, 10) if m * 10.0**k >= raw)
    first = math.ceil(lo / step - 1e-9) * step
    return np.arange(first, hi + step * 1e-9, step)


def _tick_label(v: float, ticks: np.ndarray, log: bool) -> str:
    if log:
        return f"{v:g}"
    step = float(np.diff(ticks).min()) if len(ticks) > 1 else 1.0
    decimals = max(0, -math.floor(math.log10(step) + 1e-9))
    return f"{v:.{decimals}f}" if abs(v) < 1e5 else f"{v:.2g}"


def _limits(
    values: list[np.ndarray], given: tuple[float, float] | None, log: bool
) -> tuple[float, float]:
    if given is not None:
        return given
    data = np.concatenate([v[np.isfinite(v)] for v in values]) if values else np.array([])
    if log:
        data = data[data > 0]
    if data.size == 0:
        return (1.0, 10.0) if log else (0.0, 1.0)
    lo, hi = float(data.min()), float(data.max())
    if log:
        return 10.0 ** math.floor(math.log10(lo)), 10.0 ** math.ceil(math.log10(hi) + 1e-12)
    pad = 0.05 * (hi - lo) if hi > lo else max(abs(lo) * 0.1, 0.5)
    return lo - pad, hi + pad


def _vertical_text(image: np.ndarray, label: str, center: tuple[int, int]) -> None:
    w, h = style.text_size(label, 0.5)
    patch = np.full((h + 10, w + 4, 3), 255, np.uint8)
    style.text(patch, label, (2, h + 3), 0.5, halo=None)
    turned = cv2.rotate(patch, cv2.ROTATE_90_COUNTERCLOCKWISE)
    ph, pw = turned.shape[:2]
    y0, x0 = max(0, center[1] - ph // 2), max(0, center[0] - pw // 2)
    region = image[y0 : y0 + ph, x0 : x0 + pw]
    region[:] = np.minimum(region, turned[: region.shape[0], : region.shape[1]])


def line_plot(
    series: Sequence[Series],
    *,
    title: str = "",
    xlabel: str = "",
    ylabel: str = "",
    size: tuple[int, int] = (800, 500),
    xlim: tuple[float, float] | None = None,
    ylim: tuple[float, float] | None = None,
    logy: bool = False,
    xticks: Sequence[tuple[float, str]] | None = None,
    equal_aspect: bool = False,
    legend: Literal["right", "inside"] = "right",
    note: str = "",
) -> np.ndarray:
    """Draw ``series`` on one pair of axes; returns an RGB uint8 image of ``size`` (W, H).

    ``xticks`` puts named ticks (categories) on the x axis instead of numbers;
    ``equal_aspect`` makes one metre (unit) as long on both axes (a map: circles stay round);
    ``legend="inside"`` draws the legend in the axes' top-right corner (on a white box) rather
    than in a column beside them; ``note`` is a line under the title (a selected value, say)."""
    width, height = size
    img = np.full((height, width, 3), 255, np.uint8)
    beside = _legend_width(series) if legend == "right" else 0
    x0, x1 = MARGIN["left"], width - MARGIN["right"] - beside
    y0, y1 = MARGIN["top"] + (18 if note else 0), height - MARGIN["bottom"]
    xs = [np.asarray(s.x, float) for s in series]
    ys = [np.asarray(s.y, float) for s in series]
    ys_all = ys + [np.asarray(b, float) for s in series for b in (s.low, s.high) if b is not None]
    ys_all += [np.zeros(1) for s in series if s.kind == "bars"]
    xs_all = xs + [
        np.concatenate([x - s.bar_width / 2, x + s.bar_width / 2])
        for s, x in zip(series, xs, strict=True)
        if s.kind == "bars"
    ]
    xlo, xhi = _limits(xs_all, xlim, False)
    ylo, yhi = _limits(ys_all, ylim, logy)
    if equal_aspect and not logy:
        (xlo, xhi), (ylo, yhi) = _equal_limits((xlo, xhi), (ylo, yhi), x1 - x0, y1 - y0)
    fy = np.log10 if logy else (lambda v: v)  # noqa: E731

    def to_px(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        with np.errstate(divide="ignore", invalid="ignore"):
            u = x0 + (x - xlo) / (xhi - xlo) * (x1 - x0)
            v = y1 - (fy(y) - fy(ylo)) / (fy(yhi) - fy(ylo)) * (y1 - y0)
        return np.column_stack([u, v])

    named = list(xticks) if xticks is not None else []
    xtick_at = np.array([v for v, _ in named]) if named else nice_ticks(xlo, xhi)
    if logy:
        yticks = 10.0 ** np.arange(round(math.log10(ylo)), round(math.log10(yhi)) + 1)
    else:
        yticks = nice_ticks(ylo, yhi)
    for xt in xtick_at:
        ((u, _),) = to_px(np.array([xt]), np.array([ylo]))
        cv2.line(img, (int(u), y0), (int(u), y1), GRID, 1)
        label = dict(named).get(float(xt), "") if named else _tick_label(xt, xtick_at, False)
        tw, th = style.text_size(label)
        style.text(img, label, (int(u) - tw // 2, y1 + th + 8), halo=None)
    for yt in yticks:
        ((_, v),) = to_px(np.array([xlo]), np.array([yt]))
        cv2.line(img, (x0, int(v)), (x1, int(v)), GRID, 1)
        label = _tick_label(yt, yticks, logy)
        tw, th = style.text_size(label)
        style.text(img, label, (x0 - tw - 8, int(v) + th // 2), halo=None)
    cv2.rectangle(img, (x0, y0), (x1, y1), style.INK, 1)
    plot = img[y0 : y1 + 1, x0 : x1 + 1]  # a view: curves are clipped to the axes
    for i, (s, x, y) in enumerate(zip(series, xs, ys, strict=True)):
        color = s.color or style.robot_color(i)
        if s.kind == "bars":
            _bars(
                plot, to_px, (x0, y0), x, y, s.bar_width, color, max(ylo, 0.0) if not logy else ylo
            )
            _whiskers(plot, to_px, (x0, y0), x, s.low, s.high)
            continue
        if s.kind == "step" and len(x) > 1:
            x, y = np.repeat(x, 2)[1:], np.repeat(y, 2)[:-1]
        px = to_px(x, y) - (x0, y0)
        ok = np.isfinite(px).all(axis=1)
        if s.kind == "dashed":
            style.dashed_polyline(plot, px, ok, color, s.width)
        elif s.kind != "markers":
            style.polyline(plot, px, ok, color, s.width)
        if s.kind in ("markers", "line+markers"):
            for p in np.round(px[ok]).astype(int):
                cv2.circle(plot, tuple(p), s.width + 2, color, -1, cv2.LINE_AA)
        _whiskers(plot, to_px, (x0, y0), x, s.low, s.high, color)
    if title:
        scale = style.fit_scale(title, width - 16, 0.65, 2)
        tw, _ = style.text_size(title, scale, 2)
        u = min(max(8, (x0 + x1 - tw) // 2), width - 8 - tw)
        style.text(img, title, (u, MARGIN["top"] - 14), scale, thickness=2, halo=None)
    if note:
        scale = style.fit_scale(note, width - 16, 0.5)
        tw, _ = style.text_size(note, scale)
        u = min(max(8, (x0 + x1 - tw) // 2), width - 8 - tw)
        style.text(img, note, (u, MARGIN["top"] + 6), scale, halo=None)
    if xlabel:
        scale = style.fit_scale(xlabel, x1 - x0, 0.5)
        tw, _ = style.text_size(xlabel, scale)
        style.text(img, xlabel, ((x0 + x1 - tw) // 2, height - 12), scale, halo=None)
    if ylabel:
        _vertical_text(img, ylabel, (16, (y0 + y1) // 2))
    if legend == "right":
        _legend(img, series, (x1 + 12, y0))
    else:
        box_w = _legend_width(series) - 8
        rows = len(_labelled(series))
        if rows:
            corner = (x1 - box_w - 6, y0 + 6)
            cv2.rectangle(
                img, corner, (x1 - 6, y0 + 12 + LEGEND_LINE_PX * rows), (255, 255, 255), -1
            )
            cv2.rectangle(img, corner, (x1 - 6, y0 + 12 + LEGEND_LINE_PX * rows), GRID, 1)
            _legend(img, series, (corner[0] + 4, corner[1] + 2))
    return img


def _equal_limits(
    xr: tuple[float, float], yr: tuple[float, float], width_px: int, height_px: int
) -> tuple[tuple[float, float], tuple[float, float]]:
    """Widen the x or y range about its centre so a unit is as many pixels on both axes."""
    (xlo, xhi), (ylo, yhi) = xr, yr
    per_px = max((xhi - xlo) / max(width_px, 1), (yhi - ylo) / max(height_px, 1))
    cx, cy = 0.5 * (xlo + xhi), 0.5 * (ylo + yhi)
    hx, hy = 0.5 * per_px * width_px, 0.5 * per_px * height_px
    return (cx - hx, cx + hx), (cy - hy, cy + hy)


def _bars(plot, to_px, origin, x, y, bar_width, color, base) -> None:  # noqa: ANN001
    """Filled bars of ``bar_width`` (x units) from ``base`` to each y, with a darker outline."""
    edge = tuple(int(c * 0.6) for c in color)
    for xi, yi in zip(x, y, strict=True):
        if not (np.isfinite(xi) and np.isfinite(yi)):
            continue
        corners = to_px(np.array([xi - bar_width / 2, xi + bar_width / 2]), np.array([base, yi]))
        (u0, v0), (u1, v1) = np.round(corners - origin).astype(int)
        cv2.rectangle(plot, (u0, min(v0, v1)), (u1, max(v0, v1)), color, -1)
        cv2.rectangle(plot, (u0, min(v0, v1)), (u1, max(v0, v1)), edge, 1)


def _whiskers(plot, to_px, origin, x, low, high, color=None) -> None:  # noqa: ANN001
    """An interval from low to high at each x, with short caps (dark ink unless ``color``)."""
    if low is None or high is None:
        return
    ink = tuple(int(c * 0.7) for c in color) if color is not None else (40, 40, 40)
    for xi, lo, hi in zip(x, np.asarray(low, float), np.asarray(high, float), strict=True):
        if not (np.isfinite(xi) and np.isfinite(lo) and np.isfinite(hi)):
            continue
        (u, va), (_, vb) = np.round(to_px(np.array([xi, xi]), np.array([lo, hi])) - origin)
        u, va, vb = int(u), int(va), int(vb)
        cv2.line(plot, (u, va), (u, vb), ink, 1, cv2.LINE_AA)
        for v in (va, vb):
            cv2.line(plot, (u - 6, v), (u + 6, v), ink, 1, cv2.LINE_AA)


LEGEND_LINE_PX = 20
LEGEND_KEY_PX = 38  # the sample line or marker left of each label


def _labelled(series: Sequence[Series]) -> list[tuple[int, Series]]:
    return [(i, s) for i, s in enumerate(series) if s.label]


def _legend_width(series: Sequence[Series]) -> int:
    """Pixels the legend column takes right of the axes (0 without labelled series)."""
    labelled = _labelled(series)
    if not labelled:
        return 0
    return max(style.text_size(s.label)[0] for _, s in labelled) + LEGEND_KEY_PX + 20


def _legend(img: np.ndarray, series: Sequence[Series], corner: tuple[int, int]) -> None:
    for row, (i, s) in enumerate(_labelled(series)):
        x, yy = corner[0], corner[1] + LEGEND_LINE_PX * row + 15
        color = s.color or style.robot_color(i)
        if s.kind == "markers":
            cv2.circle(img, (x + 15, yy - 4), s.width + 2, color, -1, cv2.LINE_AA)
        elif s.kind == "bars":
            cv2.rectangle(img, (x + 6, yy - 10), (x + 26, yy + 2), color, -1)
        elif s.kind == "dashed":
            key = np.array([[x + 2.0, yy - 4.0], [x + 30.0, yy - 4.0]])
            style.dashed_polyline(img, key, np.array([True, True]), color, s.width, 6)
        else:
            cv2.line(img, (x + 2, yy - 4), (x + 30, yy - 4), color, s.width, cv2.LINE_AA)
        style.text(img, s.label, (x + LEGEND_KEY_PX, yy), halo=None)


def save_plot(path: str | os.PathLike[str], series: Sequence[Series], **kwargs: object) -> Path:
    """:func:`line_plot` written to ``path`` as PNG (keyword arguments as for line_plot)."""
    return save_png(path, line_plot(series, **kwargs))  # type: ignore[arg-type]
