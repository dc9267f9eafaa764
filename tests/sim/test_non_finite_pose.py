"""A pose that becomes NaN ends the run as a failure, and results.json stays valid JSON."""

from __future__ import annotations

import dataclasses
import json
import math

import pytest

from lfbullet.results.document import write_run
from lfbullet.simulation.loop import Simulation
from lfbullet.world import WorldError
from tests.helpers import world


def test_a_non_finite_pose_fails_the_run_and_results_hold_null(tmp_path):
    spec = world(
        """
name: blow_up
sim: {duration_s: 2, stop: duration}
arena: {size: [1.0, 1.0]}
robots: [{name: r, role: probe, pose: [0, 0, 0]}]
agents: {probe: {stack: test_constant_wheels, left: 1.0, right: 1.0}}
"""
    )
    agent = spec.agents["probe"]
    broken = dataclasses.replace(agent, params=dataclasses.replace(agent.params, left=math.nan))
    with pytest.raises(WorldError, match="finite"):  # a NaN built into the world is refused
        Simulation(dataclasses.replace(spec, agents={"probe": broken}))
    with Simulation(spec) as sim:  # so the NaN comes from the firmware at run time
        sim.agents[0].params = broken.params
        result = sim.run()
    assert result.stop_reason == "non_finite_pose"
    assert not result.completed
    assert result.sim_time_s < 0.5  # stopped at once, not after the full 2 s
    write_run(tmp_path, result, {})
    text = (tmp_path / "results.json").read_text(encoding="utf-8")
    document = json.loads(text, parse_constant=lambda c: pytest.fail(f"bare {c} in JSON"))
    assert document["completed"] is False
    assert document["robots"]["r"]["path_length_m"] is None
