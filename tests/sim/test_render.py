"""Off-screen frames, the mp4 recorder and the pictures of a run (issue 3)."""

from __future__ import annotations

import dataclasses

import cv2
import numpy as np
import pytest

from lfbullet.render import style
from lfbullet.render.camera import parse_camera, project, track
from lfbullet.render.panels import side_by_side
from lfbullet.render.plots import Series, line_plot, nice_ticks
from lfbullet.render.replay import export_video, parse_size, video_settings
from lfbullet.render.topdown import run_layout, topdown
from lfbullet.render.video import NullRecorder, VideoRecorder, open_recorder
from lfbullet.sim.epuck import BODY_RADIUS_M
from lfbullet.sim.scene_renderer import LID_Z_M, SceneRenderer
from lfbullet.sim.sensors import RAY_ORIGIN_M
from lfbullet.simulation.loop import Simulation
from lfbullet.world import parse_world

WORLD = """
name: render_test
seed: 4
sim: {duration_s: 2.0, stop: duration}
arena: {size: [1.0, 1.0]}
goal: {position: [0.3, 0.25], tolerance: 0.05}
obstacles:
  - {shape: cylinder, center: [0.0, 0.3], radius: 0.05}
  - shape: box
    size: [0.06, 0.06]
    motion: {waypoints: [[-0.3, -0.35], [0.3, -0.35]], speed_mps: 0.1}
robots:
  - {name: solo, role: leader, pose: [-0.3, -0.2, 0.5]}
agents:
  leader: {stack: go_to_goal}
"""


@pytest.fixture(scope="module")
def world():
    return parse_world(WORLD, "<render test>")


@pytest.fixture(scope="module")
def result(world):
    with Simulation(world) as sim:
        return sim.run()


def _frames(path) -> tuple[int, int, int]:
    cap = cv2.VideoCapture(str(path))
    assert cap.isOpened()
    count = 0
    while cap.read()[0]:
        count += 1
    width, height = int(cap.get(cv2.CAP_PROP_FRAME_WIDTH)), int(cap.get(cv2.CAP_PROP_FRAME_HEIGHT))
    cap.release()
    return count, width, height


def test_exported_video_has_size_and_duration_times_fps_frames(world, result, tmp_path):
    settings = video_settings(world, size="160x120", fps=12)
    report = export_video(world, result.trajectory, tmp_path / "v.mp4", settings, workers=1)
    count, width, height = _frames(tmp_path / "v.mp4")
    assert (width, height) == (160, 120)
    assert abs(count - result.sim_time_s * 12) <= 1
    assert report.frames == count and report.renderer in ("tiny", "egl")


def _render(world, poses, camera: str, colors, size=(320, 240)):
    scene = SceneRenderer(world, colors, renderer="tiny")
    try:
        scene.place(np.asarray(poses, float), np.array([[0.0, -0.35]]))
        cam = track(parse_camera(camera, world), world, np.zeros(1), np.asarray(poses)[None], size)
        image, bodies = scene.render_layers(cam.views[0], cam.projection, cam.size)
    finally:
        scene.close()
    return image, bodies, cam


def _robot_frame_pixels(cam, pose, points_xy) -> np.ndarray:
    """Pixels of points given in the robot's frame (x forward, y left) on top of its shell."""
    x, y, yaw = pose
    c, s = np.cos(yaw), np.sin(yaw)
    world_xy = [(x + c * px - s * py, y + s * px + c * py) for px, py in points_xy]
    lid = [[wx, wy, LID_Z_M] for wx, wy in world_xy]
    px, in_front = project(np.array(lid), cam.views[0], cam.projection, cam.size)
    assert in_front.all()
    return np.round(px).astype(int)


def _mean(image, uv) -> np.ndarray:
    u, v = uv
    return image[v - 1 : v + 2, u - 1 : u + 2].reshape(-1, 3).mean(axis=0)


def _red(pixel) -> bool:
    return pixel[0] > 120 and pixel[0] > 2 * pixel[1] and pixel[0] > 2 * pixel[2]


@pytest.mark.parametrize("pose", [(-0.3, 0.25, 0.0), (0.3, -0.2, 2.0)])
def test_overhead_frame_shows_the_robot_and_its_heading_at_the_projected_pixels(world, pose):
    image, bodies, cam = _render(world, [pose], "overhead", [(0.9, 0.1, 0.1)], (640, 480))
    r = BODY_RADIUS_M
    side, ahead, behind = _robot_frame_pixels(
        cam, pose, [(0.0, 0.6 * r), (0.6 * r, 0), (-0.6 * r, 0)]
    )
    assert _red(_mean(image, side))  # the shaded red shell
    assert _mean(image, ahead).min() > 200  # the white arrow on the lid points forward...
    assert _red(_mean(image, behind))  # ...and does not reach as far back
    assert bodies[side[1], side[0]] and bodies[ahead[1], ahead[0]]
    (far,) = _robot_frame_pixels(cam, (-pose[0], -pose[1], 0.0), [(0.0, 0.0)])
    assert not _red(image[far[1], far[0]].astype(float))  # no robot on the opposite side
    assert not bodies[far[1], far[0]]


def test_chase_camera_sees_its_robot_unoccluded_by_a_follower_behind_it(world):
    leader, follower = (0.0, 0.0, 0.4), (-0.15 * np.cos(0.4), -0.15 * np.sin(0.4), 0.4)
    two = dataclasses.replace(
        world,
        robots=(world.robots[0], dataclasses.replace(world.robots[0], name="f1", role="follower")),
    )
    image, _, cam = _render(
        two, [leader, follower], "chase:solo", [(0.9, 0.1, 0.1), (0.1, 0.1, 0.9)], (320, 240)
    )
    r = BODY_RADIUS_M
    points = [(0.0, 0.6 * r), (0.0, -0.6 * r), (-0.6 * r, 0.0)]
    for u, v in _robot_frame_pixels(cam, leader, points):
        assert 0 <= u < 320 and 0 <= v < 240 * 0.95  # in the frame, above its bottom edge
        assert _red(_mean(image, (u, v)))  # the chased robot's own shell, not the follower's
    rgb = image.astype(int)
    red = (rgb[:, :, 0] > 120) & (rgb[:, :, 0] > 2 * rgb[:, :, 2])
    blue = (rgb[:, :, 2] > 120) & (rgb[:, :, 2] > 2 * rgb[:, :, 0])
    # The follower, nearer the camera, must not dwarf the subject (it used to fill a third).
    assert blue.sum() < 0.5 * red.sum()


def test_recorder_leaves_a_playable_file_after_an_exception(tmp_path):
    path = tmp_path / "cut.mp4"
    frame = np.full((48, 64, 3), 90, np.uint8)
    with pytest.raises(KeyboardInterrupt), VideoRecorder(path, 10, (64, 48)) as rec:
        for _ in range(7):
            rec.write(frame)
        raise KeyboardInterrupt
    assert _frames(path) == (7, 64, 48)


def test_recorder_rejects_odd_sizes_and_wrong_frames(tmp_path):
    with pytest.raises(ValueError, match="even"):
        VideoRecorder(tmp_path / "x.mp4", 10, (63, 48))
    with VideoRecorder(tmp_path / "y.mp4", 10, (64, 48)) as rec, pytest.raises(ValueError):
        rec.write(np.zeros((48, 66, 3), np.uint8))
    assert isinstance(open_recorder(None, 10, (64, 48)), NullRecorder)


def test_bad_video_settings_name_the_option(world):
    with pytest.raises(ValueError, match="--size"):
        video_settings(world, size="0x5")
    with pytest.raises(ValueError, match="no robot named 'ghost'"):
        video_settings(world, camera="chase:ghost")
    with pytest.raises(ValueError, match="render.fps"):
        video_settings(parse_world(WORLD + "render: {fps: 0}\n"))
    assert parse_size("320x240") == (320, 240)


def _close(pixel: np.ndarray, color: style.Color, tol: int = 40) -> bool:
    return bool(np.abs(pixel.astype(int) - np.array(color)).max() <= tol)


def test_topdown_puts_start_and_goal_where_the_world_does(world, result):
    image = topdown(world, result.trajectory)
    layout = run_layout(world, result.trajectory)
    start_pose = world.robots[0].pose
    assert image.shape[1::-1] == layout.image_size
    start, goal, empty = np.round(
        layout.to_px([(start_pose.x, start_pose.y), world.goal.position, (-0.35, 0.35)])
    ).astype(int)
    assert _close(image[start[1], start[0]], style.robot_color(0))
    assert _close(image[goal[1] + 2, goal[0] + 2], style.GOAL)
    assert _close(image[empty[1], empty[0]], style.FLOOR, 15)
    # The arena's corners land on the walls' inner edge.
    nw = np.round(layout.to_px([(-0.5, 0.5)])[0]).astype(int)
    assert _close(image[nw[1] - 2, nw[0] - 2], style.WALL)


def test_panels_and_plot_helpers():
    a, b = np.zeros((30, 40, 3), np.uint8), np.zeros((50, 20, 3), np.uint8)
    panel = side_by_side([a, b], ["OPSO", "GPSO"], gap_px=10)
    assert panel.shape[1] == 40 + 20 + 3 * 10 and panel.shape[0] > 50
    with pytest.raises(ValueError):
        side_by_side([a], ["x", "y"])
    x = np.linspace(0.0, 10.0, 50)
    img = line_plot([Series("flat", x, np.full_like(x, 0.5), color=(200, 0, 0))], size=(400, 300))
    assert img.shape == (300, 400, 3)
    red = (img[:, :, 0] > 180) & (img[:, :, 1] < 40)
    rows = np.flatnonzero(red[:, 100:300].any(axis=1))
    assert rows.size and rows.max() - rows.min() <= 4  # one horizontal line in the plot area
    ticks = nice_ticks(0.0, 0.93)
    assert ticks[0] == 0.0 and ticks[-1] <= 0.93 and np.allclose(np.diff(ticks), 0.2)


def test_ring_log_round_trips_through_trajectory_csv_and_is_drawn_for_the_chased_robot(
    world, result, tmp_path
):
    from lfbullet.render.overlays import OverlayData, draw
    from lfbullet.render.rundir import read_trajectory
    from lfbullet.results.document import trajectory_csv

    ring = result.trajectory.ring
    assert ring is not None and np.isfinite(ring[0, 0]).all()  # logged: a small team
    path = tmp_path / "trajectory.csv"
    path.write_text(trajectory_csv(result))
    back = read_trajectory(path, world, [])
    assert back.ring.shape == ring.shape
    assert np.allclose(back.ring, ring, atol=1e-4, equal_nan=True)

    # One synthetic scan: every ray free but the one straight ahead, which hits at 0.2 m.
    suite = world.sensors_for("leader").ring
    data = OverlayData.of(world, back)
    ahead = int(np.argmin(np.abs(data.ring_yaws[0])))
    log = np.full_like(back.ring, suite.range_m)
    log[:, 0, ahead] = 0.2
    data = OverlayData.of(world, dataclasses.replace(back, ring=log))
    cam = track(parse_camera("overhead", world), world, np.zeros(1), back.pose[:1], (640, 480))
    image = np.full((480, 640, 3), 255, np.uint8)
    draw(image, data, 0.0, cam.views[0], cam.projection, rays_robot=0)
    x, y, yaw = back.pose[0, 0]
    tip = np.array([x, y]) + (RAY_ORIGIN_M + 0.2) * np.array([np.cos(yaw), np.sin(yaw)])
    ((u, v),), _ = project(np.array([[*tip, 0.033]]), cam.views[0], cam.projection, cam.size)
    assert _close(image[int(round(v)), int(round(u))], style.COLLISION)  # the hit, in red
    none = np.full((480, 640, 3), 255, np.uint8)
    draw(none, data, 0.0, cam.views[0], cam.projection, rays_robot=-1)
    assert _close(none[int(round(v)), int(round(u))], style.WHITE, 5)  # no rays when not asked
