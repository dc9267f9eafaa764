"""topdown.png: one clean picture of a run from above, drawn with OpenCV (issue 3, item 4).

Pure drawing from a :class:`WorldSpec` and a :class:`Trajectory` (no pybullet, a few tens of
milliseconds): arena and walls, obstacles (moving ones with the path they took), every robot's
true path in its own colour (its estimated path lighter and thinner), start and end poses, the
goal with its tolerance, collision points, a metre grid with a scale bar, a legend and a title
with the world, planner and seed. :class:`Layout` maps world metres to pixels, so tests and
callers can find anything the world places.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from lfbullet.recorder import Trajectory
from lfbullet.render import style
from lfbullet.world.spec import ObstacleSpec, WorldSpec

ROBOT_RADIUS_M = 0.037
TITLE_PX = 64
FOOTER_PX = 56
SIDE_PX = 24


@dataclass(frozen=True)
class Layout:
    """World (x east, y north, metres) to image pixels (u right, v down)."""

    arena: tuple[float, float]
    px_per_m: float
    origin: tuple[int, int]  # pixel of the arena's north-west corner
    image_size: tuple[int, int]  # width, height

    @classmethod
    def fit(cls, world: WorldSpec, long_side_px: int = 900) -> Layout:
        w, h = world.arena.size
        s = long_side_px / max(w, h)
        pad = max(SIDE_PX, int(math.ceil(world.arena.wall_thickness * s)) + 8)
        width = int(round(w * s)) + 2 * pad
        height = int(round(h * s)) + TITLE_PX + FOOTER_PX + 2 * pad
        return cls((w, h), s, (pad, TITLE_PX + pad), (width, height))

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


def _draw_obstacle(img: np.ndarray, lay: Layout, o: ObstacleSpec, center, color) -> None:  # noqa: ANN001
    if o.shape == "box":
        cv2.fillPoly(img, [lay.ipx(_obstacle_polygon(o, center))], color, cv2.LINE_AA)
    else:
        assert o.radius is not None
        cv2.circle(img, tuple(lay.ipx(center)[0]), lay.metres(o.radius), color, -1, cv2.LINE_AA)


def _arena(img: np.ndarray, lay: Layout, world: WorldSpec) -> None:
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


def _paths(img: np.ndarray, lay: Layout, traj: Trajectory, n: int) -> None:
    for i in range(n):
        color = style.robot_color(i)
        est = traj.estimate[:, i, :2]
        est = est[~np.isnan(est[:, 0])]
        if len(est) > 1:
            cv2.polylines(img, [lay.ipx(est)], False, style.lighter(color, 0.5), 1, cv2.LINE_AA)
        cv2.polylines(img, [lay.ipx(traj.pose[:, i, :2])], False, color, 2, cv2.LINE_AA)


def _markers(img: np.ndarray, lay: Layout, world: WorldSpec, traj: Trajectory) -> None:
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
        p = tuple(lay.ipx(contact.xy)[0])
        cv2.drawMarker(img, p, style.COLLISION, cv2.MARKER_TILTED_CROSS, 14, 2, cv2.LINE_AA)
    _faults(img, lay, world, traj)


def _faults(img: np.ndarray, lay: Layout, world: WorldSpec, traj: Trajectory) -> None:
    """A triangle where each faulted robot was when its fault began, labelled kind and time."""
    names = [r.name for r in world.robots]
    for fault in world.faults:
        k = min(int(np.searchsorted(traj.t, fault.start_s - 1e-9)), len(traj.t) - 1)
        for i in [i for i, n in enumerate(names) if fault.robot in (None, n)]:
            p = tuple(lay.ipx(traj.pose[k, i, :2])[0])
            cv2.drawMarker(img, p, style.FAULT, cv2.MARKER_TRIANGLE_UP, 18, 2, cv2.LINE_AA)
            label = f"{fault.kind} {fault.start_s:g}s"
            style.text(img, label, (p[0] + 10, p[1] - 10), 0.4, color=style.FAULT)


def _footer(img: np.ndarray, lay: Layout, world: WorldSpec) -> None:
    w_m, h_m = world.arena.size
    y = lay.image_size[1] - FOOTER_PX // 2
    x0 = lay.origin[0]
    length = 1.0 if max(w_m, h_m) >= 2.0 else nice_length(max(w_m, h_m))
    x1 = x0 + lay.metres(length)
    cv2.line(img, (x0, y), (x1, y), style.INK, 3)
    for x in (x0, x1):
        cv2.line(img, (x, y - 6), (x, y + 6), style.INK, 2)
    style.text(img, f"{length:g} m", (x1 + 8, y + 5), 0.5)
    x = x1 + 60
    items = [(r.name, style.robot_color(i)) for i, r in enumerate(world.robots)]
    for name, color in items:
        cv2.line(img, (x, y), (x + 22, y), color, 3, cv2.LINE_AA)
        style.text(img, name, (x + 28, y + 5), 0.5)
        x += 40 + style.text_size(name, 0.5)[0]
    symbols = [
        ("start", lambda c: cv2.circle(img, c, 6, style.INK, 1, cv2.LINE_AA)),
        ("end", lambda c: cv2.drawMarker(img, c, style.INK, cv2.MARKER_SQUARE, 10, 1)),
        ("goal", lambda c: cv2.circle(img, c, 6, style.GOAL, 2, cv2.LINE_AA)),
        (
            "collision",
            lambda c: cv2.drawMarker(img, c, style.COLLISION, cv2.MARKER_TILTED_CROSS, 12, 2),
        ),
    ]
    if world.faults:
        symbols.append(
            ("fault", lambda c: cv2.drawMarker(img, c, style.FAULT, cv2.MARKER_TRIANGLE_UP, 12, 2))
        )
    for label, draw in symbols:
        draw((x + 8, y))
        style.text(img, label, (x + 20, y + 5), 0.5)
        x += 36 + style.text_size(label, 0.5)[0]


def topdown(
    world: WorldSpec, traj: Trajectory, planner: str | None = None, long_side_px: int = 900
) -> np.ndarray:
    """The run's top-down picture as an RGB uint8 image."""
    lay = Layout.fit(world, long_side_px)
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
    style.text(img, title, (lay.origin[0], 30), 0.75, thickness=2)
    sub = f"{float(traj.t[-1]):.1f} s sim;  {len(traj.contacts)} collision(s)"
    style.text(
        img,
        (world.description + ";  " if world.description else "") + sub,
        (lay.origin[0], 54),
        0.45,
    )
    _footer(img, lay, world)
    return img
