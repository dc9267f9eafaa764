"""The ray caster's k-d tree candidate search gives exactly the dense search's answer."""

from __future__ import annotations

import numpy as np
import pytest

from lfbullet.sim import ray_fans, raycast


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


def _brute_force(origins, directions, lengths, circles, boxes):
    """Every ray against every circle and box: the fractions with no culling at all."""
    m = len(origins)
    best = np.full(m, np.inf)
    for shapes, solve in (
        (
            len(circles.radii),
            lambda r, s: raycast.ray_circles(
                origins[r], directions[r], circles.centres[s], circles.radii[s]
            ),
        ),
        (
            len(boxes.yaw),
            lambda r, s: raycast.ray_boxes(
                origins[r], directions[r], boxes.centres[s], boxes.half[s], boxes.yaw[s]
            ),
        ),
    ):
        ray, shape = np.meshgrid(np.arange(m), np.arange(shapes), indexing="ij")
        np.minimum.at(best, ray.ravel(), solve(ray.ravel(), shape.ravel()))
    return np.minimum(best / lengths, 1.0)


@pytest.mark.parametrize(
    "search", ["tree", "dense", "every pair", "binned", "headings given", "binned, given"]
)
def test_robots_as_near_pairs_see_what_every_ray_against_every_robot_sees(search, monkeypatch):
    """Robots given as ``robot_radius`` (near pairs, rays picked by heading; or for few rays
    every pair) see exactly what they see as one more set of circles tested against every
    ray, on crowded 16-ray rings (touching robots, a robot inside an obstacle, two robots on
    the same spot, rays whose window wraps round +-pi); the rings' rays found by arithmetic
    (an even fan) or binned by heading, from headings the cast works out or is given."""
    if search == "dense":
        monkeypatch.setattr(raycast, "_DENSE_PAIRS", 10**9)
    if search == "every pair":
        monkeypatch.setattr(raycast, "_ALL_PAIRS", 10**9)
    fans = []

    def fan_of(headings, owners, n):
        fans.append(ray_fans.fan_of(headings, owners, n))
        if "binned" in search:
            fans[-1] = ray_fans.HeadingFan(headings, owners, n)
        return fans[-1]

    monkeypatch.setattr(raycast, "fan_of", fan_of)
    rng = np.random.default_rng(3)
    robots = rng.uniform(-1.2, 1.2, (150, 2))
    robots[1] = robots[0] + [0.074, 0.0]  # touching
    robots[3] = robots[2]  # the same spot
    robots[5] = robots[4] + [-0.3, 1e-9]  # right behind: bearings near +-pi
    obstacles = raycast.Circles(
        np.vstack([rng.uniform(-1.2, 1.2, (12, 2)), robots[6:7]]),
        np.concatenate([rng.uniform(0.02, 0.2, 12), [0.1]]),  # robot 6 stands inside one
    )
    boxes = raycast.Boxes(
        rng.uniform(-1.2, 1.2, (6, 2)), rng.uniform(0.02, 0.3, (6, 2)), rng.uniform(-3, 3, 6)
    )
    owners = np.repeat(np.arange(150), 16)
    yaw = rng.uniform(-np.pi, np.pi, 150)
    ring = np.linspace(-np.pi, np.pi, 16, endpoint=False)
    heading = yaw[owners] + np.tile(ring, 150)
    directions = np.column_stack([np.cos(heading), np.sin(heading)])
    origins = robots[owners] + 0.038 * directions
    lengths = np.repeat(rng.uniform(0.1, 0.7, 150), 16)
    given = {"headings": yaw[owners] + np.tile(ring, 150)} if "given" in search else {}
    ours = raycast.cast(
        origins, directions, lengths, owners, robots, obstacles, boxes, 0.037, **given
    )
    if search in ("tree", "dense", "headings given"):
        assert isinstance(fans[0], ray_fans.EvenFan)
    every = raycast.Circles(
        np.vstack([obstacles.centres, robots]),
        np.concatenate([obstacles.radii, np.full(150, 0.037)]),
    )
    expected = _brute_force(origins, directions, lengths, every, boxes)
    assert 300 < (expected < 1.0).sum() < 2000  # both outcomes occur
    assert (expected[owners == 0] < 1.0).any()  # robot 0 sees the robot touching it
    assert np.array_equal(ours, expected)


def test_kept_close_pairs_are_the_pairs_a_query_of_their_own_gives():
    """The tree of the robots keeps the widest ask's pairs and filters them for smaller ones:
    each ask (in any order, points on a grid so many pairs sit at exactly the cutoff) gets
    the set of pairs a k-d tree query of that distance gives; new points are queried anew."""
    from scipy.spatial import cKDTree

    rng = np.random.default_rng(5)
    trees = raycast.PointTree()
    for _ in range(30):
        xy = np.round(rng.uniform(0.0, 3.0, (300, 2)) * 20.0) / 20.0
        for cutoff in rng.choice([0.05, 0.1, 0.15, 0.3, float(np.hypot(0.05, 0.1))], 4):
            a, b = trees.pairs(xy, float(cutoff))
            assert (a < b).all()
            got = set(zip(a.tolist(), b.tolist(), strict=True))
            assert got == cKDTree(xy).query_pairs(float(cutoff))


def test_only_every_robots_even_ring_is_an_even_fan():
    ring = np.linspace(-np.pi, np.pi, 8, endpoint=False)
    yaw = np.random.default_rng(2).uniform(-np.pi, np.pi, 5)
    owners = np.repeat(np.arange(5), 8)
    headings = (yaw[:, None] + ring).ravel()
    wrapped = headings - ray_fans.TURN * np.floor((headings + np.pi) / ray_fans.TURN)
    assert isinstance(ray_fans.fan_of(wrapped, owners, 5), ray_fans.EvenFan)
    uneven = wrapped.copy()
    uneven[11] += 1e-6  # one ray off its place
    assert isinstance(ray_fans.fan_of(uneven, owners, 5), ray_fans.HeadingFan)
    swapped = owners.copy()
    swapped[[7, 8]] = swapped[[8, 7]]  # not robot by robot
    assert isinstance(ray_fans.fan_of(wrapped, swapped, 5), ray_fans.HeadingFan)
    assert isinstance(ray_fans.fan_of(wrapped[:32], owners[:32], 5), ray_fans.HeadingFan)
