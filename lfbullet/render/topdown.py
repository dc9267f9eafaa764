"""topdown.png: one clean picture of a run from above, drawn with OpenCV.

Pure drawing from a :class:`WorldSpec` and a :class:`Trajectory` (no pybullet, a few tens of
milliseconds): arena and walls, obstacles (moving ones with the path they took), every robot's
true path in its own colour (its estimated path lighter and thinner), start and end poses, the
goal with its tolerance, collision points, a metre grid with a scale bar, a legend and a title
with the world, planner and seed. The subtitle and the legend wrap onto as many lines as the
picture's width needs, so nothing is cut off at the right edge. :class:`TopdownLayout` maps world
metres to pixels, so tests and callers can find anything the world places.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from lfbullet.core.robot_model import EPUCK
from lfbullet.render import style
from lfbullet.simulation.recorder import Trajectory
from lfbullet.world.spec import ObstacleSpec, WorldSpec

ROBOT_RADIUS_M = EPUCK.body_radius_m
TITLE_PX = 64  # title and one subtitle line
SUBTITLE_LINE_PX = 22
FOOTER_PX = 56  # the scale bar and one legend row
LEGEND_ROW_PX = 28
SIDE_PX = 24


@dataclass(frozen=True)
class TopdownLayout:
    """World (x east, y north, metres) to image pixels (u right, v down)."""

    arena: tuple[float, float]
    px_per_m: float
    origin: tuple[int, int]  # pixel of the arena's north-west corner
    image_size: tuple[int, int]  # width, height

    @classmethod
    def fit(
        cls,
        world: WorldSpec,
        long_side_px: int = 900,
        title_px: int = TITLE_PX,
        footer_px: int = FOOTER_PX,
    ) -> TopdownLayout:
        w, h = world.arena.size
        s = long_side_px / max(w, h)
        pad = max(SIDE_PX, int(math.ceil(world.arena.wall_thickness * s)) + 8)
        width = int(round(w * s)) + 2 * pad
        height = int(round(h * s)) + title_px + footer_px + 2 * pad
        return cls((w, h), s, (pad, title_px + pad), (width, height))

    def to_px(self, xy: np.ndarray) -> np.ndarray:
        """(P, 2) float pixel coordinates of world points (P, 2)."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        w, h = self.arena
        u = self.origin[0] + (xy[:, 0] + 0.5 * w) * self.px_per_m
        v = self.origin[1] + (0.5 * h - xy[:, 1]) * self.px_per_m
        return np.column_stack([u, v])

    def ipx(self, xy: np.ndarray) -> np.ndarray:
        return np.round(self.to_px(xy)).astype(np.int32)

    def metres(self, d: float) -> int:
        return max(1, int(round(d * self.px_per_m)))


def nice_length(span_m: float) -> float:
    """The largest of 1, 2, 5 x 10^k metres that is at most a quarter of ``span_m``."""
    target = span_m / 4.0
    k = math.floor(math.log10(target))
    return max(m * 10.0**k for m in (1, 2, 5) if m * 10.0**k <= target)


def planner_label(world: WorldSpec, override: str | None = None) -> str:
    """``planner: X`` (the --planner override or a stack's planner), else ``stacks: a/b``."""
    params = [a.params for a in world.agents.values()]
    planners = {override} if override else {p.planner for p in params if hasattr(p, "planner")}
    if planners:
        return "planner: " + "/".join(sorted(planners))
    return "stacks: " + "/".join(sorted({a.stack for a in world.agents.values()}))


def _obstacle_polygon(o: ObstacleSpec, center: tuple[float, float]) -> np.ndarray:
    assert o.size is not None
    hx, hy = 0.5 * o.size[0], 0.5 * o.size[1]
    c, s = math.cos(o.yaw), math.sin(o.yaw)
    corners = np.array([[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]])
    return corners @ np.array([[c, s], [-s, c]]) + np.asarray(center)


def _draw_obstacle(img: np.ndarray, lay: TopdownLayout, o: ObstacleSpec, center, color) -> None:  # noqa: ANN001
    if o.shape == "box":
        cv2.fillPoly(img, [lay.ipx(_obstacle_polygon(o, center))], color, cv2.LINE_AA)
    else:
        assert o.radius is not None
        cv2.circle(img, tuple(lay.ipx(center)[0]), lay.metres(o.radius), color, -1, cv2.LINE_AA)


def _arena(img: np.ndarray, lay: TopdownLayout, world: WorldSpec) -> None:
    w, h = world.arena.size
    nw, se = lay.ipx([(-0.5 * w, 0.5 * h), (0.5 * w, -0.5 * h)])
    cv2.rectangle(img, tuple(nw), tuple(se), style.FLOOR, -1)
    step = nice_length(max(w, h))
    for x in np.arange(math.ceil(-0.5 * w / step) * step, 0.5 * w + 1e-9, step):
        a, b = lay.ipx([(x, -0.5 * h), (x, 0.5 * h)])
        cv2.line(img, tuple(a), tuple(b), (225, 225, 222), 1)
    for y in np.arange(math.ceil(-0.5 * h / step) * step, 0.5 * h + 1e-9, step):
        a, b = lay.ipx([(-0.5 * w, y), (0.5 * w, y)])
        cv2.line(img, tuple(a), tuple(b), (225, 225, 222), 1)
    if world.arena.walls:
        t = lay.metres(world.arena.wall_thickness)
        off = np.array([t // 2 + 1, t // 2 + 1])
        cv2.rectangle(img, tuple(nw - off), tuple(se + off), style.WALL, max(2, t))


def _paths(img: np.ndarray, lay: TopdownLayout, traj: Trajectory, n: int) -> None:
    for i in range(n):
        color = style.robot_color(i)
        est = traj.estimate[:, i, :2]
        est = est[~np.isnan(est[:, 0])]
        if len(est) > 1:
            cv2.polylines(img, [lay.ipx(est)], False, style.lighter(color, 0.5), 1, cv2.LINE_AA)
        cv2.polylines(img, [lay.ipx(traj.pose[:, i, :2])], False, color, 2, cv2.LINE_AA)


def _markers(img: np.ndarray, lay: TopdownLayout, world: WorldSpec, traj: Trajectory) -> None:
    r = max(5, lay.metres(ROBOT_RADIUS_M))
    for i, robot in enumerate(world.robots):
        color = style.robot_color(i)
        p = robot.pose
        c = tuple(lay.ipx((p.x, p.y))[0])
        tip = tuple(
            lay.ipx(
                (
                    p.x + 1.6 * ROBOT_RADIUS_M * math.cos(p.yaw),
                    p.y + 1.6 * ROBOT_RADIUS_M * math.sin(p.yaw),
                )
            )[0]
        )
        cv2.line(img, c, tip, style.INK, 2, cv2.LINE_AA)
        cv2.circle(img, c, r, color, -1, cv2.LINE_AA)
        cv2.circle(img, c, r, style.INK, 1, cv2.LINE_AA)
        end = tuple(lay.ipx(traj.pose[-1, i, :2])[0])
        cv2.drawMarker(img, end, style.INK, cv2.MARKER_SQUARE, r + 4, 3, cv2.LINE_AA)
        cv2.drawMarker(img, end, color, cv2.MARKER_SQUARE, r + 4, 1, cv2.LINE_AA)
    if world.goal is not None:
        g = tuple(lay.ipx(world.goal.position)[0])
        cv2.circle(img, g, lay.metres(world.goal.tolerance), style.GOAL, 2, cv2.LINE_AA)
        cv2.circle(img, g, max(4, r // 2), style.GOAL, -1, cv2.LINE_AA)
        cv2.drawMarker(img, g, style.INK, cv2.MARKER_CROSS, 2 * r + 6, 1, cv2.LINE_AA)
    for contact in traj.contacts:
        spot = tuple(lay.ipx(contact.xy)[0])
        cv2.drawMarker(img, spot, style.COLLISION, cv2.MARKER_TILTED_CROSS, 14, 2, cv2.LINE_AA)
    _faults(img, lay, world, traj)


def _faults(img: np.ndarray, lay: TopdownLayout, world: WorldSpec, traj: Trajectory) -> None:
    """A triangle where each faulted robot was when its fault began, labelled kind and time in
    the nearby spot that covers the fewest drawn paths (joined to its triangle by a thin line)."""
    names = [r.name for r in world.robots]
    for fault in world.faults:
        k = min(int(np.searchsorted(traj.t, fault.start_s - 1e-9)), len(traj.t) - 1)
        for i in [i for i, n in enumerate(names) if fault.robot in (None, n)]:
            p = tuple(lay.ipx(traj.pose[k, i, :2])[0])
            label = f"{fault.kind} {fault.start_s:g}s"
            org = _quiet_spot(img, p, style.text_size(label, 0.45))
            w, h = style.text_size(label, 0.45)
            anchor = (min(max(p[0], org[0]), org[0] + w), min(max(p[1], org[1] - h), org[1]))
            cv2.line(img, p, anchor, style.FAULT, 1, cv2.LINE_AA)
            cv2.drawMarker(img, p, style.FAULT, cv2.MARKER_TRIANGLE_UP, 18, 2, cv2.LINE_AA)
            style.text(img, label, org, 0.45, color=style.FAULT)


def _quiet_spot(img: np.ndarray, p: tuple[int, int], size: tuple[int, int]) -> tuple[int, int]:
    """The baseline-left corner, among spots around ``p``, of the ``size`` box covering the
    fewest coloured or dark pixels (paths, markers, text) and lying inside the image."""
    w, h = size
    height, width = img.shape[:2]
    best, best_ink = (p[0] + 10, p[1] - 10), None
    for dist in (14, 30, 50):
        for dx, dy in ((1, -1), (1, 1), (-1, -1), (-1, 1), (0, -1), (0, 1), (1, 0), (-1, 0)):
            x = p[0] + dx * dist + (0 if dx >= 0 else -w) - (w // 2 if dx == 0 else 0)
            y = p[1] + dy * dist + (h if dy > 0 else 0) + (h // 2 if dy == 0 else 0)
            if x < 2 or y - h < 2 or x + w > width - 2 or y + 4 > height - 2:
                continue
            box = img[y - h - 2 : y + 4, x - 2 : x + w + 2].astype(int)
            colourful = box.max(axis=2) - box.min(axis=2) > 40
            ink = int(np.count_nonzero(colourful | (box.max(axis=2) < 110))) + dist // 10
            if best_ink is None or ink < best_ink:
                best, best_ink = (x, y), ink
    return best


LEGEND_SCALE = 0.5


def _legend_items(world: WorldSpec, traj: Trajectory) -> list[tuple[str, object]]:
    """(label, draw(image, centre)) for every kind of thing the picture shows."""

    def robot_line(color: style.Color, width: int):  # noqa: ANN202
        return lambda img, c: cv2.line(img, (c[0] - 11, c[1]), (c[0] + 11, c[1]), color, width)

    items: list[tuple[str, object]] = [
        (r.name, robot_line(style.robot_color(i), 3)) for i, r in enumerate(world.robots)
    ]
    if np.isfinite(traj.estimate[:, :, 0]).any():
        items.append(("estimated path", robot_line(style.lighter(style.INK, 0.5), 1)))
    items += [
        ("start", lambda img, c: cv2.circle(img, c, 6, style.INK, 1, cv2.LINE_AA)),
        ("end", lambda img, c: cv2.drawMarker(img, c, style.INK, cv2.MARKER_SQUARE, 10, 1)),
    ]
    if world.goal is not None:
        items.append(("goal", lambda img, c: cv2.circle(img, c, 6, style.GOAL, 2, cv2.LINE_AA)))
    if any(o.motion is not None for o in world.obstacles):
        items.append(
            ("moving obstacle", lambda img, c: cv2.circle(img, c, 6, style.MOVING, -1, cv2.LINE_AA))
        )
    items.append(
        (
            "collision",
            lambda img, c: cv2.drawMarker(img, c, style.COLLISION, cv2.MARKER_TILTED_CROSS, 12, 2),
        )
    )
    if world.faults:
        items.append(
            (
                "fault",
                lambda img, c: cv2.drawMarker(img, c, style.FAULT, cv2.MARKER_TRIANGLE_UP, 12, 2),
            )
        )
    return items


def _legend_rows(
    items: list[tuple[str, object]], x0: int, x_max: int
) -> list[list[tuple[str, object, int]]]:
    """Items placed left to right from ``x0``, a new row whenever one would pass ``x_max``."""
    rows: list[list[tuple[str, object, int]]] = [[]]
    x = x0
    for label, draw in items:
        width = 32 + style.text_size(label, LEGEND_SCALE)[0]
        if rows[-1] and x + width > x_max:
            rows.append([])
            x = x0
        rows[-1].append((label, draw, x))
        x += width + 14
    return rows


def _scale_bar_m(world: WorldSpec) -> float:
    span = max(world.arena.size)
    return 1.0 if span >= 4.0 else nice_length(span)


def _footer(img: np.ndarray, lay: TopdownLayout, world: WorldSpec, rows) -> None:  # noqa: ANN001
    h_m = world.arena.size[1]
    y = lay.origin[1] + lay.metres(h_m) + (lay.image_size[1] - lay.origin[1] - lay.metres(h_m)) // 2
    y -= (len(rows) - 1) * LEGEND_ROW_PX // 2
    x0 = lay.origin[0]
    length = _scale_bar_m(world)
    x1 = x0 + lay.metres(length)
    cv2.line(img, (x0, y), (x1, y), style.INK, 3)
    for x in (x0, x1):
        cv2.line(img, (x, y - 6), (x, y + 6), style.INK, 2)
    style.text(img, f"{length:g} m", (x1 + 8, y + 5), LEGEND_SCALE)
    for r, row in enumerate(rows):
        for label, draw, x in row:
            draw(img, (x + 11, y + r * LEGEND_ROW_PX))
            style.text(img, label, (x + 28, y + r * LEGEND_ROW_PX + 5), LEGEND_SCALE)


def _text_blocks(world: WorldSpec, traj: Trajectory, lay: TopdownLayout):  # noqa: ANN202
    """The subtitle's lines and the legend's rows, wrapped to the picture's width."""
    inner = lay.image_size[0] - 2 * lay.origin[0]  # text runs between the side margins
    sub = f"{float(traj.t[-1]):.1f} s sim;  {len(traj.contacts)} collision(s)"
    sub_lines = style.wrap(
        (world.description + ";  " if world.description else "") + sub, inner, 0.45
    )
    x0 = lay.origin[0] + lay.metres(_scale_bar_m(world)) + 70  # right of the scale bar
    return sub_lines, _legend_rows(_legend_items(world, traj), x0, lay.origin[0] + inner)


def run_layout(world: WorldSpec, traj: Trajectory, long_side_px: int = 900) -> TopdownLayout:
    """The layout :func:`topdown` draws ``traj`` with: the arena's scale and offsets once the
    subtitle and legend are wrapped (their line counts set the header and footer heights)."""
    sub_lines, rows = _text_blocks(world, traj, TopdownLayout.fit(world, long_side_px))
    return TopdownLayout.fit(
        world,
        long_side_px,
        TITLE_PX + SUBTITLE_LINE_PX * (len(sub_lines) - 1),
        FOOTER_PX + LEGEND_ROW_PX * (len(rows) - 1),
    )


def topdown(
    world: WorldSpec, traj: Trajectory, planner: str | None = None, long_side_px: int = 900
) -> np.ndarray:
    """The run's top-down picture as an RGB uint8 image."""
    lay = run_layout(world, traj, long_side_px)
    sub_lines, rows = _text_blocks(world, traj, lay)
    inner = lay.image_size[0] - 2 * lay.origin[0]
    width, height = lay.image_size
    img = np.full((height, width, 3), 255, np.uint8)
    _arena(img, lay, world)
    moving_index = 0
    for o in world.obstacles:
        if o.motion is None:
            assert o.center is not None
            _draw_obstacle(img, lay, o, o.center, style.OBSTACLE)
            continue
        path = traj.moving[:, moving_index]
        moving_index += 1
        cv2.polylines(img, [lay.ipx(path)], False, style.lighter(style.MOVING, 0.3), 1, cv2.LINE_AA)
        _draw_obstacle(img, lay, o, tuple(path[0]), style.lighter(style.MOVING, 0.6))
        _draw_obstacle(img, lay, o, tuple(path[-1]), style.MOVING)
    _paths(img, lay, traj, len(world.robots))
    _markers(img, lay, world, traj)
    title = f"{world.name}   {planner_label(world, planner)}   seed {world.seed}"
    style.text(img, title, (lay.origin[0], 30), style.fit_scale(title, inner, 0.75, 2), thickness=2)
    for k, line in enumerate(sub_lines):
        style.text(img, line, (lay.origin[0], 54 + k * SUBTITLE_LINE_PX), 0.45)
    _footer(img, lay, world, rows)
    return img
