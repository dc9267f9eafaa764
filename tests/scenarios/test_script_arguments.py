"""Every script's argument errors are one line and exit 2, through the one shared parser
(lfbullet.system.arguments.ArgumentParser), like a bad world file."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SCRIPTS = sorted((REPO / "scripts").glob("*.py"))


def test_every_script_uses_the_shared_parser():
    for script in SCRIPTS:
        text = script.read_text(encoding="utf-8")
        assert "argparse.ArgumentParser(" not in text, f"{script.name} builds its own parser"
        assert any(k in text for k in ("script_parser(", "ArgumentParser(", "lfbullet.cli")), (
            script.name
        )


@pytest.mark.parametrize("script", ["tune.py", "study_planners.py", "bench.py", "run_world.py"])
def test_a_bad_option_is_one_line_exit_2(script):
    proc = subprocess.run(
        [sys.executable, str(REPO / "scripts" / script), "--no-such-option"],
        env={**os.environ, "PYTHONPATH": str(REPO)},
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.strip().count("\n") == 0 and "usage:" not in proc.stderr, proc.stderr
    assert "--no-such-option" in proc.stderr
