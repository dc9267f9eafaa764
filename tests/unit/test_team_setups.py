"""Team set-ups that cannot work are refused at load, naming file and field (issue 25, class 1):
they used to run with exit 0 (followers standing still, a leader idling) or fail mid-run."""

from __future__ import annotations

import copy

import pytest
import yaml

from lfbullet.cli import main
from lfbullet.world import WorldError
from lfbullet.world.load import world_from_data

WEDGE = """
name: wedge_test
sim: {duration_s: 1.0, stop: leader_at_goal, engine: kinematic}
arena: {size: [3.0, 1.6], walls: true}
goal: {position: [1.0, 0.0], tolerance: 0.1}
obstacles: [{shape: cylinder, center: [0.3, 0.5], radius: 0.05}]
robots:
  - {name: r0, role: leader, pose: [-1.0, 0, 0]}
  - {name: r1, role: follower, pose: [-1.1, -0.1, 0]}
  - {name: r2, role: follower, pose: [-1.1, 0.1, 0]}
  - {name: r3, role: follower, pose: [-1.2, -0.2, 0]}
formation:
  teams:
    - name: wedge
      leader: r0
      slots: {r1: [-0.1, -0.1], r2: [-0.1, 0.1], r3: [-0.2, -0.2]}
      edges: [[r0, r1], [r0, r2], [r1, r2], [r1, r3]]
      friends:
        r1: {friend: r0, range_m: 0.1414, bearing: 0.785398}
        r2: {friend: r0, range_m: 0.1414, bearing: -0.785398}
        r3: {friend: r1, range_m: 0.1414, bearing: 0.785398}
agents:
  leader: {stack: swarm_leader}
  follower: {stack: mataric_follower}
sensors:
  leader: {ring: null, range_bearing: {}}
  follower: {ring: null, range_bearing: {}}
"""
FILE = "worlds/wedge_test.yaml"


def _team(d):
    return d["formation"]["teams"][0]


def _leaderless(d):
    team = _team(d)
    team.pop("leader"), team.pop("friends"), team.pop("slots")
    team["members"] = ["r0", "r1", "r2", "r3"]
    d["agents"]["leader"] = {"stack": "mataric_follower"}


def _second_leader(d):
    d["robots"][3]["role"] = "vice"
    d["agents"]["vice"] = {"stack": "swarm_leader"}


def _lone_follower(d):
    d["robots"].append({"name": "x9", "role": "follower", "pose": [0.5, -0.5, 0]})


def _laplacian(change):
    def apply(d):
        d["agents"]["follower"] = {"stack": "laplacian_follower"}
        change(d)

    return apply


BAD = {
    "team without a leader": (_leaderless, "formation.teams[0].leader"),
    "laplacian team without a leader": (_laplacian(_leaderless), "formation.teams[0].leader"),
    "two leaders in one team": (_second_leader, "formation.teams[0].leader"),
    "the team leader runs a follower stack": (
        lambda d: d["agents"].update(leader={"stack": "mataric_follower"}),
        "formation.teams[0].leader",
    ),
    "a follower in no team": (_lone_follower, "robots[4]"),
    "a laplacian follower in no team": (_laplacian(_lone_follower), "robots[4]"),
    "team goal outside the arena": (
        lambda d: _team(d).update(goal=[5.0, 0.0]),
        "formation.teams[0].goal",
    ),
    "team goal inside an obstacle": (
        lambda d: _team(d).update(goal=[0.3, 0.5]),
        "formation.teams[0].goal",
    ),
    "two followers given the same slot": (
        lambda d: _team(d)["slots"].update(r2=[-0.1, -0.1]),
        "formation.teams[0].slots.r2",
    ),
    "two slots overlapping": (
        lambda d: _team(d)["slots"].update(r2=[-0.1, -0.05]),
        "formation.teams[0].slots.r2",
    ),
    "a follower slot on the leader": (
        lambda d: _team(d)["slots"].update(r3=[0.0, 0.02]),
        "formation.teams[0].slots.r3",
    ),
    "mataric followers without range and bearing": (
        lambda d: d["sensors"]["follower"].update(range_bearing=None),
        "sensors.follower.range_bearing",
    ),
    "laplacian followers without range and bearing": (
        _laplacian(lambda d: d["sensors"].pop("follower")),
        "sensors.follower.range_bearing",
    ),
    "a swarm leader with no goal anywhere": (lambda d: d.pop("goal"), "formation.teams[0].goal"),
    "avoidance weights of the wrong length": (
        lambda d: d["agents"]["follower"].update(avoidance={"weights": [1.0] * 10}),
        "agents.follower",
    ),
    "avoidance weights one too many": (
        lambda d: d["agents"]["leader"].update(avoidance={"weights": [1.0] * 17}),
        "agents.leader",
    ),
    "offsets formation: two followers, one offset": (
        lambda d: (
            d.pop("formation"),
            d["agents"].update(leader={"stack": "route_planner"}, follower={}),
            d["agents"].pop("follower"),
            d["sensors"].clear(),
            d.update(formation={"offsets": {"r1": [-0.15, 0.0], "r2": [-0.15, 0.01]}}),
        ),
        "formation.offsets.r2",
    ),
}


def _data(change) -> dict:
    data = yaml.safe_load(WEDGE)
    change(data)
    return data


def test_the_base_wedge_loads():
    world_from_data(yaml.safe_load(WEDGE), FILE)


@pytest.mark.parametrize("case", sorted(BAD))
def test_a_team_set_up_that_cannot_work_is_refused_naming_the_field(case):
    change, field = BAD[case]
    with pytest.raises(WorldError) as caught:
        world_from_data(_data(change), FILE)
    message = str(caught.value)
    assert message.startswith(f"{FILE}: {field}"), message
    assert "\n" not in message


def test_the_command_line_refuses_them_in_one_line_with_exit_2(tmp_path, capsys):
    for case in ("two leaders in one team", "a swarm leader with no goal anywhere"):
        world = tmp_path / "w.yaml"
        world.write_text(yaml.safe_dump(_data(BAD[case][0])), encoding="utf-8")
        assert main([str(world), "--out", str(tmp_path / "out"), "--quiet"]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and str(world) in err[0] and BAD[case][1] in err[0], err
        assert not (tmp_path / "out" / "results.json").exists()


def test_a_leader_outside_any_team_with_the_world_goal_is_fine():
    data = yaml.safe_load(WEDGE)
    data["robots"].append({"name": "solo", "role": "leader2", "pose": [0.5, -0.5, 0]})
    data["agents"]["leader2"] = {"stack": "swarm_leader"}
    world_from_data(copy.deepcopy(data), FILE)
