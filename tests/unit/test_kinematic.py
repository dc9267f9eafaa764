"""The kinematic engine: closed-form motion, contact response, engine choice (no pybullet)."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from lfbullet.sim import contact
from lfbullet.sim.epuck import AXLE_M, BODY_RADIUS_M, MAX_WHEEL_ACCEL, WHEEL_RADIUS_M
from lfbullet.sim.factory import make_engine
from lfbullet.sim.kinematic import KinematicEngine
from lfbullet.world import WorldError, load_world
from tests.helpers import world

R, A = WHEEL_RADIUS_M, MAX_WHEEL_ACCEL


def _world(robots: str, engine: str = "kinematic", extra: str = "") -> str:
    return f"""
name: kin
sim: {{duration_s: 5, stop: duration, engine: {engine}}}
arena: {{size: [2.0, 2.0]}}
{extra}
robots:
{robots}
agents: {{probe: {{stack: test_constant_wheels, left: 4.0, right: 4.0}}}}
"""


def _drive(engine: KinematicEngine, left: float, right: float, ticks: int) -> None:
    for _ in range(ticks):
        engine.set_wheel_speeds(np.array([left]), np.array([right]))
        engine.step_control_period()


def _engine(robots: str = "  - {name: r, role: probe, pose: [0.0, 0.0, 0.5]}", extra: str = ""):
    return KinematicEngine(world(_world(robots, extra=extra)))


def test_straight_run_from_rest_matches_the_ramp_closed_form():
    """From rest, a wheel commanded w turns w (T - w / 2a) in T once it has ramped up at a."""
    engine = _engine()
    w, ticks = 5.0, 40
    _drive(engine, w, w, ticks)
    turned = w * (ticks * engine.control_dt - w / (2.0 * A))
    truth = engine.truth()
    assert truth.wheel_angles == pytest.approx(np.array([[turned, turned]]))
    assert truth.xy[0] == pytest.approx(R * turned * np.array([math.cos(0.5), math.sin(0.5)]))
    assert truth.yaw == pytest.approx([0.5])
    assert truth.velocity[0] == pytest.approx(R * w * np.array([math.cos(0.5), math.sin(0.5)]))


def test_turning_in_place_matches_the_closed_form():
    engine = _engine()
    w, ticks = 3.0, 10
    _drive(engine, -w, w, ticks)
    turned = w * (ticks * engine.control_dt - w / (2.0 * A))
    truth = engine.truth()
    assert truth.xy[0] == pytest.approx([0.0, 0.0], abs=1e-12)
    assert truth.yaw[0] == pytest.approx(0.5 + 2.0 * R * turned / AXLE_M)
    assert truth.yaw_rate == pytest.approx([2.0 * R * w / AXLE_M])


def test_constant_wheel_speeds_drive_a_circle_of_the_unicycle_radius():
    engine = _engine()
    left, right = 2.0, 4.0
    _drive(engine, left, right, 5)  # ramped up by now
    rho = 0.5 * AXLE_M * (right + left) / (right - left)
    start = engine.truth()
    centre = start.xy[0] + rho * np.array([-math.sin(start.yaw[0]), math.cos(start.yaw[0])])
    for _ in range(60):
        _drive(engine, left, right, 1)
        assert np.hypot(*(engine.truth().xy[0] - centre)) == pytest.approx(rho, abs=1e-12)


def test_a_robot_driven_into_a_wall_stops_at_it_and_its_encoders_count_only_the_drive():
    engine = _engine("  - {name: r, role: probe, pose: [0.8, 0.0, 0.0]}")
    wall_face = 1.0
    x = []
    for _ in range(60):
        _drive(engine, 6.0, 6.0, 1)
        x.append(engine.truth().xy[0, 0])
    assert max(x) <= wall_face - BODY_RADIUS_M  # never into the wall
    assert x[-1] == pytest.approx(wall_face - BODY_RADIUS_M - contact.SKIN_M, abs=1e-9)
    truth = engine.truth()
    assert R * truth.wheel_angles[0] == pytest.approx([x[-1] - 0.8] * 2)
    assert truth.velocity[0] == pytest.approx([0.0, 0.0])
    assert [(e.kind, e.other) for e in engine.new_contacts()] == [("wall", -1)]
    _drive(engine, 6.0, 6.0, 5)
    assert engine.new_contacts() == []  # still the same episode


def test_a_robot_pressed_against_a_wall_can_still_turn_away():
    engine = _engine("  - {name: r, role: probe, pose: [0.95, 0.0, 0.0]}")
    _drive(engine, 6.0, 6.0, 5)
    _drive(engine, 1.0, 6.0, 15)  # forward and left: the drive is blocked, the turn is not
    assert engine.truth().yaw[0] > 1.0


def test_robots_meeting_head_on_stop_apart():
    robots = """  - {name: a, role: probe, pose: [-0.2, 0.0, 0.0]}
  - {name: b, role: probe, pose: [0.2, 0.0, 3.141592653589793]}"""
    engine = _engine(robots)
    for _ in range(60):
        engine.set_wheel_speeds(np.array([5.0, 3.0]), np.array([5.0, 3.0]))
        engine.step_control_period()
        xy = engine.truth().xy
        assert np.hypot(*(xy[0] - xy[1])) >= 2.0 * BODY_RADIUS_M
    assert [(e.robot, e.kind, e.other) for e in engine.new_contacts()] == [(0, "robot", 1)]


def test_a_moving_obstacle_pushes_a_resting_robot_out_of_its_way():
    extra = """obstacles:
  - shape: box
    size: [0.1, 0.1]
    motion: {waypoints: [[-0.6, 0.0], [0.6, 0.0]], speed_mps: 0.1, mode: loop}"""
    engine = _engine("  - {name: r, role: probe, pose: [-0.3, 0.01, 0.0]}", extra)
    events = []
    for _ in range(100):
        _drive(engine, 0.0, 0.0, 1)
        events += engine.new_contacts()
        box = engine.moving_obstacle_positions()
        gap = contact.box_gaps(
            engine.truth().xy, BODY_RADIUS_M, box, np.array([[0.05, 0.05]]), np.zeros(1)
        )
        assert gap[0] >= 0.0
    assert [e.kind for e in events] == ["moving_obstacle"]
    assert engine.truth().xy[0, 0] > -0.1  # shoved along ahead of the box


def test_the_world_file_chooses_the_engine_and_a_kinematic_run_never_loads_pybullet():
    robots = "  - {name: r, role: probe, pose: [0.0, 0.0, 0.0]}"
    assert isinstance(make_engine(world(_world(robots))), KinematicEngine)
    script = (
        "import sys\n"
        "from tests.helpers import run_world, world\n"
        f"run_world(world({_world(robots)!r}))\n"
        "print('pybullet' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_a_removed_robot_is_neither_met_nor_seen_and_stays_put():
    robots = """  - {name: a, role: probe, pose: [-0.3, 0.0, 0.0]}
  - {name: b, role: probe, pose: [0.0, 0.0, 0.0]}"""
    engine = _engine(robots)
    engine.remove_robot(1)
    origin = np.array([[-0.3 + BODY_RADIUS_M + 0.001, 0.0]])
    seen = engine.cast_rays(
        origin, np.array([[1.0, 0.0]]), np.array([0.5]), np.zeros(1, int), engine.truth().xy
    )
    assert seen == pytest.approx([1.0])
    for _ in range(80):  # a drives straight through where b stands
        engine.set_wheel_speeds(np.array([6.0, 6.0]), np.array([6.0, 6.0]))
        engine.step_control_period()
        assert engine.new_contacts() == []
    truth = engine.truth()
    assert truth.xy[0, 0] > 0.1
    assert truth.xy[1] == pytest.approx([0.0, 0.0]) and truth.wheel_angles[1] == pytest.approx(
        [0.0, 0.0]
    )


def test_the_kinematic_engine_refuses_torque_drive_at_load_time(tmp_path):
    path = tmp_path / "torque.yaml"
    bundled = Path(__file__).resolve().parents[2] / "worlds" / "li_chen_2005_torque.yaml"
    text = bundled.read_text().replace(
        "stop: leader_at_goal}", "stop: leader_at_goal, engine: kinematic}"
    )
    path.write_text(text)
    with pytest.raises(WorldError, match=r"robots\[0\]\.drive: .*not supported by the kinematic"):
        load_world(path)
