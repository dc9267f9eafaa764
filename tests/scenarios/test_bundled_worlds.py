"""Every bundled world loads and runs its first second (a renamed key or stack breaks no world)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from lfbullet.results.document import build_results
from lfbullet.world import load_world
from tests.helpers import run_world

ROOT = Path(__file__).resolve().parents[2] / "worlds"
# Every world file, sub-folders (worlds/swarm/) included; tuned/ and tuning/ hold other files.
WORLDS = sorted(
    p for p in ROOT.rglob("*.yaml") if p.relative_to(ROOT).parts[0] not in ("tuned", "tuning")
)


def test_the_worlds_folder_is_found() -> None:
    assert len(WORLDS) >= 10


@pytest.mark.parametrize("path", WORLDS, ids=[p.relative_to(ROOT).stem for p in WORLDS])
def test_bundled_world_runs_its_first_second(path: Path) -> None:
    world = load_world(path)
    world = dataclasses.replace(world, sim=dataclasses.replace(world.sim, duration_s=1.0))
    result = run_world(world)
    doc = build_results(result, {})
    assert set(doc["robots"]) == {r.name for r in world.robots}
    assert result.trajectory.t[-1] == pytest.approx(1.0, abs=1.5 / world.sim.control_hz)
