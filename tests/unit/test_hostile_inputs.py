"""Hostile inputs: referenced files, non-files, oversize files, names and terminal escapes.

Each is refused at load time with one printable line naming the file (both files, for a file a
world references) and the field.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import pytest

from lfbullet.results.document import json_text
from lfbullet.world import WorldError, load_world, parse_world
from lfbullet.world.safe_yaml import MAX_FILE_BYTES

WORLD = """\
name: hostile
arena: {{size: [2.0, 2.0]}}
goal: {{position: [0.5, 0.0]}}
robots:
  - {{name: {name}, role: solo, pose: [0.0, 0.0, 0.0]}}
agents:
  solo: {{stack: step_probe, controller: fuzzy, tuned_file: '{tuned}'}}
"""

GOOD_TUNED = Path(__file__).resolve().parents[2] / "worlds" / "tuned" / "fuzzy_follower.yaml"


def _world_file(tmp_path: Path, tuned: str, name: str = "r0") -> Path:
    path = tmp_path / "hostile.yaml"
    path.write_text(WORLD.format(tuned=tuned, name=name), encoding="utf-8")
    return path


def _tuned(tmp_path: Path, edit) -> str:  # noqa: ANN001 - a text -> text function
    path = tmp_path / "tuned.yaml"
    path.write_text(edit(GOOD_TUNED.read_text(encoding="utf-8")), encoding="utf-8")
    return str(path)


def _refused(path: Path | str) -> str:
    with pytest.raises(WorldError) as caught:
        load_world(path)
    message = str(caught.value)
    assert message.isprintable(), message  # one line, no control characters
    return message


def test_the_bundled_tuned_file_loads(tmp_path):
    world = load_world(_world_file(tmp_path, str(GOOD_TUNED)))
    params = world.agents["solo"].params
    assert params.controller == "fuzzy" and params.tuned_file == str(GOOD_TUNED)


ALIAS_BOMB = "a: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{c}: &{c} [*{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}]\n"
    for p, c in zip("abcdef", "bcdefg", strict=True)
)


@pytest.mark.parametrize(
    ("edit", "field", "words"),
    [
        (lambda t: t.replace("- -0.16118", "- .nan", 1), "vector[0]", "finite"),
        (lambda t: t.replace("- -0.16118", "- .inf", 1), "vector[0]", "finite"),
        (lambda t: t.replace("controller: fuzzy", "kontroller: fuzzy"), "kontroller", "unknown"),
        (lambda t: t.replace("controller: fuzzy\n", ""), "controller", "required"),
        (
            lambda t: t.replace("controller: fuzzy", "controller: fuzzy\nextra: 1"),
            "extra",
            "unknown",
        ),
        (lambda t: t.replace("grid_points: 201", "grid_points: 1"), "fuzzy.grid_points", "least"),
        (lambda t: t.replace("- -0.16118", "- 5.0", 1), "", "out of order"),
        (lambda t: ALIAS_BOMB, "", "alias bomb"),
        (lambda t: "controller: [unclosed", "line 1", "invalid YAML"),
    ],
    ids=["nan", "inf", "typo", "missing", "extra", "bound", "unordered", "alias_bomb", "syntax"],
)
def test_a_bad_tuned_file_is_refused_naming_both_files(tmp_path, edit, field, words):
    tuned = _tuned(tmp_path, edit)
    world = _world_file(tmp_path, tuned)
    message = _refused(world)
    assert message.startswith(f"{world}: agents.solo.tuned_file: {tuned}: {field}")
    assert words in message


@pytest.mark.parametrize("special", ["/dev/zero", "fifo", "directory"])
def test_only_regular_files_are_read(tmp_path, special):
    path = {"/dev/zero": "/dev/zero", "fifo": str(tmp_path / "f"), "directory": str(tmp_path)}
    target = path[special]
    if special == "fifo":
        os.mkfifo(target)  # no writer: a blocking open or read would hang here
    assert "not a regular file" in _refused(target)  # as the world itself
    message = _refused(_world_file(tmp_path, target))  # and as a referenced file
    assert "tuned_file" in message and "not a regular file" in message


def test_a_file_over_the_limit_is_refused_without_reading_it_all(tmp_path):
    big = tmp_path / "big.yaml"
    with big.open("wb") as handle:
        handle.truncate(MAX_FILE_BYTES + 1)  # sparse: cheap to make, costly to read in full
    assert f"larger than {MAX_FILE_BYTES} bytes" in _refused(big)


@pytest.mark.parametrize(
    ("name", "shown"),
    [
        ('"r0\\n"', "'r0\\n'"),  # a trailing newline once slipped past re.match(...$)
        ('"r\\e[31mred"', "'r\\x1b[31mred'"),  # an ANSI escape reaches the terminal escaped
        ("-rf", "'-rf'"),
        ("x" * 65, "x" * 65),
    ],
    ids=["newline", "ansi", "dash", "long"],
)
def test_names_are_checked_whole_and_shown_escaped(tmp_path, name, shown):
    message = _refused(_world_file(tmp_path, str(GOOD_TUNED), name=name))
    assert "robots[0].name" in message and shown in message


def test_an_error_in_a_file_with_a_control_character_in_its_name_stays_one_line(tmp_path):
    path = tmp_path / "bad\x1b[2J\nname.yaml"
    path.write_text("name: [", encoding="utf-8")
    message = _refused(path)
    assert "\\x1b[2J\\nname.yaml" in message


def test_unknown_key_with_escape_is_shown_escaped():
    with pytest.raises(WorldError) as caught:
        parse_world('name: x\narena: {size: [1, 1]}\nrobots: []\n"\\e[2Jboom": 1\n')
    assert str(caught.value).isprintable() and "\\x1b[2Jboom" in str(caught.value)


def test_results_json_has_null_for_nan_and_infinity():
    text = json_text({"a": math.nan, "b": [1.0, math.inf, {"c": -math.inf}], "d": "nan"})
    strict = json.loads(text, parse_constant=lambda c: pytest.fail(f"bare {c} in JSON"))
    assert strict == {"a": None, "b": [1.0, None, {"c": None}], "d": "nan"}
