"""Video export from the command line: --video, `lfbullet render`, Ctrl-C, bad values (issue 3)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import cv2
import pytest

from lfbullet.cli import main
from tests.helpers import default_sigint

REPO = Path(__file__).resolve().parents[2]

WORLD = """
name: video_test
seed: 2
sim: {{duration_s: {duration}, stop: duration}}
arena: {{size: [1.0, 1.0]}}
goal: {{position: [0.35, 0.3]}}
robots:
  - {{name: solo, role: leader, pose: [-0.3, -0.3, 0.7]}}
  - {{name: f1, role: wanderer, pose: [0.3, -0.3, 2.0]}}
agents:
  leader: {{stack: go_to_goal}}
  wanderer: {{stack: braitenberg}}
render: {{size: [160, 120], fps: 10}}
"""


def _world(tmp_path: Path, duration: float) -> Path:
    path = tmp_path / "world.yaml"
    path.write_text(WORLD.format(duration=duration))
    return path


def _video(path: Path) -> tuple[int, int, int]:
    cap = cv2.VideoCapture(str(path))
    assert cap.isOpened(), path
    count = 0
    while cap.read()[0]:
        count += 1
    size = int(cap.get(cv2.CAP_PROP_FRAME_WIDTH)), int(cap.get(cv2.CAP_PROP_FRAME_HEIGHT))
    cap.release()
    return count, *size


def _codec(path: Path) -> str:
    cap = cv2.VideoCapture(str(path))
    fourcc = int(cap.get(cv2.CAP_PROP_FOURCC)).to_bytes(4, "little").decode("ascii", "replace")
    cap.release()
    return fourcc.lower()


def test_webm_run_then_rerender_to_h264_mp4_with_a_chase_camera(tmp_path):
    out = tmp_path / "run"
    video = out / "v.webm"
    args = [str(_world(tmp_path, 2.5)), "--out", str(out), "--quiet", "--video", str(video)]
    assert main(args) == 0
    results = json.loads((out / "results.json").read_text())
    assert _video(video) == (round(results["sim_time_s"] * 10), 160, 120)
    assert _codec(video) == "vp90"  # VP9: plays in browsers
    assert (out / "topdown.png").stat().st_size > 0
    sidecar = json.loads((out / "video.json").read_text())
    assert sidecar["renderer"] in ("tiny", "egl") and sidecar["camera"] == "overhead"
    assert sidecar["codec"] == "vp9"
    again = tmp_path / "chase.mp4"
    argv = ["render", str(out), "--camera", "chase:f1", "--video", str(again), "--size", "96x64"]
    assert main([*argv, "--workers", "2"]) == 0
    assert _video(again) == (round(results["sim_time_s"] * 10), 96, 64)
    sidecar = json.loads((out / "video.json").read_text())
    assert sidecar["camera"] == "chase:f1" and sidecar["codec"] == "h264"  # the test extra has it
    assert _codec(again) in ("avc1", "h264")


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--size", "0x5"], "--size"),
        (["--camera", "chase:nobody"], "no robot named 'nobody'"),
        (["--fps", "-3"], "--fps"),
        (["--video", "x.mkv"], "--video: video file must end in .webm (VP9) or .mp4"),
    ],
)
def test_bad_video_values_are_one_line_errors(tmp_path, capsys, extra, message):
    args = [str(_world(tmp_path, 1.0)), "--out", str(tmp_path / "r"), "--video", "x.mp4", *extra]
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err
    assert not (tmp_path / "r" / "results.json").exists()  # refused before the run


def test_render_of_a_missing_run_directory_exits_2(tmp_path, capsys):
    assert main(["render", str(tmp_path / "nothing")]) == 2
    assert "not a run directory" in capsys.readouterr().err


def test_sigint_during_a_video_run_leaves_a_playable_mp4_and_interrupted_results(tmp_path):
    out, video = tmp_path / "run", tmp_path / "run" / "v.mp4"
    cmd = [sys.executable, str(REPO / "scripts/run_world.py"), str(_world(tmp_path, 500.0))]
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    proc = subprocess.Popen(
        [*cmd, "--out", str(out), "--quiet", "--video", str(video)],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        preexec_fn=default_sigint,
    )
    deadline = time.monotonic() + 120
    while not out.exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(5.0)  # the world is built and the control loop is running (even under load)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=300)  # rendering what ran takes long on a loaded machine
    assert proc.returncode == 130, err.decode()  # interrupted: the shell's 128 + SIGINT
    results = json.loads((out / "results.json").read_text())
    assert results["interrupted"] is True and results["completed"] is False
    assert 0 < results["sim_time_s"] < 500
    frames, width, height = _video(video)
    assert (width, height) == (160, 120)
    assert abs(frames - results["sim_time_s"] * 10) <= 1
