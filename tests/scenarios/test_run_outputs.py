"""What a run writes and says in the cases users trip over: no goal, --gui without a display,
and world files inside or outside the repository."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from lfbullet.cli import main

REPO = Path(__file__).resolve().parents[2]

NO_GOAL = """
name: no_goal
sim: {duration_s: 0.5, stop: duration}
arena: {size: [1.0, 1.0]}
robots: [{name: w, role: wanderer, pose: [0.0, 0.0, 0.0]}]
agents: {wanderer: {stack: braitenberg}}
"""


def _results(out: Path) -> dict:
    return json.loads((out / "results.json").read_text())


def test_a_world_without_a_goal_writes_team_success_null(tmp_path):
    world = tmp_path / "no_goal.yaml"
    world.write_text(NO_GOAL)
    assert main([str(world), "--out", str(tmp_path / "r"), "--quiet"]) == 0
    team = _results(tmp_path / "r")["team"]
    assert "success" in team and team["success"] is None
    assert "time_to_goal_s" not in team


def test_world_file_is_recorded_relative_inside_the_repo_and_as_given_outside(tmp_path):
    inside = REPO / "worlds" / "empty.yaml"
    assert main([str(inside), "--out", str(tmp_path / "in"), "--quiet", "--duration", "0.2"]) == 0
    assert _results(tmp_path / "in")["parameters"]["world_file"] == "worlds/empty.yaml"
    outside = tmp_path / "copy.yaml"
    shutil.copy(inside, outside)
    assert main([str(outside), "--out", str(tmp_path / "out"), "--quiet", "--duration", "0.2"]) == 0
    assert _results(tmp_path / "out")["parameters"]["world_file"] == str(outside)


def test_gui_without_a_display_is_a_one_line_usage_error(tmp_path, capsys, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.setattr("sys.platform", "linux")
    out = tmp_path / "r"
    assert main([str(REPO / "worlds" / "empty.yaml"), "--gui", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert "--gui" in err and "drop --gui" in err and "\n" not in err
    assert not (out / "results.json").exists()
