"""Robot groups (issue 28): a world's groups expand into robots with generated names, placed
by their layout; mistakes are refused naming the group."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from lfbullet.world import WorldError, load_world, parse_world

HEAD = """\
name: groups
sim: {engine: kinematic, duration_s: 1}
arena: {size: [12.0, 12.0]}
goal: {position: [5.0, 5.0]}
obstacles: [{shape: cylinder, center: [2.0, 2.0], radius: 0.5}]
agents: {solo: {stack: go_to_goal, estimator: odometry}}
robots: [{name: lone, role: solo, pose: [-5.0, 5.0, 0.0]}]
groups:
"""


def _world(*groups: str):
    return parse_world(HEAD + "".join(f"  - {g}\n" for g in groups), "<groups>")


def test_grid_rows_from_the_lower_left_centred_named_in_order():
    world = _world(
        "{name: g, role: solo, count: 7, layout: grid, columns: 3, spacing_m: 0.5, "
        "center: [-2.0, -2.0], yaw: 0.5}"
    )
    assert [r.name for r in world.robots] == ["lone", *(f"g{k}" for k in range(7))]
    xy = np.array([[r.pose.x, r.pose.y] for r in world.robots[1:]])
    expected = [(-2.5 + 0.5 * (k % 3), -2.5 + 0.5 * (k // 3)) for k in range(7)]
    assert np.allclose(xy, expected)
    assert {r.pose.yaw for r in world.robots[1:]} == {0.5} and world.groups == ()


def test_random_keeps_its_spacing_clear_of_obstacles_and_is_fixed_by_its_seed():
    entry = (
        "{name: s, role: solo, count: 300, layout: random, spacing_m: 0.2, "
        "center: [2.0, 2.0], region: [5.0, 5.0], seed: 3}"
    )
    world = _world(entry)
    xy = np.array([[r.pose.x, r.pose.y] for r in world.robots[1:]])
    gap = np.hypot(*(xy[:, None] - xy[None]).transpose(2, 0, 1)) + np.eye(len(xy))
    assert gap.min() >= 0.2
    assert np.all(np.abs(xy - 2.0) <= 2.5)
    assert np.hypot(*(xy - 2.0).T).min() >= 0.5 + 0.037  # clear of the pillar
    assert _world(entry).robots == world.robots  # the run's seed does not move it
    assert parse_world(HEAD + f"  - {entry}\n", "<g>", seed_override=9).robots == world.robots
    assert _world(entry.replace("seed: 3", "seed: 4")).robots != world.robots


def test_circle_evenly_spaced_facing_outward():
    world = _world(
        "{name: c, role: solo, count: 40, layout: circle, spacing_m: 0.2, center: [-2.0, 1.0]}"
    )
    poses = world.robots[1:]
    radius = 40 * 0.2 / (2 * math.pi)
    for k, p in enumerate(poses):
        angle = 2 * math.pi * k / 40
        assert (p.pose.x, p.pose.y) == pytest.approx(
            (-2.0 + radius * math.cos(angle), 1.0 + radius * math.sin(angle))
        )
        assert math.cos(p.pose.yaw - angle) == pytest.approx(1.0)


@pytest.mark.parametrize(
    ("group", "where", "words"),
    [
        (
            "{name: g, role: solo, count: 4, spacing_m: 0.05}",
            "groups[0] (robot g1).pose",
            "overlaps groups[0] (robot g0)",
        ),
        (
            "{name: g, role: solo, count: 4, center: [2.0, 2.0]}",
            "groups[0] (robot g0).pose",
            "overlaps obstacles[0]",
        ),
        (
            "{name: s, role: solo, count: 5000, layout: random, region: [2, 2], spacing_m: 0.2}",
            "groups[0].count",
            "only",
        ),
        ("{name: g, role: solo, count: 0}", "groups[0].count", ""),
        ("{name: g, role: solo, count: 3, layout: hexagon}", "groups[0].layout", "grid"),
        ("{name: lone, role: solo, count: 1}", "groups[0] (robot lone0)", ""),
    ],
    ids=["overlap", "obstacle", "too_many", "zero", "layout", "name_ok"],
)
def test_mistakes_name_the_group(group, where, words):
    if where.endswith("(robot lone0)"):  # 'lone0' is a new name: this one loads
        assert _world(group).robots[-1].name == "lone0"
        return
    with pytest.raises(WorldError) as caught:
        _world(group)
    assert f"<groups>: {where}" in str(caught.value) and words in str(caught.value)


def test_the_bundled_thousand_robot_world_uses_groups():
    path = Path(__file__).resolve().parents[2] / "worlds" / "crowd_1000.yaml"
    assert "groups:" in path.read_text(encoding="utf-8")
    world = load_world(path)
    assert len(world.robots) == 1000 and len({r.name for r in world.robots}) == 1000
