"""The world's ``faults:`` block: each kind against a clean twin or a closed form, its errors,
its log in results.json and topdown.png, and that stacks meet faults only in their Observation."""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np
import pytest

from lfbullet.agents.base import Agent
from lfbullet.cli import main
from lfbullet.core.registry import register_stack
from lfbullet.core.rng import RngBank
from lfbullet.core.robot_model import EPUCK
from lfbullet.core.types import AgentOutput, Observation, WheelCommand
from lfbullet.render import style
from lfbullet.render.topdown import TopdownLayout, topdown
from lfbullet.simulation.agents_setup import build_agents
from lfbullet.simulation.loop import Simulation
from lfbullet.world import WorldError
from tests.helpers import run_ticks, world

PACKAGE = Path(__file__).resolve().parents[2] / "lfbullet"


@dataclass(frozen=True)
class ChatterParams:
    wheel: float = 0.0


@register_stack("test_chatter", ChatterParams, doc="test only: drive straight, broadcast, log")
class Chatter(Agent):
    """Drives both wheels at ``wheel`` rad/s, broadcasts its tick count, keeps what it saw."""

    def __init__(self, context, params) -> None:
        super().__init__(context, params)
        self.seen: list[Observation] = []

    def tick(self, obs: Observation) -> AgentOutput:
        self.seen.append(obs)
        w = self.params.wheel
        return AgentOutput(WheelCommand(w, w), broadcast={"n": len(self.seen)}, mode="chat")


def _world(faults: str = "", wheel: float = 0.0, sensors: str = "") -> str:
    return f"""
name: fault_injection
sim: {{duration_s: 30, stop: duration}}
arena: {{size: [3.0, 3.0]}}
robots:
  - {{name: a, role: probe, pose: [0.0, -0.3, 0.0]}}
  - {{name: b, role: probe, pose: [0.0, 0.0, 0.0]}}
agents: {{probe: {{stack: test_chatter, wheel: {wheel}}}}}
sensors:
  probe:
    ring: {{rays: 8, range_m: 0.5, noise_std: 0.0}}
{sensors}
faults: [{faults}]
"""


def _run(text: str, ticks: int) -> Simulation:
    sim = Simulation(world(text))
    run_ticks(sim, ticks)
    sim.close()
    return sim


def _seen(sim: Simulation, robot: int) -> list[Observation]:
    return sim.agents[robot].seen


def test_sensor_dropout_empties_the_field_inside_its_window_only():
    clean = _run(_world(), 60)
    dropout = "{kind: sensor_dropout, robot: a, sensor: ring, start_s: 1, end_s: 2}"
    faulty = _run(_world(dropout), 60)
    for c, f in zip(_seen(clean, 0), _seen(faulty, 0), strict=True):
        if 1.0 - 1e-9 <= f.t < 2.0 - 1e-9:
            assert f.ring is None
        else:
            np.testing.assert_array_equal(f.ring.ranges, c.ring.ranges)
    assert all(o.ring is not None for o in _seen(faulty, 1))  # b is untouched


def test_gps_dropout_is_the_gps_outage_of_the_sensor_suite():
    gps = "    gps: {rate_hz: 2.0, noise_std: 0.02%s}"
    outage = _run(_world(sensors=gps % ", outages: [[1.0, 3.0]]"), 100)
    dropout = _run(
        _world("{kind: sensor_dropout, sensor: gps, start_s: 1, end_s: 3}", sensors=gps % ""), 100
    )
    for robot in (0, 1):
        assert [o.gps for o in _seen(outage, robot)] == [o.gps for o in _seen(dropout, robot)]


def test_encoder_dropout_holds_the_last_counts_then_reads_on():
    clean = _run(_world(wheel=3.0), 60)
    faulty = _run(
        _world("{kind: sensor_dropout, robot: a, sensor: encoders, start_s: 1, end_s: 2}", 3.0),
        60,
    )
    c, f = _seen(clean, 0), _seen(faulty, 0)
    held = [o.encoders for o in f if 1.0 - 1e-9 <= o.t < 2.0 - 1e-9]
    assert len(set(held)) == 1 and held[0] == c[19].encoders  # the reading of t = 0.95 s
    assert f[-1].encoders == c[-1].encoders  # the wheels kept turning and counting


def test_radio_blackout_of_one_robot_silences_it_both_ways():
    sim = _run(_world("{kind: radio_blackout, robot: a, start_s: 1, end_s: 2}"), 60)
    for robot in (0, 1):
        for obs in _seen(sim, robot)[1:]:  # nothing is sent before the first tick
            inside = 1.0 - 1e-9 <= obs.t < 2.0 - 1e-9
            got = bool(obs.inbox)
            if robot == 0:
                assert got != inside  # a hears b except in the window
            else:  # b misses what a sent during the window (delivered one tick later)
                assert got != (1.05 - 1e-9 <= obs.t < 2.05 - 1e-9)


def _speeds(sim: Simulation) -> tuple[np.ndarray, np.ndarray]:
    pose = sim.recorder.trajectory().pose
    dt = sim.control_dt
    v = np.hypot(*np.diff(pose[:, :, :2], axis=0).transpose(2, 0, 1)) / dt
    omega = np.diff(np.unwrap(pose[:, :, 2], axis=0), axis=0) / dt
    return v, omega


def test_motor_failure_stops_the_robot_but_not_its_firmware():
    sim = _run(_world("{kind: motor_failure, robot: a, start_s: 1}", wheel=4.0), 60)
    v, _ = _speeds(sim)
    assert v[10:20, 0].mean() == pytest.approx(4.0 * EPUCK.wheel_radius_m, rel=0.05)
    assert v[30:, 0].mean() < 0.003 and v[30:, 1].mean() > 0.07  # (contact jitter only)
    assert len(_seen(sim, 0)) == 60


def test_stuck_wheel_turns_the_robot_about_it():
    stuck = "{kind: wheel_failure, robot: a, wheel: left, factor: 0.0, start_s: 0}"
    sim = _run(_world(stuck, wheel=4.0), 60)
    v, omega = _speeds(sim)
    r, b = EPUCK.wheel_radius_m, EPUCK.axle_m
    assert omega[20:, 0].mean() == pytest.approx(4.0 * r / b, rel=0.05)  # ω = r w / b
    assert v[20:, 0].mean() == pytest.approx(2.0 * r, rel=0.05)  # v = r w / 2
    assert abs(omega[20:, 1].mean()) < 0.05


def test_speed_limit_caps_the_wheels_at_a_share_of_top_speed():
    sim = _run(_world("{kind: speed_limit, factor: 0.5, start_s: 1}", wheel=6.0), 60)
    v, _ = _speeds(sim)
    top = EPUCK.max_wheel_speed * EPUCK.wheel_radius_m
    assert v[10:20].mean() == pytest.approx(6.0 * EPUCK.wheel_radius_m, rel=0.05)
    assert v[35:].mean() == pytest.approx(0.5 * top, rel=0.05)


def test_removed_robot_leaves_the_world_its_mates_sensors_and_the_radio():
    sim = _run(_world("{kind: robot_removed, robot: b, start_s: 1}"), 40)
    a_sees_b = [bool(np.any(o.ring.hits)) for o in _seen(sim, 0)]
    assert all(a_sees_b[:20]) and not any(a_sees_b[21:])
    assert len(_seen(sim, 1)) == 20  # b's firmware ran until it was removed
    assert all(not o.inbox for o in _seen(sim, 0)[21:])
    pose = sim.recorder.trajectory().pose[:, 1]
    assert np.ptp(pose[20:], axis=0).max() < 1e-9  # logged where it was removed
    assert sim.status["b"] == "removed"


def test_faults_are_logged_in_results_and_drawn_in_topdown(tmp_path):
    path = tmp_path / "w.yaml"
    path.write_text(
        _world(
            "{kind: motor_failure, robot: a, start_s: 1}, "
            "{kind: sensor_dropout, sensor: ring, start_s: 0.5, end_s: 1.0}",
            wheel=4.0,
        ).replace("duration_s: 30", "duration_s: 2")
    )
    assert main([str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    doc = json.loads((tmp_path / "out" / "results.json").read_text())
    assert doc["faults"] == [
        {"kind": "motor_failure", "start_s": 1.0, "robot": "a"},
        {"kind": "sensor_dropout", "start_s": 0.5, "end_s": 1.0, "sensor": "ring"},
    ]
    spec = world(path.read_text())
    sim = Simulation(spec)
    run_ticks(sim, 40)
    sim.close()
    traj = sim.recorder.trajectory()
    image = topdown(spec, traj)
    lay = TopdownLayout.fit(spec)
    u, v = lay.ipx(traj.pose[20, 0, :2])[0]
    patch = image[v - 12 : v + 12, u - 12 : u + 12].reshape(-1, 3)
    assert np.any(np.all(patch == style.FAULT, axis=1))


@pytest.mark.parametrize(
    ("fault", "where", "what"),
    [
        ("{kind: motor_failure, robot: c, start_s: 1}", "faults[0].robot", "no robot is named"),
        ("{kind: motor_failure, start_s: 3, end_s: 2}", "faults[0].end_s", "reversed"),
        ("{kind: meltdown, start_s: 1}", "faults[0].kind", "is not one of"),
        ("{kind: motor_failure, start_s: 31}", "faults[0].start_s", "after the run ends"),
        ("{kind: sensor_dropout, start_s: 1}", "faults[0].sensor", "needs sensor"),
        ("{kind: sensor_dropout, sensor: gps, start_s: 1}", "faults[0].sensor", "no gps fitted"),
        ("{kind: wheel_failure, wheel: left, start_s: 1}", "faults[0].factor", "needs factor"),
        ("{kind: radio_blackout, factor: 0.5, start_s: 1}", "faults[0].factor", "takes no"),
        ("{kind: robot_removed, start_s: 1, end_s: 2}", "faults[0].end_s", "does not come back"),
        ("{kind: speed_limit, factor: 1.5, start_s: 1}", "faults[0].factor", "at most 1"),
        ("{kind: motor_failure, start_s: 1, at: 2}", "faults[0].at", "unknown key"),
    ],
)
def test_bad_fault_entries_are_one_line_world_errors(fault, where, what):
    text = _world(fault, sensors="    gps: null")
    with pytest.raises(WorldError, match=re.escape(where) + ".*" + re.escape(what)) as info:
        world(text)
    assert "\n" not in str(info.value)


def test_bad_fault_entry_exits_2_with_one_line(tmp_path, capsys):
    path = tmp_path / "bad.yaml"
    path.write_text(_world("{kind: motor_failure, start_s: 3, end_s: 2}"))
    assert main([str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "faults[0].end_s" in err


def test_stacks_meet_faults_only_in_their_observation():
    """Context and params are those of the clean world; on-board code never names faults."""
    fault = "{kind: motor_failure, robot: a, start_s: 1}, {kind: radio_blackout, start_s: 2}"
    clean = build_agents(world(_world()), RngBank(0))
    faulty = build_agents(world(_world(fault)), RngBank(0))
    for c, f in zip(clean, faulty, strict=True):
        assert f.params == c.params
        for name in (x.name for x in fields(c.context) if x.name != "rng"):
            assert getattr(f.context, name) == getattr(c.context, name)
    on_board = ("agents", "control", "planning", "estimation")
    pattern = re.compile(r"\bfault(s|_checks|_log|Spec|Layer)?\b|FaultSpec|FaultLayer|\.faults\b")
    offenders = [
        p
        for part in on_board
        for p in (PACKAGE / part).rglob("*.py")
        if pattern.search(re.sub(r'""".*?"""|#.*', "", p.read_text(), flags=re.S))
    ]
    assert offenders == []
