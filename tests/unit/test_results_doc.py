"""docs/results.md against what a run writes: every stop reason and every key of results.json."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import pytest

from lfbullet.results.runner import run
from lfbullet.simulation.outcome import STOP_REASONS
from lfbullet.system.files import WORLDS_DIR
from lfbullet.world import load_world

DOC = (Path(__file__).resolve().parents[2] / "docs" / "results.md").read_text(encoding="utf-8")
# Every identifier inside backticks (`team.success`, `robots.<name>.reached_goal`, ...).
DOCUMENTED = {w for code in re.findall(r"`([^`]+)`", DOC) for w in re.findall(r"[a-z_0-9]+", code)}


def _keys(value: object, names: set[str]) -> set[str]:
    """Every key at any depth of a results document, robot names left out."""
    found = set()
    if isinstance(value, dict):
        for key, item in value.items():
            if key not in names:
                found.add(key)
            found |= _keys(item, names)
    elif isinstance(value, list):
        for item in value:
            found |= _keys(item, names)
    return found


def test_every_stop_reason_is_documented():
    assert [r for r in STOP_REASONS if r not in DOCUMENTED] == []


@pytest.mark.parametrize(
    "world", ["default", "hybrid_formation_leader_failure", "swarm_flocking", "swarm/mataric_n3"]
)
def test_every_key_a_run_writes_is_documented(world):
    spec = load_world(WORLDS_DIR / f"{world}.yaml")
    spec = dataclasses.replace(spec, sim=dataclasses.replace(spec.sim, duration_s=1.0))
    document = run(spec)
    teams = spec.formation.teams if spec.formation else ()
    names = {r.name for r in spec.robots} | {team.name for team in teams}
    assert sorted(_keys(document, names) - DOCUMENTED) == []
