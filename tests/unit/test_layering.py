"""House rules checked on the source: layering of pybullet and cv2, no global random state."""

from __future__ import annotations

import re
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / "lfbullet"


def _sources():
    return [(p, p.read_text()) for p in PACKAGE.rglob("*.py")]


def test_only_sim_imports_pybullet():
    offenders = [
        p
        for p, text in _sources()
        if re.search(r"^\s*(import|from) pybullet", text, re.M) and "sim" not in p.parts
    ]
    assert offenders == []


def test_only_render_imports_cv2():
    offenders = [
        p
        for p, text in _sources()
        if re.search(r"^\s*(import|from) cv2", text, re.M) and "render" not in p.parts
    ]
    assert offenders == []


def test_no_global_random_state():
    pattern = re.compile(
        r"np\.random\.(seed|rand|randn|randint|random|uniform|normal|choice)\(|"
        r"^\s*import random\b",
        re.M,
    )
    assert [p for p, text in _sources() if pattern.search(text)] == []


def test_observation_holds_no_ground_truth():
    from dataclasses import fields

    from lfbullet.types import Observation

    names = {f.name for f in fields(Observation)}
    assert not names & {"pose", "truth", "xy", "yaw", "position", "velocity"}


def test_on_board_code_never_imports_the_simulator():
    on_board = ("agents", "control", "planning", "estimation", "world")
    offenders = [
        p
        for p, text in _sources()
        if p.relative_to(PACKAGE).parts[0] in on_board
        and re.search(r"^\s*(from|import) lfbullet\.(sim|simulation)\b", text, re.M)
    ]
    assert offenders == []
