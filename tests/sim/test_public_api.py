"""The public API: lfbullet.load_world / Simulation / run, and the package version."""

from __future__ import annotations

import json
import re
from pathlib import Path

import lfbullet
from lfbullet.simulation.loop import Simulation

REPO = Path(__file__).resolve().parents[2]
WORLD = """
name: api_run
seed: 3
sim: {duration_s: 1.0, stop: duration}
arena: {size: [1.0, 1.0]}
robots: [{name: w, role: wanderer, pose: [0.0, 0.0, 0.0]}]
"""


def test_run_writes_and_returns_the_results_document(tmp_path):
    path = tmp_path / "w.yaml"
    path.write_text(WORLD)
    world = lfbullet.load_world(path)
    document = lfbullet.run(world, seed=5, out=tmp_path / "out")
    assert document["seed"] == 5 and document["sim_time_s"] == 1.0
    assert json.loads((tmp_path / "out" / "results.json").read_text()) == document
    again = lfbullet.run(path, seed=5)  # a path works too, and nothing is written without out
    same = {k: v for k, v in again.items() if k not in ("wall_time_s", "real_time_factor")}
    assert same == {k: v for k, v in document.items() if k in same}
    assert lfbullet.Simulation is Simulation


def test_version_matches_pyproject():
    text = (REPO / "pyproject.toml").read_text()  # tomllib needs Python 3.11; we support 3.10
    assert re.search(r'^version = "(.+)"$', text, re.M).group(1) == lfbullet.__version__
