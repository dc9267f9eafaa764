"""The swarm robustness laws of issue 31: formation feedback (a leader waits for a mate off its
slot), the rule of the road between team leaders, the Mataric hold rule for a friend that
stops, and the tangent escape of a flocker pressing on a post."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lfbullet.control.formation_feedback import FeedbackParams, MateLag, slot_errors, speed_share
from lfbullet.control.give_way import RivalTrack, encounter, has_crossed
from lfbullet.control.mataric import FriendLaw, MataricGains
from lfbullet.control.tangent_escape import obstacle_direction, slide, tangent_side
from lfbullet.core.types import Pose2D


def test_slot_error_puts_the_ping_in_the_world_frame_with_the_leaders_heading() -> None:
    # a leader heading north hears a mate 0.1 m straight behind it: world offset (0, -0.1)
    errors = slot_errors(np.array([0.1]), np.array([math.pi]), math.pi / 2, np.array([[0, -0.1]]))
    assert errors[0] == pytest.approx(0.0, abs=1e-12)
    # the same ping with a slot to the west is 0.1·√2 off
    off = slot_errors(np.array([0.1]), np.array([math.pi]), math.pi / 2, np.array([[-0.1, 0]]))
    assert off[0] == pytest.approx(0.1 * math.sqrt(2))


def test_speed_share_is_full_within_the_slack_and_falls_to_the_floor() -> None:
    params = FeedbackParams(slack_m=0.1, band_m=0.2, floor=0.1)
    assert speed_share(0.05, params) == 1.0
    assert speed_share(0.2, params) == pytest.approx(0.5)
    assert speed_share(5.0, params) == pytest.approx(0.1)
    assert speed_share(5.0, FeedbackParams(slack_m=0.0)) == 1.0  # slack 0: the paper's leader


def test_a_mate_not_heard_keeps_its_last_error_so_the_leader_keeps_waiting() -> None:
    lag = MateLag(
        FeedbackParams(slack_m=0.1, band_m=0.1, floor=0.0, smoothing_s=0.0), {"r1": (-0.1, 0.0)}
    )
    assert lag.update(["r1"], np.array([0.6]), np.array([math.pi]), 0.0, 0.05) == 0.0
    assert lag.update([], np.array([]), np.array([]), 0.0, 0.05) == 0.0  # not heard: still far
    assert lag.update(["r1"], np.array([0.1]), np.array([math.pi]), 0.0, 0.05) == 1.0


@pytest.mark.parametrize(
    ("bearing", "course", "kind"),
    [
        (0.05, math.pi, "head_on"),  # reciprocal courses
        (0.3, -math.pi + 0.2, "head_on"),
        (-0.8, math.pi / 2, "give_way"),  # crossing from the right: give way
        (0.8, -math.pi / 2, "stand_on"),  # crossing from the left: stand on
        (-0.9, math.pi / 6, "give_way"),  # converging from the right at 30°
        (0.1, 0.1, "head_on"),  # overtaking one dead ahead: pass it on a side
        (0.4, None, "head_on"),  # course unknown
    ],
)
def test_encounters_follow_the_rule_of_the_road(
    bearing: float, course: float | None, kind: str
) -> None:
    assert encounter(bearing, course) == kind


def test_the_giving_way_leader_resumes_once_the_other_is_past_its_line() -> None:
    assert not has_crossed(1.0, -0.3, 0.6)  # still on the right
    assert not has_crossed(1.0, 0.3, 0.6)  # left, but only 0.30 m
    assert has_crossed(1.0, 0.7, 0.6)
    assert has_crossed(0.3, 2.0, 0.6)  # behind


def test_rival_course_is_estimated_from_pings_in_the_world_frame() -> None:
    track = RivalTrack(window_s=3.0)
    pose = Pose2D(0.0, 0.0, 0.5)  # the own heading turns every ping
    dt = 0.05
    for k in range(80):
        x, y = 1.0, -1.0 + 0.06 * k * dt  # the other leader drives north at 0.06 m/s
        r, b = math.hypot(x, y), math.atan2(y, x) - pose.yaw
        track.update(pose, {"b0": (r, b)}, dt)
    course = track.course("b0")
    assert course is not None and course == pytest.approx(math.pi / 2, abs=1e-6)
    standing = RivalTrack(window_s=3.0)
    for _ in range(80):
        standing.update(pose, {"b0": (1.0, 0.0)}, dt)
    assert standing.course("b0") is None  # a leader standing still has no course


def test_hold_margin_stops_a_follower_whose_friend_stopped() -> None:
    """With the paper's PI the integral learned the friend's cruise and carries the follower
    past a friend that stops; the hold rule drops it once inside the target range."""
    outputs = {}
    for margin in (0.0, 0.02):
        law = FriendLaw(MataricGains(controller="PI", k_i=0.5, hold_margin_m=margin))
        for _ in range(100):  # following 0.05 m too far: the integral winds up
            law.step(0.19, 0.0, 0.14, 0.0, 0.05)
        u, _ = law.step(0.10, 0.0, 0.14, 0.0, 0.05)  # the friend stopped: now 4 cm too close
        outputs[margin] = float(u)
    assert outputs[0.0] > 0.0  # drives on into the friend
    assert outputs[0.02] < 0.0  # backs off


def test_obstacle_direction_is_the_reading_weighted_ray_direction() -> None:
    angles = np.array([-0.3, 0.3, 1.27, 2.0])
    normal, total = obstacle_direction(np.array([100.0, 100.0, 0.0, 0.0]), angles)
    np.testing.assert_allclose(normal, [1.0, 0.0], atol=1e-12)
    assert total == 200.0
    assert not obstacle_direction(np.zeros(4), angles)[0].any()


def test_a_velocity_into_a_post_dead_ahead_slides_round_it_on_the_preferred_side() -> None:
    normal = np.array([1.0, 0.0])
    velocity = np.array([0.05, 0.001])  # straight at the post
    side = tangent_side(velocity, normal, prefer=-1.0)
    assert side == -1.0
    np.testing.assert_allclose(slide(velocity, normal, side), [0.0, -np.hypot(0.05, 0.001)])
    # off-centre: the side of its tangential part, whatever the preference
    assert tangent_side(np.array([0.05, 0.03]), normal, prefer=-1.0) == 1.0
    # a velocity away from the obstacle is left alone
    np.testing.assert_array_equal(slide(np.array([-0.05, 0.0]), normal, 1.0), [-0.05, 0.0])


def test_a_generated_crossing_puts_blue_on_its_course_with_its_wedge_turned() -> None:
    from lfbullet.studies.swarm_crossings import crossing_name, generated_world

    spec = generated_world(crossing_name(-90, "away"), seed=2)
    assert spec.seed == 2
    poses = {r.name: r.pose for r in spec.robots}
    b0 = poses["b0"]
    assert b0.yaw == pytest.approx(-math.pi / 2, abs=1e-4)
    assert (b0.x, b0.y) == pytest.approx((0.1, 1.4), abs=1e-4)  # 1.4 m before (0.1, 0)
    blue = next(t for t in spec.formation.teams if t.leader == "b0")
    assert blue.slots["b1"] == pytest.approx((-0.1, 0.1), abs=1e-4)  # behind-right, turned
    assert blue.goal == pytest.approx((0.1, -1.5), abs=1e-4)
    assert spec.agents["leader"].params.detour_to == "away"
    with pytest.raises(ValueError, match="rule"):
        generated_world("generated/crossing_+090_sideways", seed=0)
