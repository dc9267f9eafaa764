"""docs/extending.md's worked example runs as written and does what it says."""

from __future__ import annotations

import re
from pathlib import Path

from lfbullet.core.registry import _STACKS
from lfbullet.core.robot_model import EPUCK

DOC = Path(__file__).resolve().parents[2] / "docs" / "extending.md"


def test_the_worked_example_runs_and_stops_short_of_the_wall(tmp_path):
    blocks = re.findall(r"```python\n(.*?)```", DOC.read_text(encoding="utf-8"), re.S)
    assert len(blocks) == 3
    namespace = {"tmp_path": tmp_path}
    try:
        for block in blocks:
            exec(compile(block, str(DOC), "exec"), namespace)  # noqa: S102 (our own doc)
    finally:
        _STACKS.pop("cautious", None)  # registered by the doc: keep the registry as it was
    results = namespace["results"]
    assert (tmp_path / "run" / "results.json").is_file()
    assert sum(results["team"]["collisions"].values()) == 0
    # It stopped because of the wall: within a few cm of the stop distance from the wall's face
    # (0.8 m), measured from the ring's origin on the body rim.
    gap = 0.8 - namespace["x_stop"] - EPUCK.body_radius_m
    assert 0.06 < gap < 0.12 + 0.03
    assert results["robots"]["c1"]["path_length_m"] > 0.6
