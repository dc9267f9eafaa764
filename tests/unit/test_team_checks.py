"""Bad formation teams are refused on loading with one line naming the file and the field."""

from __future__ import annotations

import copy
import math

import pytest
import yaml

from lfbullet.cli import main
from lfbullet.world import WorldError
from lfbullet.world.load import world_from_data
from lfbullet.world.teams import team_view

TEAM = """
name: team
arena: {size: [2.0, 1.0]}
robots:
  - {name: L, role: leader, pose: [0.0, 0.0, 0.0]}
  - {name: a, role: follower, pose: [-0.15, -0.15, 0.0]}
  - {name: b, role: follower, pose: [-0.15, 0.15, 0.0]}
  - {name: c, role: follower, pose: [-0.3, 0.0, 0.0]}
goal: {position: [0.8, 0.0]}
formation:
  teams:
    - name: wedge
      leader: L
      slots: {a: [-0.1, -0.1], b: [-0.1, 0.1], c: [-0.2, 0.0]}
      edges: [[L, a], [L, b], [a, c], [b, c]]
      friends:
        a: {friend: L, range_m: 0.1414, bearing: 0.785}
        b: {friend: L, range_m: 0.1414, bearing: -0.785}
        c: {friend: a, range_m: 0.1414, bearing: -0.785}
agents:
  leader: {stack: swarm_leader}
  follower: {stack: laplacian_follower}
sensors: {follower: {range_bearing: {}}}  # the followers' laws steer by mates' pings
"""
FILE = "worlds/team.yaml"


def load(data: dict):
    return world_from_data(data, FILE)


def base() -> dict:
    return yaml.safe_load(TEAM)


def with_team(**changes) -> dict:
    data = base()
    data["formation"]["teams"][0].update(changes)
    return data


def mataric(data: dict) -> dict:
    data["agents"]["follower"] = {"stack": "mataric_follower"}
    return data


def test_good_team_gives_each_robot_its_view() -> None:
    world = load(base())
    view = team_view(world, "c")
    assert view is not None and view.leader == "L"
    assert dict(view.neighbours) == pytest.approx({"a": math.hypot(0.1, 0.1), "b": 0.1414213})
    assert view.slot == (-0.2, 0.0)
    assert view.friend == ("a", 0.1414, -0.785)
    assert view.goal == (0.8, 0.0)
    leader = team_view(world, "L")
    assert leader is not None and leader.neighbours == () and leader.slot is None


BAD = [
    (
        "unknown_robot_in_edge",
        with_team(edges=[["L", "a"], ["L", "b"], ["a", "zz"]]),
        "formation.teams[0].edges[2]",
        "no robot is named 'zz'",
    ),
    (
        "disconnected_graph",
        with_team(edges=[["L", "a"], ["L", "b"], ["a", "b"]]),
        "formation.teams[0].edges",
        "disconnected: c cannot be reached",
    ),
    (
        "friend_cycle",
        mataric(
            with_team(
                friends={
                    "a": {"friend": "L", "range_m": 0.14, "bearing": 0.7},
                    "b": {"friend": "c", "range_m": 0.14, "bearing": 0.7},
                    "c": {"friend": "b", "range_m": 0.14, "bearing": 0.7},
                }
            )
        ),
        "formation.teams[0].friends.b",
        "friend cycle b -> c -> b never reaches the leader 'L'",
    ),
    (
        "bearing_outside_range",
        with_team(
            friends={
                "a": {"friend": "L", "range_m": 0.14, "bearing": 5.5},
                "b": {"friend": "L", "range_m": 0.14, "bearing": 0.7},
                "c": {"friend": "a", "range_m": 0.14, "bearing": 0.7},
            }
        ),
        "formation.teams[0].friends.a.bearing",
        "outside (-pi, pi]",
    ),
    (
        "bearing_minus_pi",
        with_team(
            friends={
                "a": {"friend": "L", "range_m": 0.14, "bearing": -math.pi},
                "b": {"friend": "L", "range_m": 0.14, "bearing": 0.7},
                "c": {"friend": "a", "range_m": 0.14, "bearing": 0.7},
            }
        ),
        "formation.teams[0].friends.a.bearing",
        "outside (-pi, pi]",
    ),
    (
        "mataric_follower_without_friend",
        mataric(with_team(friends={"a": {"friend": "L", "range_m": 0.14, "bearing": 0.7}})),
        "formation.teams[0].friends",
        "Mataric follower 'b' has no friend",
    ),
    (
        "follower_without_slot",
        with_team(slots={"a": [-0.1, -0.1], "b": [-0.1, 0.1]}, members=["a", "b", "c"]),
        "formation.teams[0].slots",
        "follower 'c' has no slot",
    ),
    (
        "robot_in_two_teams",
        {
            **base(),
            "formation": {
                "teams": [
                    base()["formation"]["teams"][0],
                    {"name": "flock", "members": ["a", "b"]},
                ]
            },
        },
        "formation.teams[1]",
        "already in team 'wedge'",
    ),
]


@pytest.mark.parametrize(("data", "field", "words"), [c[1:] for c in BAD], ids=[c[0] for c in BAD])
def test_bad_team_is_one_line_naming_the_field(data: dict, field: str, words: str) -> None:
    with pytest.raises(WorldError) as error:
        load(copy.deepcopy(data))
    message = str(error.value)
    assert "\n" not in message
    assert message.startswith(f"{FILE}: {field}: "), message
    assert words in message


def test_laplacian_follower_with_no_neighbour_is_refused() -> None:
    """A follower no edge joins makes the graph disconnected; no edges at all leave every
    Laplacian follower without a neighbour."""
    data = base()
    data["robots"].append({"name": "d", "role": "follower", "pose": [-0.45, 0.0, 0.0]})
    team = data["formation"]["teams"][0]
    team["slots"]["d"] = [-0.3, 0.0]
    data["formation"]["teams"][0]["edges"] = [["L", "a"], ["L", "b"], ["a", "c"], ["b", "c"]]
    with pytest.raises(WorldError, match=r"teams\[0\]\.edges: .*disconnected"):
        load(copy.deepcopy(data))
    team["edges"] = []  # no graph at all: every Laplacian follower lacks neighbours
    with pytest.raises(WorldError, match="Laplacian follower 'a' has no neighbour"):
        load(copy.deepcopy(data))


def test_bad_team_file_exits_2(tmp_path, capsys) -> None:
    data = with_team(edges=[["L", "a"], ["L", "b"], ["a", "ghost"]])
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    assert main([str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and f"{path}: formation.teams[0].edges[2]: no robot" in err


def test_a_mataric_target_beyond_the_followers_hearing_is_refused():
    """A friend kept farther away than the range-and-bearing sensor hears is never held."""
    data = mataric(base())
    data["sensors"]["follower"]["range_bearing"] = {"range_m": 0.12}
    with pytest.raises(WorldError, match=r"friends\.a\.range_m: target 0\.1414 m is beyond"):
        load(data)
    data["sensors"]["follower"]["range_bearing"] = {"range_m": 0.15}
    assert load(data).formation is not None


def test_laplacian_neighbours_beyond_hearing_in_the_formation_are_refused():
    """Slots of two Laplacian neighbours farther apart than the sensor's range: never heard."""
    data = base()
    data["sensors"]["follower"]["range_bearing"] = {"range_m": 0.13}  # a-L is 0.141 m
    with pytest.raises(WorldError, match=r"teams\[0\]\.edges: 'a' and 'L' keep 0\.141 m apart"):
        load(data)
    data["sensors"]["follower"]["range_bearing"] = {"range_m": 0.15}
    assert load(data).formation is not None
