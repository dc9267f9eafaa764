"""The plan-view ray caster agrees with pybullet's own ray test on a cluttered world."""

from __future__ import annotations

import numpy as np
import pybullet as pb

from lfbullet.sim.dynamic import PhysicsEngine
from lfbullet.sim.epuck import IR_HEIGHT_M
from tests.helpers import world

CLUTTER = world(
    """
name: clutter
arena: {size: [1.6, 1.2]}
obstacles:
  - {shape: box, center: [0.3, 0.2], size: [0.3, 0.05], yaw: 0.7}
  - {shape: box, center: [-0.4, -0.3], size: [0.1, 0.2], yaw: -0.2}
  - {shape: cylinder, center: [0.0, -0.3], radius: 0.07}
  - {shape: cylinder, center: [-0.5, 0.35], radius: 0.03, height: 0.02}
  - shape: cylinder
    radius: 0.04
    motion: {waypoints: [[0.5, -0.4], [0.5, 0.4]], speed_mps: 0.05}
robots:
  - {name: a, role: probe, pose: [0.0, 0.0, 0.3]}
  - {name: b, role: probe, pose: [-0.2, 0.25, -1.0]}
  - {name: c, role: probe, pose: [0.4, -0.15, 2.0]}
agents: {probe: {stack: test_constant_wheels}}
"""
)


def test_analytic_rays_match_pybullet_rays():
    engine = PhysicsEngine(CLUTTER)
    truth = engine.truth()
    rng = np.random.default_rng(4)
    owners = rng.integers(0, 3, 600)
    heading = rng.uniform(-np.pi, np.pi, 600)
    directions = np.column_stack([np.cos(heading), np.sin(heading)])
    origins = truth.xy[owners] + 0.038 * directions
    lengths = rng.uniform(0.05, 1.0, 600)
    ours = engine.cast_rays(origins, directions, lengths, owners, truth.xy)
    z = np.full((600, 1), IR_HEIGHT_M)
    starts = np.hstack([origins, z])
    ends = np.hstack([origins + lengths[:, None] * directions, z])
    theirs = np.array(
        [
            h[2] if h[0] >= 0 else 1.0
            for h in pb.rayTestBatch(starts.tolist(), ends.tolist(), physicsClientId=engine.client)
        ]
    )
    hit = theirs < 1.0
    assert 100 < hit.sum() < 550  # the sample exercises both outcomes
    # Bullet pads convex shapes with a collision margin of about a millimetre, so rays that
    # graze a shape can hit it there and miss it here; every other ray agrees to 1 mm.
    error = np.abs(ours - theirs) * lengths
    assert np.mean(error < 1e-3) > 0.98
    assert np.mean((ours < 1.0) == hit) > 0.98
    engine.close()
