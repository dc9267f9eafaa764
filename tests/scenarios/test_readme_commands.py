"""Every command in the README's table of the papers' experiments runs, in its --quick mode.

The table is read from README.md itself, so a command added there is tested too: a study script
takes --quick (a smoke run of its whole pipeline in seconds) and --out; run_world.py takes
--duration and --out. Options the README shows in brackets are tried as well, and every file a
study's closing ``wrote ...`` line names must exist.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def _table_commands() -> list[list[str]]:
    text = (REPO / "README.md").read_text(encoding="utf-8")
    section = text.split("## The papers' experiments", 1)[1].split("\n## ", 1)[0]
    rows = [line for line in section.splitlines() if line.startswith("| ") and "scripts/" in line]
    commands = []
    for row in rows:
        for code in re.findall(r"`([^`]*scripts/[^`]*)`", row.split("|")[3]):
            optional = re.findall(r"\[([^\]]+)\]", code)
            base = re.sub(r"\s*\[[^\]]+\]", "", code).split()
            commands.append(base)
            commands.extend([*base, *opt.split()] for opt in optional)
    return commands


COMMANDS = _table_commands()


def test_the_readme_table_names_commands():
    assert len(COMMANDS) >= 5


@pytest.mark.parametrize("command", COMMANDS, ids=[" ".join(c) for c in COMMANDS])
def test_readme_command_runs_quickly(command, tmp_path):
    script = command[0]
    assert (REPO / script).is_file(), f"README names a missing script {script}"
    quick = ["--duration", "2"] if script.endswith("run_world.py") else ["--quick"]
    argv = [sys.executable, script, *command[1:], *quick, "--out", str(tmp_path / "out")]
    proc = subprocess.run(argv, cwd=REPO, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, f"{' '.join(command)}: {proc.stderr[-2000:]}"
    assert "Traceback" not in proc.stderr
    assert any((tmp_path / "out").iterdir())
    for line in proc.stdout.splitlines():  # a study's closing ``wrote a, b, c`` line
        if line.startswith("wrote "):
            named = line.removeprefix("wrote ").split(", ")
            missing = [p for p in named if not (REPO / p).is_file()]
            assert not missing, f"{' '.join(command)} says it wrote {missing}"
