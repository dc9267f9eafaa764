"""Bad world files: each is refused with one line naming the file, the field and the problem."""

from __future__ import annotations

import copy
from collections.abc import Callable
from typing import Any

import pytest
import yaml
from test_world_load import GOOD

from lfbullet.world import WorldError, load_world
from lfbullet.world.load import world_from_data

FILE = "worlds/x.yaml"


def edit(path: str, value: Any) -> Callable[[dict], None]:
    """A mutation setting the GOOD world's field at dotted ``path`` (list indices as numbers)."""

    def apply(data: dict) -> None:
        *parents, last = (int(k) if k.isdigit() else k for k in path.split("."))
        for key in parents:
            data = data[key]
        data[last] = value

    return apply


def drop(path: str) -> Callable[[dict], None]:
    def apply(data: dict) -> None:
        *parents, last = (int(k) if k.isdigit() else k for k in path.split("."))
        for key in parents:
            data = data[key]
        del data[last]

    return apply


def many_robots(n: int) -> Callable[[dict], None]:
    def apply(data: dict) -> None:
        data["arena"]["size"] = [200.0, 200.0]
        data["robots"] = [
            {
                "name": f"r{i}",
                "role": "wanderer",
                "pose": [0.5 * (i % 100) - 40, 0.5 * (i // 100), 0],
            }
            for i in range(n)
        ]
        del data["formation"], data["agents"], data["sensors"]

    return apply


# (id, mutation of the GOOD data, expected field path, a word of the message)
SEMANTIC = [
    ("unknown_key", edit("sim.phyiscs_hz", 240), "sim.phyiscs_hz", "did you mean 'physics_hz'"),
    ("unknown_top_key", edit("robot", []), "robot", "did you mean 'robots'"),
    ("missing_required", drop("robots"), "robots", "required"),
    ("wrong_type_int", edit("sim.control_hz", "fast"), "sim.control_hz", "integer"),
    ("float_for_int", edit("sim.physics_hz", 240.5), "sim.physics_hz", "integer"),
    ("bool_for_number", edit("arena.size", [True, 3.0]), "arena.size[0]", "boolean"),
    ("wrong_length", edit("robots.1.pose", [0.0, 0.0]), "robots[1].pose", "[x, y, yaw]"),
    (
        "bad_literal",
        edit("sim.stop", "leader_at_gaol"),
        "sim.stop",
        "did you mean 'leader_at_goal'",
    ),
    ("nan", edit("goal.position", [float("nan"), 1.0]), "goal.position[0]", "finite"),
    ("inf", edit("sim.duration_s", float("inf")), "sim.duration_s", "finite"),
    ("zero_size", edit("arena.size", [3.0, 0.0]), "arena.size[1]", "> 0"),
    ("negative_radius", edit("obstacles.1.radius", -0.1), "obstacles[1].radius", "> 0"),
    ("zero_duration", edit("sim.duration_s", 0), "sim.duration_s", "> 0"),
    ("negative_rate", edit("sim.control_hz", -20), "sim.control_hz", "> 0"),
    ("not_multiple", edit("sim.physics_hz", 250), "sim.physics_hz", "multiple"),
    ("absurd_duration", edit("sim.duration_s", 1e6), "sim.duration_s", "at most"),
    ("absurd_physics_hz", edit("sim.physics_hz", 100_000), "sim.physics_hz", "at most"),
    ("absurd_arena", edit("arena.size", [3.0, 5000.0]), "arena.size[1]", "at most"),
    ("absurd_robot_count", many_robots(1001), "robots", "absurd"),
    ("obstacle_outside", edit("obstacles.1.center", [1.45, 0.0]), "obstacles[1].center", "outside"),
    (
        "waypoint_outside",
        edit("obstacles.2.motion.waypoints", [[-1.0, 0.5], [1.49, 0.5]]),
        "obstacles[2].motion.waypoints[1]",
        "outside",
    ),
    ("box_without_size", drop("obstacles.0.size"), "obstacles[0].size", "needs size"),
    ("radius_on_box", edit("obstacles.0.radius", 0.1), "obstacles[0].radius", "no radius"),
    ("cylinder_without_radius", drop("obstacles.1.radius"), "obstacles[1].radius", "needs radius"),
    (
        "moving_center_mismatch",
        edit("obstacles.2.center", [0.0, 0.5]),
        "obstacles[2].center",
        "waypoints[0]",
    ),
    (
        "robot_on_obstacle",
        edit("robots.0.pose", [-0.4, 0.5, 0.0]),
        "robots[0].pose",
        "obstacles[1]",
    ),
    (
        "robot_on_moving_obstacle",
        edit("robots.2.pose", [-1.0, 0.45, 0.0]),
        "robots[2].pose",
        "obstacles[2]",
    ),
    (
        "robot_on_rotated_box",
        edit("robots.0.pose", [0.35, 0.36, 0.0]),
        "robots[0].pose",
        "obstacles[0]",
    ),
    ("robot_in_wall", edit("robots.0.pose", [-1.48, -1.2, 0.0]), "robots[0].pose", "wall"),
    ("robot_on_robot", edit("robots.1.pose", [-1.25, -1.2, 0.0]), "robots[1].pose", "robots[0]"),
    (
        "goal_in_obstacle",
        edit("goal.position", [-0.4, 0.62]),
        "goal.position",
        "inside obstacles[1]",
    ),
    ("goal_outside", edit("goal.position", [1.2, 1.6]), "goal.position", "outside"),
    ("duplicate_name", edit("robots.2.name", "f1"), "robots[2].name", "already used"),
    (
        "offset_unknown_robot",
        edit("formation.offsets", {"f9": [-0.2, 0.0]}),
        "formation.offsets.f9",
        "no robot",
    ),
    (
        "offset_for_leader",
        edit("formation.offsets.leader", [0.2, 0.0]),
        "formation.offsets.leader",
        "leader",
    ),
    (
        "ring_faster_than_control",
        edit("sensors.leader.ring.rate_hz", 40),
        "sensors.leader.ring.rate_hz",
        "faster",
    ),
    ("drop_prob_above_one", edit("radio.drop_prob", 1.5), "radio.drop_prob", "at most 1"),
    ("negative_seed", edit("seed", -3), "seed", "non-negative"),
    ("float_seed", edit("seed", 2.5), "seed", "integer"),
    (
        "unknown_stack",
        edit("agents.leader.stack", "go_to_gaol"),
        "agents.leader.stack",
        "did you mean 'go_to_goal'",
    ),
    (
        "unknown_param",
        edit("agents.leader.sped_mps", 0.1),
        "agents.leader.sped_mps",
        "did you mean 'speed_mps'",
    ),
    (
        "bad_param_type",
        edit("agents.leader.speed_mps", "fast"),
        "agents.leader.speed_mps",
        "number",
    ),
    (
        "planner_too_few_particles",
        edit("agents.leader", {"stack": "route_planner", "particles": 1}),
        "agents.leader.particles",
        "must be at least 2, got 1",
    ),
    (
        "planner_negative_step_radius",
        edit("agents.leader", {"stack": "route_planner", "step_radius_m": -0.1}),
        "agents.leader.step_radius_m",
        "must be > 0, got -0.1",
    ),
    (
        "planner_zero_grid_cell",
        edit("agents.leader", {"stack": "route_planner", "grid": {"cell_m": 0}}),
        "agents.leader.grid.cell_m",
        "must be > 0",
    ),
    (
        "planner_grid_safe_below_block",
        edit("agents.leader", {"stack": "route_planner", "grid": {"safe_m": 0.05}}),
        "agents.leader.grid",
        "must be below safe_m",
    ),
    (
        "planner_grid_evidence_past_a_byte",
        edit("agents.leader", {"stack": "route_planner", "grid": {"evidence_max": 300}}),
        "agents.leader.grid.evidence_max",
        "must be at most 255, got 300",
    ),
    (
        "planner_stop_beyond_slow",
        edit("agents.leader", {"stack": "route_planner", "stop_m": 0.3}),
        "agents.leader",
        "must be below slow_m",
    ),
    (
        "role_without_stack",
        lambda data: (drop("agents.follower")(data), edit("robots.1.role", "scout")(data)),
        "robots[1].role",
        "no default stack",
    ),
    (
        "agents_for_absent_role",
        edit("agents.folower", {"stack": "braitenberg"}),
        "agents.folower",
        "did you mean 'follower'",
    ),
]


def _load(tmp_path, monkeypatch, text: str) -> str:
    """The one-line error message of loading ``text`` as worlds/x.yaml (named relatively)."""
    (tmp_path / "worlds").mkdir()
    (tmp_path / FILE).write_text(text)
    monkeypatch.chdir(tmp_path)
    with pytest.raises(WorldError) as info:
        load_world(FILE)
    message = str(info.value)
    assert "\n" not in message
    return message


@pytest.mark.parametrize(
    "mutate, field, word", [c[1:] for c in SEMANTIC], ids=[c[0] for c in SEMANTIC]
)
def test_bad_value_names_file_and_field(tmp_path, monkeypatch, mutate, field, word) -> None:
    data = copy.deepcopy(yaml.safe_load(GOOD))
    mutate(data)
    message = _load(tmp_path, monkeypatch, yaml.safe_dump(data))
    assert message.startswith(f"{FILE}: {field}: ")
    assert word in message.removeprefix(f"{FILE}: {field}: ")


def _alias_bomb() -> str:
    lines = ["a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    lines += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 10)}]" for i in range(1, 9)]
    return "\n".join(lines) + "\n"


# (id, file text, expected location after the file name, a word of the message)
RAW = [
    (
        "yaml_syntax",
        "name: x\narena: {size: [1, 1]\nrobots: []\n",
        "line 3, column ",
        "invalid YAML",
    ),
    ("empty", "", "", "empty"),
    ("only_comments", "# nothing here\n", "", "empty"),
    ("top_level_list", "- name: x\n", "", "mapping"),
    ("top_level_scalar", "just words\n", "", "mapping"),
    (
        "python_object_tag",
        "name: !!python/object/apply:os.system [ls]\n",
        "line 1, column 7",
        "not allowed",
    ),
    ("custom_tag", "name: !secret x\n", "line 1, column 7", "not allowed"),
    ("alias_bomb", _alias_bomb(), "line ", "alias bomb"),
    ("recursive_alias", "name: &a [*a]\n", "line 1, column 7", "recursive"),
    ("duplicate_key", "name: a\nseed: 1\nname: b\n", "line 3, column 1", "duplicate key 'name'"),
    ("too_deep", "name: " + "[" * 1000 + "]" * 1000 + "\n", "", "too deep"),
]


@pytest.mark.parametrize("text, where, word", [c[1:] for c in RAW], ids=[c[0] for c in RAW])
def test_bad_file_names_file_and_position(tmp_path, monkeypatch, text, where, word) -> None:
    message = _load(tmp_path, monkeypatch, text)
    assert message.startswith(f"{FILE}: {where}")
    assert word in message


@pytest.mark.parametrize("make", ["missing", "directory", "not_utf8"])
def test_unreadable_file_is_a_one_line_error(tmp_path, monkeypatch, make) -> None:
    monkeypatch.chdir(tmp_path)
    if make == "directory":
        (tmp_path / "w.yaml").mkdir()
    elif make == "not_utf8":
        (tmp_path / "w.yaml").write_bytes(b"name: \xff\xfe\n")
    with pytest.raises(WorldError) as info:
        load_world("w.yaml")
    reason = (
        "no such world file, nor a bundled world" if make == "missing" else "cannot read file: "
    )
    assert str(info.value).startswith(f"w.yaml: {reason}")
    assert "\n" not in str(info.value)


def test_a_misspelt_world_name_gets_the_nearest_bundled_names(tmp_path, monkeypatch) -> None:
    """The Python API says what the command line says: not a file, not a bundled world, and the
    bundled names nearest to the one given."""
    monkeypatch.chdir(tmp_path)
    with pytest.raises(WorldError, match=r"^u_trapp: no such world file.*'u_trap'.*--list-worlds"):
        load_world("u_trapp")


def _leaves(node: Any, path: tuple = ()) -> list[tuple]:
    if isinstance(node, dict):
        return [path] + [p for k, v in node.items() for p in _leaves(v, (*path, k))]
    if isinstance(node, list):
        return [path] + [p for i, v in enumerate(node) for p in _leaves(v, (*path, i))]
    return [path]


ODD_VALUES = [
    None,
    True,
    "x",
    -1,
    0,
    0.5,
    1e9,
    float("nan"),
    [],
    [1.0],
    [1.0, 2.0, 3.0],
    {},
    {"a": 1},
]


def test_any_odd_value_anywhere_is_a_world_error_or_accepted() -> None:
    """Replacing any node of a good world with an odd value never crashes the loader."""
    good = yaml.safe_load(GOOD)
    for path in _leaves(good)[1:]:
        for value in ODD_VALUES:
            data = copy.deepcopy(good)
            node = data
            for key in path[:-1]:
                node = node[key]
            node[path[-1]] = value
            try:
                world_from_data(data, FILE)
            except WorldError as error:
                assert "\n" not in str(error) and str(error).startswith(f"{FILE}: ")
