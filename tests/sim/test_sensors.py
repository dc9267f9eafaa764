"""Sensors against known geometry: ring and IR ranges, encoder ticks, GPS, accelerometer."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lfbullet.core.rng import NormalBlocks, RngBank
from lfbullet.sim.dynamic import TruthState
from lfbullet.sim.sensors import RAY_ORIGIN_M, Sensors
from lfbullet.simulation.loop import Simulation
from tests.helpers import run_ticks, world


def _wall_world(gap_m: float, left: float = 0.0, right: float = 0.0, noise: float = 0.005) -> str:
    # Arena 1 m wide: the east wall's inner face is at x = 0.5. Robot faces east.
    x = 0.5 - gap_m - RAY_ORIGIN_M
    return f"""
name: wall_test
sim: {{duration_s: 10, stop: duration}}
arena: {{size: [1.0, 1.0]}}
robots: [{{name: r, role: probe, pose: [{x}, 0.0, 0.0]}}]
agents: {{probe: {{stack: test_constant_wheels, left: {left}, right: {right}}}}}
sensors:
  probe:
    ring: {{rays: 8, range_m: 0.5, noise_std: {noise}}}
    gps: {{rate_hz: 1.0, noise_std: 0.01}}
"""


def test_ring_reads_wall_at_twelve_centimetres():
    sim = Simulation(world(_wall_world(0.12)))
    run_ticks(sim, 20)
    agent = sim.agents[0]
    forward = [o.ring.ranges[4] for o in agent.seen]  # rays from -pi: index 4 is yaw 0
    assert agent.seen[0].ring.angles[4] == pytest.approx(0.0)
    assert np.mean(forward) == pytest.approx(0.12, abs=0.003)
    assert np.std(forward) == pytest.approx(0.005, rel=0.5)
    # Rays pointing away see nothing within 0.5 m... except the west wall, 0.5+0.12+... away.
    backward = agent.seen[-1].ring
    assert not backward.hits[0] and backward.ranges[0] == 0.5
    sim.close()


def test_ir_front_sensors_see_close_wall_and_back_sensors_do_not():
    sim = Simulation(world(_wall_world(0.03, noise=0.0)))
    run_ticks(sim, 2)
    ir = sim.agents[0].seen[-1].ir
    # ps0 (-17.2°) and ps7 (+17.1°) face the wall from the rim, slanted by their yaw.
    for k in (0, 7):
        slant = math.cos(ir.angles[k])
        expected = (0.03 + RAY_ORIGIN_M * (1.0 - slant)) / slant
        assert ir.hits[k]
        assert ir.ranges[k] == pytest.approx(expected, abs=0.006)  # IR noise σ = 2 mm
    for k in (2, 3, 4, 5):
        assert not ir.hits[k]
    sim.close()


def test_encoder_ticks_after_one_wheel_revolution_equal_resolution():
    sim = Simulation(world(_wall_world(0.3, left=1.0, right=1.0)))
    start = sim._truth.wheel_angles.copy()
    ticks = 0
    while (sim._truth.wheel_angles[0, 0] - start[0, 0]) < 2 * math.pi:
        sim.step()
        ticks += 1
        assert ticks < 200
    sim.step()  # the observation of this tick reads the angle reached above
    reading = sim.agents[0].seen[-1].encoders
    turned = sim.agents[0].seen[-1]
    assert turned is not None
    # At 1 rad/s and 20 Hz one tick turns 0.05 rad = 8 ticks: one revolution reads 1000..1008.
    assert 1000 <= reading.left_ticks <= 1008
    assert 1000 <= reading.right_ticks <= 1008
    assert reading.ticks_per_rev == 1000
    sim.close()


def test_gps_arrives_once_a_second_with_its_noise():
    sim = Simulation(world(_wall_world(0.3)))
    run_ticks(sim, 200)  # 10 s at 20 Hz
    seen = sim.agents[0].seen
    fixes = [o.gps for o in seen if o.gps is not None]
    assert [round(f.t, 6) for f in fixes] == [float(k) for k in range(10)]
    truth_x = 0.5 - 0.3 - RAY_ORIGIN_M
    errors = np.array([f.x - truth_x for f in fixes])
    assert np.all(np.abs(errors) < 0.04)
    assert np.std(errors) > 0.002
    sim.close()


def test_accelerometer_reads_bias_when_standing_still():
    text = _wall_world(0.3).replace(
        "gps: {rate_hz: 1.0, noise_std: 0.01}",
        "accelerometer: {noise_std: 0.001, bias: [0.02, -0.01]}",
    )
    sim = Simulation(world(text))
    run_ticks(sim, 40)
    forward = np.array([o.accel.forward for o in sim.agents[0].seen[1:]])
    lateral = np.array([o.accel.lateral for o in sim.agents[0].seen[1:]])
    assert np.mean(forward) == pytest.approx(0.02, abs=0.002)
    assert np.mean(lateral) == pytest.approx(-0.01, abs=0.002)
    sim.close()


def test_accelerometer_sees_forward_acceleration_from_rest():
    sim = Simulation(world(_wall_world(0.4, left=4.0, right=4.0)))
    run_ticks(sim, 3)
    first_moving = sim.agents[0].seen[1].accel.forward
    assert first_moving > 0.5  # 0.08 m/s reached within one 50 ms tick
    sim.close()


class _OpenSpace:
    """An engine stand-in where every ray hits something halfway along (so range noise shows)."""

    def __init__(self, n_robots: int) -> None:
        self.n_robots = n_robots

    def cast_rays(self, starts, directions, lengths, owners, robot_xy, headings=None):
        return np.full(len(lengths), 0.5)


def _noise_seen_by(
    robots: list[tuple[str, float]], who: str = "a", ticks: int = 30
) -> dict[str, np.ndarray]:
    """Robot ``who``'s ring, IR, accelerometer and GPS readings over ``ticks`` at a fixed pose."""
    lines = "\n".join(f"  - {{name: {n}, role: probe, pose: [{x}, 0.0, 0.0]}}" for n, x in robots)
    spec = world(
        f"""
name: streams
seed: 7
sim: {{stop: duration}}
arena: {{size: [4.0, 1.0]}}
robots:
{lines}
agents: {{probe: {{stack: test_constant_wheels}}}}
sensors: {{probe: {{gps: {{rate_hz: 20.0, noise_std: 0.01}}}}}}
"""
    )
    n = len(robots)
    truth = TruthState(
        np.zeros((n, 2)), np.zeros(n), np.zeros((n, 2)), np.zeros(n), np.zeros((n, 2))
    )
    sensors = Sensors(spec, _OpenSpace(n), RngBank(spec.seed))
    a = [name for name, _ in robots].index(who)
    frames = [sensors.read(truth, k / 20.0) for k in range(ticks)]
    return {
        "ring": np.array([f.ring[a].ranges for f in frames]),
        "ir": np.array([f.ir[a].ranges for f in frames]),
        "accel": np.array([[f.accel[a].forward, f.accel[a].lateral] for f in frames]),
        "gps": np.array([[f.gps[a].x, f.gps[a].y] for f in frames]),
    }


def test_adding_or_reordering_robots_leaves_another_robots_noise_unchanged():
    alone = _noise_seen_by([("a", 0.0), ("b", 1.0)])
    crowded = _noise_seen_by([("c", -1.0), ("b", 1.0), ("a", 0.0)])
    for sensor, readings in alone.items():
        assert np.std(readings) > 0.0, sensor  # the readings are noisy...
        np.testing.assert_array_equal(readings, crowded[sensor], err_msg=sensor)  # ...identically
    # b's streams are not a's: the same seed gives different robots different noise.
    seen_by_b = _noise_seen_by([("a", 0.0), ("b", 1.0)], who="b")
    assert not np.array_equal(alone["gps"], seen_by_b["gps"])


@pytest.mark.parametrize("widths", [[3, 1], [2] * 70])  # interleaved; stacked (many equal)
def test_noise_blocks_equal_drawing_tick_by_tick(widths):
    seeds = range(1, len(widths) + 1)
    blocks = NormalBlocks([np.random.default_rng(s) for s in seeds], widths, block=4)
    direct = [np.random.default_rng(s) for s in seeds]
    for _ in range(10):  # crosses two block refills
        expected = np.concatenate(
            [g.standard_normal(w) for g, w in zip(direct, widths, strict=True)]
        )
        np.testing.assert_array_equal(blocks.next(), expected)


@pytest.mark.parametrize("skips", [(1,), (2, 3), (9,), (0, 1, 6)])
def test_skipped_noise_ticks_are_the_ticks_drawn_and_thrown_away(skips):
    """Skipping k ticks (the array path does not read the accelerometer) leaves the stream
    where k draws would have: the next draws are the same, within a block and across refills."""
    widths = [3, 1]
    blocks = NormalBlocks([np.random.default_rng(s) for s in (1, 2)], widths, block=4)
    direct = NormalBlocks([np.random.default_rng(s) for s in (1, 2)], widths, block=4)
    for k in skips:
        for _ in range(k):
            blocks.skip()
            direct.next()
        np.testing.assert_array_equal(blocks.next(), direct.next())
