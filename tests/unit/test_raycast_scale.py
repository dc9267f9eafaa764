"""The ray caster's k-d tree candidate search gives exactly the dense search's answer."""

from __future__ import annotations

import numpy as np

from lfbullet.sim import raycast


def test_tree_candidates_cast_the_same_rays_as_the_dense_test(monkeypatch):
    rng = np.random.default_rng(7)
    robots = rng.uniform(-3.0, 3.0, (300, 2))
    circles = raycast.Circles(
        np.vstack([rng.uniform(-3, 3, (50, 2)), robots]),
        np.concatenate([rng.uniform(0.02, 0.2, 50), np.full(300, 0.037)]),
    )
    boxes = raycast.Boxes(
        rng.uniform(-3, 3, (40, 2)), rng.uniform(0.02, 0.3, (40, 2)), rng.uniform(-3, 3, 40)
    )
    owners = np.repeat(np.arange(300), 16)[rng.permutation(4800)]
    heading = rng.uniform(-np.pi, np.pi, len(owners))
    directions = np.column_stack([np.cos(heading), np.sin(heading)])
    origins = robots[owners] + 0.038 * directions
    lengths = rng.uniform(0.05, 0.6, len(owners))
    args = (origins, directions, lengths, owners, robots, circles, boxes)
    tree = raycast.cast(*args)
    monkeypatch.setattr(raycast, "_DENSE_PAIRS", 10**9)
    dense = raycast.cast(*args)
    assert 200 < (dense < 1.0).sum() < 4700  # both outcomes occur
    assert np.array_equal(tree, dense)
