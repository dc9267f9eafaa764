"""Sensor faults against known geometry: GPS outages and noise, encoder slip, accel bias drift."""

from __future__ import annotations

import re

import numpy as np
import pytest

from lfbullet.simulation.loop import Simulation
from lfbullet.world import WorldError
from tests.helpers import run_ticks, world


def _world(left: float = 0.0, right: float = 0.0, sensors: str = "") -> str:
    return f"""
name: fault_test
sim: {{duration_s: 30, stop: duration}}
arena: {{size: [3.0, 3.0]}}
robots: [{{name: r, role: probe, pose: [-1.0, 0.0, 0.0]}}]
agents: {{probe: {{stack: test_constant_wheels, left: {left}, right: {right}}}}}
sensors:
  probe:
    ring: null
    ir: null
{sensors}
"""


def _seen(text: str, ticks: int):
    sim = Simulation(world(text))
    run_ticks(sim, ticks)
    sim.close()
    return sim.agents[0].seen


def test_gps_outage_drops_the_fixes_inside_the_window_and_keeps_the_noise():
    gps = "    gps: {rate_hz: 1.0, noise_std: 0.02%s}"
    clean = _seen(_world(sensors=gps % ""), 200)
    faulty = _seen(_world(sensors=gps % ", outages: [[3.0, 6.0]]"), 200)
    times = [round(o.gps.t, 6) for o in faulty if o.gps is not None]
    assert times == [0.0, 1.0, 2.0, 6.0, 7.0, 8.0, 9.0]
    # Outside the outage, the fixes (truth + noise) are exactly those of the clean run.
    clean_fixes = {round(o.gps.t, 6): o.gps for o in clean if o.gps is not None}
    for obs in faulty:
        if obs.gps is not None:
            assert obs.gps == clean_fixes[round(obs.gps.t, 6)]


def test_gps_noise_level_is_the_world_s():
    seen = _seen(_world(sensors="    gps: {rate_hz: 20.0, noise_std: 0.05}"), 400)
    fixes = np.array([(o.gps.x, o.gps.y) for o in seen if o.gps is not None])
    assert len(fixes) == 400
    errors = fixes - np.array([-1.0, 0.0])  # the robot stands still at its start pose
    assert np.abs(errors.mean(axis=0)).max() < 0.01
    assert errors.std(axis=0) == pytest.approx([0.05, 0.05], rel=0.15)


def test_encoder_slip_scales_one_wheel_s_ticks_during_its_window():
    slip = "    encoders: {slip: [{wheel: left, factor: 1.5, start_s: 1.0, end_s: 2.0}]}"
    seen = _seen(_world(left=3.0, right=3.0, sensors=slip), 60)
    ticks = np.array([(o.encoders.left_ticks, o.encoders.right_ticks) for o in seen])
    t = np.array([o.t for o in seen])
    step = np.diff(ticks, axis=0)  # step k: from reading k to k + 1, i.e. the tick starting t[k]
    during = (t[:-1] >= 1.0 - 1e-9) & (t[:-1] < 2.0 - 1e-9)
    before = t[:-1] < 1.0 - 1e-9
    after = t[:-1] >= 2.0 - 1e-9
    # Both wheels turn alike; only the counting of the left one is scaled, and only inside.
    assert step[during, 0].sum() == pytest.approx(1.5 * step[during, 1].sum(), rel=0.02)
    assert step[before, 0].sum() == pytest.approx(step[before, 1].sum(), abs=2)
    assert step[after, 0].sum() == pytest.approx(step[after, 1].sum(), abs=2)
    offset = ticks[-1, 0] - ticks[-1, 1]
    assert offset == pytest.approx(0.5 * step[during, 1].sum(), abs=3)


def test_accelerometer_bias_drifts_linearly_with_time():
    accel = "    accelerometer: {noise_std: 0.0, bias: [0.01, -0.02], bias_drift: [0.002, 0.001]}"
    seen = _seen(_world(sensors=accel), 200)
    t = np.array([o.t for o in seen[1:]])
    forward = np.array([o.accel.forward for o in seen[1:]])
    lateral = np.array([o.accel.lateral for o in seen[1:]])
    assert forward == pytest.approx(0.01 + 0.002 * t, abs=2e-3)
    assert lateral == pytest.approx(-0.02 + 0.001 * t, abs=2e-3)
    assert forward[-1] - forward[0] == pytest.approx(0.002 * (t[-1] - t[0]), abs=2e-3)


@pytest.mark.parametrize(
    ("sensors", "where"),
    [
        ("    gps: {outages: [[5.0, 4.0]]}", "sensors.probe.gps.outages[0][1]"),
        ("    gps: {outages: [[-1.0, 4.0]]}", "sensors.probe.gps.outages[0][0]"),
        (
            "    encoders: {slip: [{wheel: left, factor: -1.0, start_s: 0, end_s: 1}]}",
            "sensors.probe.encoders.slip[0].factor",
        ),
        (
            "    encoders: {slip: [{wheel: middle, factor: 1.0, start_s: 0, end_s: 1}]}",
            "sensors.probe.encoders.slip[0].wheel",
        ),
    ],
)
def test_bad_fault_options_are_world_errors(sensors, where):
    with pytest.raises(WorldError, match=re.escape(where)):
        world(_world(sensors=sensors))
