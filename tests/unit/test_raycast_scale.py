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


def test_candidate_culling_never_drops_a_hit():
    """Against every ray tested on every shape (no culling at all), the same fractions."""
    rng = np.random.default_rng(11)
    robots = rng.uniform(-1.0, 1.0, (40, 2))
    circles = raycast.Circles(
        np.vstack([rng.uniform(-1, 1, (15, 2)), robots]),
        np.concatenate([rng.uniform(0.02, 0.2, 15), np.full(40, 0.037)]),
    )
    boxes = raycast.Boxes(
        rng.uniform(-1, 1, (10, 2)), rng.uniform(0.02, 0.3, (10, 2)), rng.uniform(-3, 3, 10)
    )
    owners = rng.integers(0, 40, 2000)
    heading = rng.uniform(-np.pi, np.pi, 2000)
    directions = np.column_stack([np.cos(heading), np.sin(heading)])
    origins = robots[owners] + 0.038 * directions
    lengths = rng.uniform(0.05, 0.8, 2000)
    ours = raycast.cast(origins, directions, lengths, owners, robots, circles, boxes)
    ray, shape = np.meshgrid(np.arange(2000), np.arange(len(circles.radii)), indexing="ij")
    ray, shape = ray.ravel(), shape.ravel()
    t = raycast.ray_circles(
        origins[ray], directions[ray], circles.centres[shape], circles.radii[shape]
    )
    best = np.full(2000, np.inf)
    np.minimum.at(best, ray, t)
    ray, shape = np.meshgrid(np.arange(2000), np.arange(10), indexing="ij")
    ray, shape = ray.ravel(), shape.ravel()
    t = raycast.ray_boxes(
        origins[ray], directions[ray], boxes.centres[shape], boxes.half[shape], boxes.yaw[shape]
    )
    np.minimum.at(best, ray, t)
    assert 300 < np.isfinite(best).sum() < 1900
    assert np.array_equal(ours, np.minimum(best / lengths, 1.0))
