"""The study scripts outside the README's table of experiments, and how every study script
reports a bad world file: one line naming the file and field, exit 2, no traceback."""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def _run(*argv: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, *argv], cwd=REPO, capture_output=True, text=True, timeout=600
    )


def test_compare_engines_quick_writes_every_run(tmp_path):
    out = tmp_path / "engines.csv"
    proc = _run("scripts/compare_engines.py", "--quick", "--workers", "1", "--out", str(out))
    assert proc.returncode == 0, proc.stderr[-2000:]
    rows = list(csv.DictReader(out.open()))
    assert [r["world"] for r in rows] == ["static_simple", "static_simple"]  # leader, follower
    for r in rows:  # 2 s of the same commands: three runs within millimetres of each other
        for kind in ("kinematic", "nudged"):
            assert abs(float(r[f"path_{kind}_m"]) - float(r["path_dynamic_m"])) < 0.01
    assert out.with_suffix(".md").is_file()


@pytest.mark.parametrize("script", ["scripts/study_tracking.py", "scripts/study_localization.py"])
def test_a_broken_world_file_is_one_line_and_exit_2(script, tmp_path):
    world = tmp_path / "broken.yaml"
    world.write_text("name: broken\nsim: {duration_s: 5}\n", encoding="utf-8")  # no arena
    proc = _run(script, str(world), "--quick", "--out", str(tmp_path / "out"))
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and str(world) in lines[0] and "arena" in lines[0], lines


def test_study_planners_refuses_an_unknown_world(tmp_path):
    proc = _run("scripts/study_planners.py", "--worlds", "static_simple,nowhere", "--quick",
                "--out", str(tmp_path))  # fmt: skip
    assert proc.returncode == 2
    assert "nowhere" in proc.stderr and "Traceback" not in proc.stderr
