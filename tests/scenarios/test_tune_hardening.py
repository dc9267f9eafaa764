"""scripts/tune.py keeps the promise (issue 25, classes 3 and 4): every size bounded and the
whole tuning estimated before work; every file it reads a regular file within the size limit; a
damaged checkpoint refused in one line naming it; every evaluation failing is exit 1 with no
tuned file; SIGTERM like Ctrl-C; one run per --out (a lock); a tuning folder and a run folder
never written into by the other."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import tests.helpers  # noqa: F401  (registers the test_fragile stack)
from lfbullet.cli import main as lfbullet_main
from lfbullet.system.run_lock import RunDirLock
from lfbullet.tuning.checkpoint import CHECKPOINT
from lfbullet.tuning.run import run_tuning
from lfbullet.tuning.spec import load_tuning
from tests.helpers import default_sigint, script_main
from tests.scenarios.test_tune import AVOID_WORLD, FRAGILE_WORLD, TINY, setup

ROOT = Path(__file__).resolve().parents[2]
main = script_main("tune")


def _one_line(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    err = [line for line in err if "simulations," not in line]  # the estimate line
    assert len(err) == 1, err
    assert "Traceback" not in err[0]
    return err[0]


@pytest.mark.parametrize(
    ("change", "field"),
    [
        (("particles: 4", "particles: 1000000"), "particles"),
        (("particles: 4", "particles: 1"), "particles"),
        (("iterations: 2", "iterations: 1000000000"), "iterations"),
        (("final_runs: 1", "final_runs: 1\nruns_per_evaluation: 100000"), "runs_per_evaluation"),
        (("final_runs: 1", "final_runs: 99999999"), "final_runs"),
        (("final_runs: 1", "final_runs: 1\npso: {neighbours: 100000}"), "pso.neighbours"),
        # each within its bound, their product is not: refused by the estimate
        (
            (
                "particles: 4\niterations: 2",
                "particles: 500\niterations: 5000\nruns_per_evaluation: 50",
            ),
            "iterations",
        ),
    ],
)
def test_every_size_is_bounded_before_any_work(tmp_path, capsys, change, field):
    path = setup(tmp_path, TINY.replace(*change), AVOID_WORLD)
    out = tmp_path / "out"
    assert main([str(path), "--out", str(out), "--backend", "serial"]) == 2
    line = _one_line(capsys)
    assert str(path) in line and field in line, line
    assert not (out / CHECKPOINT).exists()


def test_the_estimate_is_shown_before_work(tmp_path, capsys):
    path = setup(tmp_path, TINY.replace("iterations: 2", "iterations: 1"), AVOID_WORLD, 0.5)
    assert main([str(path), "--out", str(tmp_path / "o"), "--backend", "serial"]) == 0
    err = capsys.readouterr().err
    assert "tiny: about 16 simulations" in err  # 4 + 1 × 8 evaluations + 4 final runs


def _fifo(path: Path) -> Path:
    os.mkfifo(path)
    return path


@pytest.mark.parametrize("what", ["fifo", "directory", "device", "too large", "not utf-8"])
def test_the_tuning_file_and_its_world_are_read_only_if_regular_and_small(tmp_path, capsys, what):
    tuning = setup(tmp_path, TINY, AVOID_WORLD)
    world = tmp_path / "w.yaml"
    world.unlink()
    if what == "fifo":
        _fifo(world)  # a reader would block for ever
    elif what == "directory":
        world.mkdir()
    elif what == "device":
        world.symlink_to("/dev/zero")  # endless
    elif what == "too large":
        world.write_bytes(b"# " + b"x" * 6_000_000 + b"\n")
    else:
        world.write_bytes(b"name: \xff\xfe\n")
    assert main([str(tuning), "--out", str(tmp_path / "out"), "--backend", "serial"]) == 2
    assert str(tuning) in _one_line(capsys)
    # the tuning file itself, the same way
    assert main([str(world), "--out", str(tmp_path / "out2"), "--backend", "serial"]) == 2
    assert str(world) in _one_line(capsys)


def test_a_resumed_run_reads_its_world_copy_only_if_it_is_a_regular_file(tmp_path, capsys):
    out = _stopped_run(tmp_path)
    (out / "world.yaml").unlink()
    _fifo(out / "world.yaml")
    assert main(["--resume", str(out), "--backend", "serial"]) == 2
    assert "world.yaml" in _one_line(capsys)


def _stopped_run(tmp_path: Path) -> Path:
    """A run stopped after its first round, as Ctrl-C leaves it."""
    path = setup(tmp_path, TINY, AVOID_WORLD, 0.5)
    out = tmp_path / "out"
    assert main([str(path), "--out", str(out), "--backend", "serial", "--quick"]) in (0, 130)
    return out


def _stopped_checkpoint(tmp_path: Path) -> tuple[Path, dict]:
    path = setup(tmp_path, TINY, AVOID_WORLD, 0.5)
    tuning = load_tuning(path)
    out = tmp_path / "out"
    out.mkdir()
    (out / "tuning.yaml").write_text(path.read_text("utf-8"), "utf-8")
    (out / "world.yaml").write_text(tuning.world_text, "utf-8")
    run_tuning(tuning, out, backend="serial", stop=lambda: True)
    return out, json.loads((out / CHECKPOINT).read_text("utf-8"))


def _set(data: dict, dotted: str, value) -> dict:
    *keys, last = dotted.split(".")
    target = data
    for key in keys:
        target = target[key]
    if value is KeyError:
        del target[last]
    else:
        target[last] = value
    return data


DAMAGED = {
    "truncated": lambda text, data: text[: len(text) // 2],
    "empty": lambda text, data: "",
    "not an object": lambda text, data: "[1, 2, 3]",
    "not json": lambda text, data: "checkpoint: yes\n",
    "NaN in positions": lambda text, data: json.dumps(
        _set(data, "swarm.x", [[float("nan")] * len(r) for r in data["swarm"]["x"]])
    ),
    "a row missing": lambda text, data: json.dumps(_set(data, "swarm.x", data["swarm"]["x"][1:])),
    "a column missing": lambda text, data: json.dumps(
        _set(data, "swarm.v", [r[1:] for r in data["swarm"]["v"]])
    ),
    "infinite velocity": lambda text, data: json.dumps(
        _set(data, "swarm.v", [[float("inf")] * len(r) for r in data["swarm"]["v"]])
    ),
    "NaN in the history": lambda text, data: json.dumps(
        _set(data, "state.history", [float("nan")] * len(data["state"]["history"]))
    ),
    "history of the wrong length": lambda text, data: json.dumps(_set(data, "state.history", [])),
    "round beyond the tuning": lambda text, data: json.dumps(_set(data, "state.round", 99)),
    "negative count": lambda text, data: json.dumps(_set(data, "state.failures", -1)),
    "a state key missing": lambda text, data: json.dumps(_set(data, "state.round", KeyError)),
    "an array missing": lambda text, data: json.dumps(_set(data, "swarm.pbest", KeyError)),
    "strings for numbers": lambda text, data: json.dumps(_set(data, "swarm.gbest_f", "best")),
    "rng not a state": lambda text, data: json.dumps(_set(data, "swarm.rng", 7)),
    "final with NaN fitness": lambda text, data: json.dumps(
        _set(data, "state.final", {"vector": data["swarm"]["gbest"], "fitness": float("nan")})
    ),
}


@pytest.mark.parametrize("case", sorted(DAMAGED))
def test_a_damaged_checkpoint_is_refused_in_one_line_naming_it(tmp_path, capsys, case):
    out, data = _stopped_checkpoint(tmp_path)
    text = (out / CHECKPOINT).read_text("utf-8")
    (out / CHECKPOINT).write_text(DAMAGED[case](text, data), "utf-8")
    assert main(["--resume", str(out), "--backend", "serial"]) == 2
    line = _one_line(capsys)
    assert str(out / CHECKPOINT) in line, line
    assert not (out / "tuned.yaml").exists()


def test_when_every_evaluation_fails_it_exits_1_and_writes_no_tuned_file(tmp_path, capsys):
    """Every speed in the box crashes the fragile stack (as workers that cannot import lfbullet
    fail every task): nothing was learnt."""
    text = (
        "name: doomed\nworld: w.yaml\n"
        "parameters: [{path: runner.speed, lower: 4.5, upper: 6.0}]\n"
        "fitness: floreano_mondada\nparticles: 3\niterations: 2\nfinal_runs: 1\nseed: 1\n"
    )
    path = setup(tmp_path, text, FRAGILE_WORLD)
    out = tmp_path / "out"
    assert main([str(path), "--out", str(out), "--backend", "serial"]) == 1
    line = _one_line(capsys)
    assert "every one of the 3 simulations" in line and "failures.txt" in line, line
    assert not (out / "tuned.yaml").exists() and (out / "failures.txt").exists()


def test_sigterm_stops_like_ctrl_c_and_resume_gives_the_uninterrupted_result(tmp_path):
    path = setup(tmp_path, TINY.replace("iterations: 2", "iterations: 3"), AVOID_WORLD, 1.0)
    whole = tmp_path / "whole"
    whole.mkdir()
    reference = run_tuning(load_tuning(path), whole, backend="serial")
    out = tmp_path / "out"
    script = [sys.executable, str(ROOT / "scripts" / "tune.py")]
    proc = subprocess.Popen(
        [*script, str(path), "--out", str(out), "--backend", "serial"],
        cwd=ROOT,
        preexec_fn=default_sigint,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 300
    while not (out / CHECKPOINT).exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)  # a service manager's stop: the pid only
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 130, err
    assert "Traceback" not in err and f"--resume {out}" in err
    resumed = subprocess.run(
        [*script, "--resume", str(out), "--backend", "serial"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert resumed.returncode == 0, resumed.stderr
    final = json.loads((out / CHECKPOINT).read_text("utf-8"))["state"]["final"]
    np.testing.assert_array_equal(final["vector"], reference.vector)


def test_two_runs_into_one_out_are_refused_by_a_lock(tmp_path, capsys):
    path = setup(tmp_path, TINY, AVOID_WORLD, 0.5)
    out = tmp_path / "out"
    out.mkdir()
    with RunDirLock(out):  # as another tune.py holding it would
        assert main([str(path), "--out", str(out), "--backend", "serial"]) == 2
        assert "in use" in _one_line(capsys)
        assert not (out / "tuning.yaml").exists()


def test_a_world_run_into_a_tuning_folder_is_refused(tmp_path, capsys):
    out, _ = _stopped_checkpoint(tmp_path)
    before = (out / "world.yaml").read_text("utf-8")
    world = tmp_path / "small.yaml"
    world.write_text(
        "name: small\nsim: {duration_s: 0.2, stop: duration, engine: kinematic}\n"
        "arena: {size: [1.0, 1.0]}\nrobots: [{name: r, role: wanderer, pose: [0, 0, 0]}]\n",
        "utf-8",
    )
    assert lfbullet_main([str(world), "--out", str(out), "--quiet"]) == 2
    assert "tune.py" in _one_line(capsys)
    assert (out / "world.yaml").read_text("utf-8") == before
    assert not (out / "results.json").exists()


def test_tune_into_a_run_folder_is_refused(tmp_path, capsys):
    world = tmp_path / "small.yaml"
    world.write_text(
        "name: small\nsim: {duration_s: 0.2, stop: duration, engine: kinematic}\n"
        "arena: {size: [1.0, 1.0]}\nrobots: [{name: r, role: wanderer, pose: [0, 0, 0]}]\n",
        "utf-8",
    )
    run = tmp_path / "run"
    assert lfbullet_main([str(world), "--out", str(run), "--quiet"]) == 0
    capsys.readouterr()
    before = (run / "world.yaml").read_text("utf-8")
    path = setup(tmp_path, TINY, AVOID_WORLD, 0.5)
    assert main([str(path), "--out", str(run), "--backend", "serial"]) == 2
    assert "world's run" in _one_line(capsys)
    assert (run / "world.yaml").read_text("utf-8") == before
    assert main(["--resume", str(run), "--backend", "serial"]) == 2
