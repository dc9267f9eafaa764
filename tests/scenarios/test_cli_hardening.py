"""The command line under stress: signals, concurrent runs, output permissions, bad --video
paths caught before any work, and bundled worlds by name from any directory."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from lfbullet.cli import main
from lfbullet.system.run_lock import RunDirLock
from tests.helpers import default_sigint

REPO = Path(__file__).resolve().parents[2]
SHORT = ["--duration", "0.5", "--quiet"]


def _long_world(tmp_path: Path, seconds: float) -> Path:
    world = tmp_path / "long.yaml"
    text = (REPO / "worlds/empty.yaml").read_text(encoding="utf-8")
    world.write_text(
        text.replace("sim: {duration_s: 30}", f"sim: {{duration_s: {seconds}, stop: duration}}")
    )
    return world


def test_sigterm_ends_the_run_like_ctrl_c(tmp_path):
    out, world = tmp_path / "run", _long_world(tmp_path, 500)
    proc = subprocess.Popen(
        [sys.executable, str(REPO / "scripts/run_world.py"), str(world), "--out", str(out)]
        + ["--quiet"],
        env={**os.environ, "PYTHONPATH": str(REPO)},
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        cwd=tmp_path,
    )
    deadline = time.monotonic() + 30
    while not (out / ".written-by").exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(5.0)  # the world is built and the control loop is running (even under load)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err.decode()
    results = json.loads((out / "results.json").read_text())
    assert results["interrupted"] is True and results["completed"] is False
    assert 0 < results["sim_time_s"] < 500


def test_a_second_run_into_a_locked_directory_exits_2(tmp_path, capsys):
    out = tmp_path / "busy"
    out.mkdir()
    with RunDirLock(out):  # as another run holding it would
        assert main(["empty", "--out", str(out), *SHORT]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "in use by another lfbullet run" in err
    assert not (out / "results.json").exists()
    assert main(["empty", "--out", str(out), *SHORT]) == 0  # free again once released


def test_outputs_get_the_umask_permissions(tmp_path):
    previous = os.umask(0o022)
    try:
        assert main(["empty", "--out", str(tmp_path / "run"), *SHORT]) == 0
    finally:
        os.umask(previous)
    for name in ("results.json", "trajectory.csv", "world.yaml", "topdown.png"):
        assert (tmp_path / "run" / name).stat().st_mode & 0o777 == 0o644, name
    assert not [p.name for p in (tmp_path / "run").iterdir() if p.name.endswith(".tmp")]


@pytest.mark.parametrize(("video", "words"), [("", "is a directory"), ("v.avi", "must end in")])
def test_a_bad_video_path_is_refused_before_the_run(tmp_path, capsys, video, words):
    out = tmp_path / "run"
    assert main(["empty", "--out", str(out), "--video", str(tmp_path / video), *SHORT]) == 2
    assert words in capsys.readouterr().err
    assert not (out / "results.json").exists()


def test_bundled_worlds_run_by_name_from_any_directory(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["--list-worlds"]) == 0
    listing = capsys.readouterr().out.splitlines()
    assert any(line.split()[0] == "u_trap" for line in listing)
    assert main(["empty", "--out", "by_name", *SHORT]) == 0
    assert json.loads(Path("by_name/results.json").read_text())["world"] == "empty"
    assert main(["--out", "default", *SHORT]) == 0  # the default world, found from here too
    capsys.readouterr()
    assert main(["u_trp", *SHORT]) == 2
    assert "did you mean 'u_trap'" in capsys.readouterr().err


def test_ctrl_c_while_rendering_stops_quietly_and_keeps_the_frames(tmp_path):
    run = tmp_path / "run"
    # Long enough that rendering cannot finish before the signal even on a loaded machine,
    # where the H.264 encoder's lookahead delays the first bytes on disk.
    assert main([str(_long_world(tmp_path, 120)), "--out", str(run), "--quiet"]) == 0
    video = run / "v.mp4"
    proc = subprocess.Popen(
        [sys.executable, "-m", "lfbullet.cli", "render", str(run), "--video", str(video)]
        + ["--workers", "2", "--size", "160x120", "--fps", "30"],
        env={**os.environ, "PYTHONPATH": str(REPO)},
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        preexec_fn=default_sigint,
    )
    deadline = time.monotonic() + 180
    while time.monotonic() < deadline and not any(
        p.stat().st_size > 0 for p in run.glob(".v.*.part.mp4")
    ):
        time.sleep(0.05)  # until the first frames are encoded
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=300)
    assert proc.returncode == 130, err.decode()
    assert b"Traceback" not in err and b"KeyboardInterrupt" not in err, err.decode()
    assert not list(run.glob(".*.part*")), "a stale temp file was left"
    report = json.loads((run / "video.json").read_text())
    assert report["interrupted"] is True and 0 < report["frames"] < 3600
    assert video.stat().st_size > 0
