"""Tuning files: strict schema, parameters checked against the world, one-line errors (exit 2)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from lfbullet.tuning.spec import load_tuning
from lfbullet.world import WorldError
from tests.helpers import script_main

ROOT = Path(__file__).resolve().parents[2]
main = script_main("tune")
AVOID = ROOT / "worlds" / "pso_avoidance.yaml"
STEP = ROOT / "worlds" / "step_follower.yaml"


def tuning_file(tmp_path, body: str, world: Path = AVOID) -> Path:
    path = tmp_path / "t.yaml"
    path.write_text(f"name: t\nworld: {world}\nfitness: floreano_mondada\n{body}", "utf-8")
    return path


WEIGHTS = "parameters: [{path: wanderer.weights, lower: -100, upper: 100}]\n"


def test_a_good_file_gives_the_box_and_the_hand_tuned_values(tmp_path):
    body = (
        "parameters:\n"
        "  - {path: wanderer.weights, lower: -100, upper: 100}\n"
        "  - {path: wanderer.divisor, lower: 100, upper: 600}\n"
        "initial: hand_tuned\n"
    )
    tuning = load_tuning(tuning_file(tmp_path, body))
    lower, upper = tuning.box()
    assert tuning.size == 17 and lower.shape == upper.shape == (17,)
    assert lower[16] == 100 and upper[0] == 100
    params = tuning.world.agents["wanderer"].params
    np.testing.assert_array_equal(tuning.hand_tuned(), [*params.weights, params.divisor])


@pytest.mark.parametrize(
    ("body", "world", "message"),
    [
        (
            "parameters: [{path: wanderer.weightz, lower: -1, upper: 1}]\n",
            AVOID,
            "parameters[0].path: unknown parameter 'weightz' of stack braitenberg "
            "(did you mean 'weights'?)",
        ),
        (
            "parameters: [{path: wanderer.weights, lower: 5, upper: -5}]\n",
            AVOID,
            "parameters[0]: bounds reversed or empty: lower 5 must be below upper -5",
        ),
        (
            "parameters: [{path: follower.controller, lower: 0, upper: 1}]\n",
            STEP,
            "parameters[0].path: follower.controller is not numeric (it is the string "
            "'proportional')",
        ),
        (WEIGHTS + "particles: 0\n", AVOID, "particles: must be at least 2, got 0"),
        (WEIGHTS + "particle: 4\n", AVOID, "particle: unknown key (did you mean 'particles'?)"),
        (
            "parameters: [{path: wandrer.weights, lower: -1, upper: 1}]\n",
            AVOID,
            "parameters[0].path: no role 'wandrer' in the world's agents (did you mean",
        ),
        (
            "parameters: [{path: wanderer.divisor, lower: -10, upper: 500}]\n",
            AVOID,
            "parameters[0].lower: -10 is outside what wanderer.divisor accepts (> 0)",
        ),
        (
            "parameters: [{path: wanderer.weights, lower: 0, upper: 1}]\ninitial: hand_tuned\n",
            AVOID,
            "lies outside [0, 1]",
        ),
        (WEIGHTS + "strategy: everyone\n", AVOID, "strategy: the string 'everyone' is not one"),
        (WEIGHTS + "iterations: two\n", AVOID, "iterations: expected an integer"),
    ],
)
def test_bad_files_are_one_line_errors_naming_file_and_field(tmp_path, body, world, message):
    path = tuning_file(tmp_path, body, world)
    with pytest.raises(WorldError) as info:
        load_tuning(path)
    text = str(info.value)
    assert text.startswith(f"{path}: ") and message in text
    assert "\n" not in text


def test_the_script_exits_2_with_one_line(tmp_path, capsys):
    path = tuning_file(tmp_path, WEIGHTS + "particles: 0\n")
    assert main([str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.endswith(f": {path}: particles: must be at least 2, got 0")  # "<script>: ..."
    assert "\n" not in err
    assert not (tmp_path / "out").exists()
