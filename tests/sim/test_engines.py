"""Both engines: deterministic runs, and the same motion for the same wheel commands."""

from __future__ import annotations

import numpy as np
import pytest

from tests.helpers import run_world, world


def _text(engine: str, left: float, right: float, n: int) -> str:
    poses = [(-0.5 + 0.12 * i, 0.1 * (i % 3), float(i)) for i in range(n)]
    robots = "\n".join(
        f"  - {{name: r{i}, role: probe, pose: [{x:.2f}, {y:.2f}, {yaw:.1f}]}}"
        for i, (x, y, yaw) in enumerate(poses)
    )
    return f"""
name: engines
sim: {{duration_s: 4, stop: duration, engine: {engine}}}
arena: {{size: [1.6, 1.2]}}
obstacles:
  - {{shape: box, center: [0.3, 0.3], size: [0.2, 0.1], yaw: 0.4}}
robots:
{robots}
agents: {{probe: {{stack: test_constant_wheels, left: {left}, right: {right}}}}}
"""


@pytest.mark.parametrize("engine", ["dynamic", "kinematic"])
def test_runs_are_deterministic(engine):
    spec = world(_text(engine, 5.0, 3.0, 8))
    a, b = (run_world(spec).trajectory for _ in range(2))
    assert np.array_equal(a.pose, b.pose)
    assert a.contacts == b.contacts


def test_engines_agree_on_free_motion():
    """One robot on an arc, clear of everything: the kinematic engine's unicycle with the
    dynamic robot's motor limits ends within millimetres of pybullet's."""
    dynamic, kinematic = (
        run_world(world(_text(e, 4.0, 5.0, 1))).trajectory.pose[-1, 0]
        for e in ("dynamic", "kinematic")
    )
    assert np.hypot(*(dynamic[:2] - kinematic[:2])) < 0.002
    assert abs(dynamic[2] - kinematic[2]) < 0.005
