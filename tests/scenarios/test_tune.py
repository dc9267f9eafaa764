"""The PSO tuner end to end, on tiny budgets: resume ≡ uninterrupted, Ray ≡ process pool,
failing candidates reported and survived, equal budgets, the tuned file loads into a world."""

from __future__ import annotations

import dataclasses
import io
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
from lfbullet.system.progress import ProgressLine
from lfbullet.tuning.checkpoint import CHECKPOINT, total_rounds
from lfbullet.tuning.run import run_tuning
from lfbullet.tuning.spec import load_tuning
from lfbullet.world import WorldError, parse_world
from tests.helpers import default_sigint, script_main

ROOT = Path(__file__).resolve().parents[2]
main = script_main("tune")

AVOID_WORLD = (ROOT / "worlds" / "pso_avoidance.yaml").read_text("utf-8")

TINY = """\
name: tiny
world: w.yaml
parameters:
  - {path: wanderer.weights, lower: -100, upper: 100}
fitness: floreano_mondada
strategy: individual_heterogeneous
particles: 4
iterations: 2
spawn: random
final_runs: 1
seed: 5
"""

FRAGILE_WORLD = """\
name: fragile
sim: {duration_s: 1.0, stop: duration}
arena: {size: [1.0, 1.0], walls: true}
robots:
  - {name: a, role: runner, pose: [-0.3, 0.0, 0.0]}
  - {name: b, role: runner, pose: [-0.3, 0.3, 0.0]}
agents:
  runner: {stack: test_fragile}
sensors:
  runner: {ring: null, gps: null, accelerometer: null}
"""


def setup(tmp_path: Path, tuning: str, world: str, seconds: float = 2.0) -> Path:
    (tmp_path / "w.yaml").write_text(
        world.replace("duration_s: 20,", f"duration_s: {seconds},"), "utf-8"
    )
    path = tmp_path / "t.yaml"
    path.write_text(tuning, "utf-8")
    return path


def checkpoint(out: Path) -> dict:
    return json.loads((out / CHECKPOINT).read_text("utf-8"))


def test_resumed_run_ends_exactly_where_an_uninterrupted_one_does(tmp_path):
    tuning = load_tuning(setup(tmp_path, TINY, AVOID_WORLD))
    whole, parts = tmp_path / "whole", tmp_path / "parts"
    whole.mkdir(), parts.mkdir()
    terminal = io.StringIO()
    line = ProgressLine(terminal, min_interval_s=0.0, enabled=True)
    done = run_tuning(tuning, whole, backend="serial", line=line)
    assert "tiny: iteration 2/2, runs 1/1, best " in terminal.getvalue()
    assert "evaluations/s, ETA 0:00" in terminal.getvalue()
    stopped = run_tuning(tuning, parts, backend="serial", stop=lambda: True)
    assert not stopped.finished and checkpoint(parts)["state"]["round"] == 1
    resumed = run_tuning(tuning, parts, backend="serial", resume=True)
    assert done.finished and resumed.finished
    np.testing.assert_array_equal(done.vector, resumed.vector)
    assert checkpoint(whole) == checkpoint(parts)
    # Budget: 4 initial + 2 iterations × (4 new + 4 re-evaluated personal bests).
    assert done.state.evaluations == 4 + 2 * 8
    assert len(done.state.history) == total_rounds(tuning) == 3


def test_ray_gives_the_process_pool_result(tmp_path, local_ray):
    tuning = load_tuning(
        setup(tmp_path, TINY.replace("iterations: 2", "iterations: 1"), AVOID_WORLD)
    )
    outs = {b: tmp_path / b for b in ("ray", "process")}
    results = {}
    for backend, out in outs.items():
        out.mkdir()
        results[backend] = run_tuning(tuning, out, backend=backend, workers=2)
    np.testing.assert_array_equal(results["ray"].vector, results["process"].vector)
    assert checkpoint(outs["ray"]) == checkpoint(outs["process"])


def test_failing_candidates_are_reported_and_the_tuning_goes_on(tmp_path, capsys):
    """Speeds above 4 rad/s crash the fragile stack: those runs are listed with their
    parameters, score −inf, and the tuner still returns a working speed. Plain PSO (twice the
    iterations) spends the noise-resistant budget exactly."""
    tuning_text = (
        "name: fragile\nworld: w.yaml\n"
        "parameters: [{path: runner.speed, lower: 0.5, upper: 6.0}]\n"
        "fitness: floreano_mondada\nparticles: 6\niterations: 1\nfinal_runs: 0\n"
        "noise_resistant: false\nseed: 1\n"
    )
    path = setup(tmp_path, tuning_text, FRAGILE_WORLD)
    out = tmp_path / "out"
    assert main([str(path), "--out", str(out), "--backend", "serial"]) == 0
    failures = (out / "failures.txt").read_text("utf-8")
    assert "ValueError: speed" in failures and "too fast" in failures and "seed " in failures
    state = checkpoint(out)["state"]
    assert state["failures"] >= 1 and state["evaluations"] == 6 + 1 * 2 * 6
    tuned = parse_world(
        FRAGILE_WORLD.replace(
            "{stack: test_fragile}", f"{{stack: test_fragile, params_file: {out / 'tuned.yaml'}}}"
        )
    )
    speed = tuned.agents["runner"].params.speed
    assert 0.5 <= speed <= 4.0
    assert "wrote" in capsys.readouterr().out


def test_tuned_file_loads_into_a_world_and_inline_keys_win(tmp_path):
    path = setup(tmp_path, TINY.replace("iterations: 2", "iterations: 1"), AVOID_WORLD, 1.0)
    out = tmp_path / "out"
    assert main([str(path), "--out", str(out), "--backend", "serial"]) == 0
    final = checkpoint(out)["state"]["final"]["vector"]
    entry = f"{{stack: braitenberg, params_file: {out / 'tuned.yaml'}}}"
    world = parse_world(AVOID_WORLD.replace("{stack: braitenberg}", entry))
    np.testing.assert_allclose(world.agents["wanderer"].params.weights, final, atol=1e-6)
    inline = entry.replace("}", ", divisor: 300}")
    params = (
        parse_world(AVOID_WORLD.replace("{stack: braitenberg}", inline)).agents["wanderer"].params
    )
    assert params.divisor == 300 and params.weights == world.agents["wanderer"].params.weights
    # a second start into the same directory is refused; --resume of a finished run is a no-op
    assert main([str(path), "--out", str(out)]) == 2
    assert main(["--resume", str(out), "--backend", "serial"]) == 0


def test_ctrl_c_stops_after_the_iteration_and_the_run_resumes(tmp_path):
    """SIGINT to the whole process group (a terminal's Ctrl-C, pool workers included) while
    iteration 1 runs: the script checkpoints that iteration, exits 130, and --resume finishes."""
    path = setup(tmp_path, TINY.replace("iterations: 2", "iterations: 3"), AVOID_WORLD, 1.0)
    out = tmp_path / "out"
    script = [sys.executable, str(ROOT / "scripts" / "tune.py")]
    proc = subprocess.Popen(
        [*script, str(path), "--out", str(out), "--workers", "2"],
        cwd=ROOT,
        start_new_session=True,
        preexec_fn=default_sigint,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 120
    while not (out / CHECKPOINT).exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "Traceback" not in err and f"--resume {out}" in err
    rounds = checkpoint(out)["state"]["round"]
    assert 1 <= rounds < 4
    resumed = subprocess.run(
        [*script, "--resume", str(out), "--backend", "serial"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert resumed.returncode == 0, resumed.stderr
    assert checkpoint(out)["state"]["round"] == 4 and (out / "tuned.yaml").exists()


def test_resume_refuses_a_checkpoint_of_other_settings(tmp_path):
    tuning = load_tuning(setup(tmp_path, TINY, AVOID_WORLD, 1.0))
    run_tuning(tuning, tmp_path, backend="serial", stop=lambda: True)
    other = dataclasses.replace(tuning, spec=dataclasses.replace(tuning.spec, particles=6))
    with pytest.raises(WorldError, match="written by a different tuning"):
        run_tuning(other, tmp_path, backend="serial", resume=True)
