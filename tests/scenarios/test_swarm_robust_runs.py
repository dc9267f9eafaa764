"""Closed-loop robustness of the swarm stacks (issue 31): teams crossing at an angle leave
nobody behind (the rule of the road, formation feedback, the followers' hold rule), and a
flocker whose line to the goal runs through a post goes round it (tangent escape)."""

from __future__ import annotations

import math
from pathlib import Path

from lfbullet.results.document import build_results
from lfbullet.studies.swarm_crossings import crossing_name, generated_world
from lfbullet.world import load_world
from tests.helpers import run_world

WORLDS = Path(__file__).resolve().parents[2] / "worlds"


def _clean_crossing(doc: dict) -> None:
    assert doc["team"]["collisions"]["robot"] == 0
    for team in doc["team"]["formation"].values():
        assert team["leader_reached_goal"]
        assert team["left_behind"] == []


def test_wedges_crossing_at_right_angles_leave_nobody_behind() -> None:
    """Before the rule of the road both leaders detoured into the same quadrant and 2–4
    followers per team ended off their slots (every seed)."""
    doc = build_results(
        run_world(load_world(WORLDS / "swarm/crossing_angle.yaml", seed_override=1)), {}
    )
    _clean_crossing(doc)


def test_wedges_converging_at_60_degrees_from_the_right_leave_nobody_behind() -> None:
    spec = generated_world(crossing_name(60, "give_way"), seed=3)
    _clean_crossing(build_results(run_world(spec), {}))


def test_a_flocker_whose_line_runs_through_a_post_goes_round_it() -> None:
    """flock_posts seed 0: without the tangent escape f0 pressed on the post at (-0.5, 0)."""
    spec = load_world(WORLDS / "swarm/flock_posts.yaml", seed_override=0)
    result = run_world(spec)
    static = [c for c in result.trajectory.contacts if c.kind != "robot"]
    assert static == []
    final = result.trajectory.pose[-1, :, :2]
    centroid = final.mean(axis=0)
    assert ((final - centroid) ** 2).sum(axis=1).max() < 0.6**2  # nobody pinned behind
    assert math.dist(centroid, (1.3, 0.0)) < 0.3
