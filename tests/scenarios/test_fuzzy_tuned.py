"""A world loads a tuned controller file (worlds/tuned/ format) and runs with it."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from lfbullet.control.fuzzy import FuzzyConfig
from lfbullet.metrics.step_response import slot_responses
from lfbullet.simulation.loop import Simulation
from lfbullet.world.errors import WorldError
from lfbullet.world.load import world_from_data
from lfbullet.world.tuned_files import load_tuned, save_tuned

ROOT = Path(__file__).resolve().parents[2]


def follower_world(tmp_path: Path, **follower: object) -> dict:
    data = yaml.safe_load((ROOT / "worlds" / "step_follower.yaml").read_text())
    data["sim"]["duration_s"] = 3.0
    data["agents"]["follower"].update(follower)
    return data


def test_world_with_a_tuned_fuzzy_file_runs_and_closes_the_step(tmp_path):
    vector = FuzzyConfig().vector()
    vector[[0, 1, 2, 4, 5, 6]] *= 0.6  # a narrower e_d layout: a different, valid controller
    path = save_tuned(tmp_path / "tuned.yaml", FuzzyConfig(params=tuple(vector)), {"note": 1})
    assert load_tuned(str(path)).params == pytest.approx(tuple(vector), abs=1e-6)
    world = world_from_data(follower_world(tmp_path, controller="fuzzy", tuned_file=str(path)))
    sim = Simulation(world)
    follower = sim.agents[1]
    np.testing.assert_allclose(follower.controller.points.ravel(), vector, atol=1e-6)
    result = sim.run()
    sim.close()
    traj = result.trajectory
    errors = slot_responses(traj.t, traj.pose[:, 0], traj.pose[:, 1], (-0.15, 0.0))
    start = math.hypot(errors["x"][1][0], errors["y"][1][0])
    end = math.hypot(errors["x"][1][-1], errors["y"][1][-1])
    assert end < 0.5 * start


def test_tuned_file_errors_are_load_errors(tmp_path):
    with pytest.raises(WorldError, match="tuned_file"):
        world_from_data(follower_world(tmp_path, controller="fuzzy", tuned_file="nope.yaml"))
    gains = tmp_path / "gains.yaml"
    gains.write_text("controller: proportional\ngains: {k_d: 2.0, k_theta: 3.0}\n")
    with pytest.raises(WorldError, match="does not hold a fuzzy"):
        world_from_data(follower_world(tmp_path, controller="fuzzy", tuned_file=str(gains)))


@pytest.mark.parametrize("name", ["fuzzy_follower", "fuzzy_leader", "proportional_follower"])
def test_bundled_tuned_files_load(name):
    config = load_tuned(f"worlds/tuned/{name}.yaml")
    assert isinstance(config, FuzzyConfig) == name.startswith("fuzzy")
