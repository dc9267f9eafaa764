"""The run_world entry point end to end: results files, determinism, exit codes."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from lfbullet.cli import main
from lfbullet.results.document import TIMING_KEYS

REPO = Path(__file__).resolve().parents[2]


def _strip_timing(node):
    if isinstance(node, dict):
        return {k: _strip_timing(v) for k, v in node.items() if k not in TIMING_KEYS}
    if isinstance(node, list):
        return [_strip_timing(v) for v in node]
    return node


def test_default_world_reaches_goal_and_is_deterministic(tmp_path):
    docs = []
    for run in ("a", "b"):
        assert (
            main([str(REPO / "worlds/default.yaml"), "--out", str(tmp_path / run), "--quiet"]) == 0
        )
        docs.append(json.loads((tmp_path / run / "results.json").read_text()))
        assert (tmp_path / run / "trajectory.csv").stat().st_size > 0
        assert (tmp_path / run / "world.yaml").exists()
    first, second = docs
    assert _strip_timing(first) == _strip_timing(second)
    csv_a = (tmp_path / "a" / "trajectory.csv").read_text()
    assert csv_a == (tmp_path / "b" / "trajectory.csv").read_text()
    assert first["completed"] and not first["interrupted"]
    assert first["team"]["success"] is True
    assert first["team"]["collisions"]["obstacle"] == 0
    leader = first["robots"]["leader"]
    assert leader["reached_goal"] and leader["time_to_goal_s"] < 40
    assert "formation_error_m" not in leader  # keys that do not apply are omitted


def test_seed_changes_the_sensor_noise(tmp_path):
    out = {}
    for seed in (5, 6):
        assert (
            main(
                [
                    str(REPO / "worlds/default.yaml"),
                    "--seed",
                    str(seed),
                    "--duration",
                    "8",
                    "--out",
                    str(tmp_path / str(seed)),
                    "--quiet",
                ]
            )
            == 0
        )
        out[seed] = json.loads((tmp_path / str(seed) / "results.json").read_text())
    assert out[5]["seed"] == 5 and out[6]["seed"] == 6
    assert out[5]["robots"] != out[6]["robots"]


def test_bad_world_exits_2_with_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "name: x\narena: {size: [1, 1]}\nrobots: [{name: a, role: leader, pose: [0, 0]}]\n"
    )
    assert main([str(bad), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0
    assert f"{bad}: robots[0].pose" in err


def test_bad_duration_exits_2(tmp_path, capsys):
    code = main([str(REPO / "worlds/empty.yaml"), "--duration", "-3", "--out", str(tmp_path)])
    assert code == 2
    assert "--duration" in capsys.readouterr().err


def test_planner_override_without_planner_is_an_error(tmp_path, capsys):
    code = main([str(REPO / "worlds/empty.yaml"), "--planner", "dpso", "--out", str(tmp_path)])
    assert code == 2
    assert "--planner" in capsys.readouterr().err


@pytest.mark.parametrize("script", ["scripts/run_world.py"])
def test_script_runs_as_a_subprocess_without_traceback(tmp_path, script):
    missing = tmp_path / "nope.yaml"
    proc = subprocess.run(
        [sys.executable, str(REPO / script), str(missing)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1  # one line: no traceback, no library banner
    assert str(missing) in proc.stderr
