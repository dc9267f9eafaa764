"""The installed layout: a wheel puts urdf/ and worlds/ inside the package (setup.py maps them
there), and lfbullet must then find its robot and its bundled worlds from any directory.

CI builds the real wheel and runs it from a fresh venv (.ci/run); this test checks the same
layout quickly, by copying the package with its data folders where a wheel would put them.
"""

from __future__ import annotations

import json
import os
import runpy
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def test_setup_maps_every_data_folder_into_the_package():
    setup = runpy.run_path(str(REPO / "setup.py"), run_name="not_main")  # no setup() call
    mapped = setup["data_packages"]()
    folders = {
        d.relative_to(REPO).as_posix()
        for top in ("urdf", "worlds")
        for d in [REPO / top, *(REPO / top).rglob("*")]
        if d.is_dir() and d.name != "__pycache__"
    }
    assert set(mapped.values()) == folders
    assert mapped["lfbullet.worlds"] == "worlds" and mapped["lfbullet.urdf"] == "urdf"


def test_a_package_carrying_its_data_runs_bundled_worlds_from_anywhere(tmp_path):
    site = tmp_path / "site"
    shutil.copytree(
        REPO / "lfbullet", site / "lfbullet", ignore=shutil.ignore_patterns("__pycache__")
    )
    for folder in ("urdf", "worlds"):
        shutil.copytree(REPO / folder, site / "lfbullet" / folder)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    env = {**os.environ, "PYTHONPATH": str(site)}

    def cli(*args: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run(
            [sys.executable, "-m", "lfbullet.cli", *args],
            cwd=elsewhere,
            env=env,
            capture_output=True,
            text=True,
            timeout=120,
        )

    listing = cli("--list-worlds")
    assert listing.returncode == 0 and "u_trap" in listing.stdout
    run = cli("u_trap", "--duration", "0.5", "--quiet", "--out", "run")
    assert run.returncode == 0, run.stderr
    results = json.loads((elsewhere / "run" / "results.json").read_text())
    assert (
        results["world"] == "u_trap" and results["parameters"]["world_file"] == "worlds/u_trap.yaml"
    )
