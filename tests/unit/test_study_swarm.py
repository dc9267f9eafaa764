"""The swarm study's pieces that need no simulation: the group's avoidance variant and the
acceptance table (static contacts fail a world)."""

from __future__ import annotations

import pytest

from lfbullet.agents.flocker import FlockerParams
from lfbullet.agents.swarm_followers import MataricFollowerParams
from lfbullet.agents.swarm_leader import SwarmLeaderParams
from lfbullet.control.arbitration import FRONT_IR
from lfbullet.control.formation_feedback import speed_share
from lfbullet.studies import swarm, swarm_scenes, swarm_setup
from lfbullet.world.spec import AgentSpec


def test_course_avoidance_sets_the_groups_thresholds_sensors_and_speed_units() -> None:
    world = swarm.configured(swarm.SwarmRun("swarm/test_obstacles_n3", 0, avoidance="course"))
    leader, follower = world.agents["leader"].params, world.agents["follower"].params
    for params in (leader, follower):
        assert params.avoid_enter == swarm.COURSE_AVOID_ENTER
        assert params.avoid_leave == 70.0
        assert tuple(params.avoid_sensors) == FRONT_IR
    assert leader.avoidance.unit_rad_s == pytest.approx(6.28 / 1000)
    assert follower.avoidance.unit_rad_s == pytest.approx(6.28 / 801)
    # the world's own thresholds differ: the variant is what changed them
    own = swarm.configured(swarm.SwarmRun("swarm/test_obstacles_n3", 0)).agents
    assert own["leader"].params.avoid_enter != swarm.COURSE_AVOID_ENTER


def test_course_speed_keeps_the_worlds_thresholds() -> None:
    own = swarm.configured(swarm.SwarmRun("swarm/test_obstacles_n3", 0)).agents
    world = swarm.configured(swarm.SwarmRun("swarm/test_obstacles_n3", 0, avoidance="course-speed"))
    follower = world.agents["follower"].params
    assert follower.avoid_enter == own["follower"].params.avoid_enter
    assert follower.avoid_sensors == own["follower"].params.avoid_sensors
    assert follower.avoidance.unit_rad_s == pytest.approx(6.28 / 801)


def test_unknown_avoidance_variant_is_refused() -> None:
    with pytest.raises(ValueError, match="avoidance"):
        swarm.configured(swarm.SwarmRun("swarm/test_obstacles_n3", 0, avoidance="fast"))


def _row(**change: object) -> dict:
    row = {"robot_contacts": 0, "static_contacts": 0, "kind": "formation",
           "leader_reached_goal": True, "left_behind": ""}  # fmt: skip
    row.update(change)
    return row


def test_a_rock_contact_fails_the_world_in_the_acceptance_table() -> None:
    clean, touched = swarm.SwarmRun("w", 0), swarm.SwarmRun("w", 1)
    rows = {clean: [_row()], touched: [_row(static_contacts=1)]}
    (entry,) = swarm.acceptance([clean, touched], rows)
    assert entry["static_contacts"] == 1
    assert entry["passed"] is False
    (entry,) = swarm.acceptance([clean], rows)
    assert entry["passed"] is True


def test_table1_runs_the_scene_with_the_groups_avoidance_beside_ours() -> None:
    plan = swarm.experiments(1)
    assert {(r.world, r.leader_speed_mps, r.avoidance) for r in plan["table1"]} == {
        (f"{swarm.SCENE}{n}", None, a) for n in (3, 5, 7) for a in (None, "course")
    }
    assert {r.leader_speed_mps for r in plan["table1_speed"]} == {swarm.OUR_LEADER_SPEED_MPS}
    assert {r.world for r in plan["table1_corridor"]} == {f"swarm/mataric_n{n}" for n in (3, 5, 7)}


def test_the_scene_leader_runs_at_the_course_leaders_top_speed() -> None:
    # at swarm_leader's default 0.06 m/s the 4.39 m to the goal take 73 s: more than the run
    for n in (3, 5, 7):
        world = swarm.configured(swarm.SwarmRun(f"{swarm.SCENE}{n}", 0))
        speed = world.agents["leader"].params.max_speed_mps
        assert speed == pytest.approx(swarm.COURSE_LEADER_SPEED_MPS, abs=5e-4)
        assert world.goal is not None
        start, goal = world.robots[0].pose, world.goal.position
        assert ((goal[0] - start.x) ** 2 + (goal[1] - start.y) ** 2) ** 0.5 / speed < 45.0


def test_table1_code_runs_the_groups_avoidance_and_pi_on_the_bearing() -> None:
    runs = swarm.experiments(2)["table1_code"]
    assert len(runs) == 3 * 2
    assert {(r.integrand, r.avoidance) for r in runs} == {("bearing", "course")}
    world = swarm.configured(runs[0])
    assert world.agents["follower"].params.gains.integrand == "bearing"


def test_a_flocker_left_behind_fails_a_flock_world() -> None:
    task = swarm.SwarmRun("flock", 0)
    row = _row(kind="flocking", left_behind="f3", flock_goal_distance_m=0.1)
    (entry,) = swarm.acceptance([task], {task: [row]})
    assert entry["left_behind"] == 1
    assert entry["flock_far"] == 0
    assert entry["passed"] is False


def test_acceptance_can_be_limited_to_named_worlds() -> None:
    plan = swarm.experiments(2, worlds=("swarm_flocking", "swarm/flock_gap"))
    assert {t.world for t in plan["acceptance"]} == {"swarm_flocking", "swarm/flock_gap"}
    assert len(plan["acceptance"]) == 4
    assert plan["compare"] == []  # the comparison is limited to them too
    crossing = swarm.experiments(2, worlds=("swarm_crossing",))["compare"]
    assert {t.world for t in crossing} == {"swarm_crossing"} and len(crossing) == 4
    with pytest.raises(ValueError, match="not a bundled swarm world: nope"):
        swarm.experiments(1, worlds=("nope",))


def test_the_robustness_rules_are_the_stacks_defaults() -> None:
    # a world written without the rule keys gets them (issue 31: scenes not seen)
    leader = SwarmLeaderParams()
    assert speed_share(1.0, leader.feedback) < 1.0  # a mate 1 m off its slot slows the leader
    assert leader.detour_m > 0.0 and leader.detour_to == "give_way"
    assert MataricFollowerParams().gains.hold_margin_m > 0.0
    assert FlockerParams().escape_intensity > 0.0


def test_paper_laws_switch_every_default_rule_off() -> None:
    agents = {
        "leader": AgentSpec("swarm_leader", SwarmLeaderParams()),
        "follower": AgentSpec("mataric_follower", MataricFollowerParams()),
        "flocker": AgentSpec("flocking", FlockerParams()),
    }
    plain = swarm_setup._paper_laws(agents)
    assert speed_share(1.0, plain["leader"].params.feedback) == 1.0
    assert plain["follower"].params.gains.hold_margin_m == 0.0
    assert plain["flocker"].params.escape_intensity == 0.0
    scene = swarm.configured(swarm.SwarmRun(f"{swarm.SCENE}5", 0, laws="paper")).agents
    assert speed_share(1.0, scene["leader"].params.feedback) == 1.0
    assert scene["follower"].params.gains.hold_margin_m == 0.0


@pytest.mark.parametrize("world", ["swarm_obstacles", "swarm_flocking", "pso_simplified_flocking"])
def test_the_paper_reproduction_worlds_pin_the_plain_laws(world: str) -> None:
    agents = swarm.configured(swarm.SwarmRun(world, 0)).agents
    for spec in agents.values():
        params = spec.params
        if isinstance(params, SwarmLeaderParams):
            assert speed_share(1.0, params.feedback) == 1.0
        if isinstance(params, MataricFollowerParams):
            assert params.gains.hold_margin_m == 0.0
        if isinstance(params, FlockerParams):
            assert params.escape_intensity == 0.0


def test_unseen_scenes_are_written_without_rule_keys() -> None:
    plan = swarm.experiments(1)["unseen"]
    assert {t.world for t in plan} >= set(swarm_scenes.UNSEEN)
    for task in plan:
        world = swarm.configured(task)
        for spec in world.agents.values():
            params = spec.params
            if isinstance(params, SwarmLeaderParams):
                assert params.feedback == SwarmLeaderParams().feedback
                assert params.detour_to == "give_way" and params.detour_m > 0.0
            if isinstance(params, MataricFollowerParams):
                assert params.gains.hold_margin_m == MataricFollowerParams().gains.hold_margin_m
            if isinstance(params, FlockerParams):
                assert params.escape_intensity == FlockerParams().escape_intensity


def test_a_generated_rock_field_keeps_its_rocks_clear_of_start_and_goal() -> None:
    world = swarm.configured(swarm.SwarmRun("generated/rocks_n6_2", 0))
    assert len(world.robots) == 6
    for rock in world.obstacles:
        for x in (-1.8, 1.8):
            assert ((rock.center[0] - x) ** 2 + rock.center[1] ** 2) ** 0.5 >= 0.35
    with pytest.raises(ValueError, match="N must be 2 to 7"):
        swarm_scenes.rocks_text(9, 0)
    with pytest.raises(ValueError, match="not a generated scene"):
        swarm_scenes.scene_text("generated/lake_3")
