"""The evaluation interface: task order, failures as values, worker caps, progress, Ray."""

from __future__ import annotations

import argparse
import io

import pytest

from lfbullet.system.parallel import (
    EvaluationError,
    TaskFailure,
    add_parallel_arguments,
    evaluate,
    resolve_workers,
)
from tests.tasks import die_on_two, square, square_but_not_three


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


@pytest.mark.parametrize("backend", ["serial", "process"])
def test_results_in_task_order(backend):
    assert evaluate(square, list(range(7)), backend=backend, workers=2) == [x * x for x in range(7)]


def test_unknown_backend_is_an_error():
    with pytest.raises(ValueError, match="unknown backend"):
        evaluate(square, [1, 2], backend="carrier-pigeon", workers=2)


@pytest.mark.parametrize("backend", ["serial", "process"])
def test_a_failing_task_comes_back_as_a_value_naming_its_parameters(backend):
    tasks = [(i, f"p{i}") for i in range(5)]
    out = evaluate(
        square_but_not_three,
        [i for i, _ in tasks],
        backend=backend,
        workers=2,
        errors="return",
        describe=lambda x: f"x={x}",
    )
    assert [o for k, o in enumerate(out) if k != 3] == [0, 1, 4, 16]
    failure = out[3]
    assert isinstance(failure, TaskFailure)
    assert failure.index == 3 and failure.task == "x=3"
    assert failure.error == "ValueError: three is not allowed (got 3)"
    assert "square_but_not_three" in failure.traceback
    assert str(failure) == "task 3 (x=3) failed: ValueError: three is not allowed (got 3)"


def test_failures_raise_one_error_after_every_task_ran():
    with pytest.raises(EvaluationError) as info:
        evaluate(square_but_not_three, [3, 1, 3], backend="serial")
    assert [f.index for f in info.value.failures] == [0, 2]
    assert str(info.value).startswith("2 of 3 tasks failed; task 0 (3) failed: ValueError")


def test_a_dead_worker_fails_tasks_instead_of_the_evaluation():
    out = evaluate(die_on_two, [0, 1, 2], backend="process", workers=2, errors="return")
    assert isinstance(out[2], TaskFailure)
    assert "BrokenProcessPool" in out[2].error
    assert all(o == i or isinstance(o, TaskFailure) for i, o in enumerate(out))


def test_workers_are_capped_by_the_cores():
    assert resolve_workers(8, cores=2) == 2
    assert resolve_workers(1, cores=2) == 1
    assert resolve_workers(None, cores=3) == 3
    with pytest.raises(ValueError, match="at least 1"):
        resolve_workers(0, cores=2)


def test_progress_line_only_on_a_terminal(monkeypatch):
    terminal = _Terminal()
    monkeypatch.setattr("sys.stderr", terminal)
    evaluate(square, [1, 2, 3], backend="serial", progress="squares")
    text = terminal.getvalue()
    assert "\rsquares: 3/3 runs" in text and "ETA 0:00" in text and text.endswith("\n")
    piped = io.StringIO()
    monkeypatch.setattr("sys.stderr", piped)
    evaluate(square, [1, 2, 3], backend="serial", progress="squares")
    assert piped.getvalue() == ""


def test_script_options_are_checked():
    parser = argparse.ArgumentParser()
    add_parallel_arguments(parser, workers=2)
    args = parser.parse_args(["--backend", "ray"])
    assert (args.backend, args.workers) == ("ray", 2)
    with pytest.raises(SystemExit):
        parser.parse_args(["--workers", "0"])
    with pytest.raises(SystemExit):
        parser.parse_args(["--backend", "mpi"])


def test_ray_gives_the_process_pool_results_and_failures(local_ray):
    tasks = list(range(6))
    ray_out = evaluate(square_but_not_three, tasks, backend="ray", workers=2, errors="return")
    pool_out = evaluate(square_but_not_three, tasks, backend="process", workers=2, errors="return")
    assert ray_out[:3] == pool_out[:3] and ray_out[4:] == pool_out[4:]
    assert ray_out[3].error == pool_out[3].error
    assert "square_but_not_three" in ray_out[3].traceback


def test_a_run_that_caught_an_interrupt_stops_a_serial_evaluation():
    """Simulation.run ends early on Ctrl-C / SIGTERM and notes it; a study running its
    simulations in this process stops after that run instead of starting the next one."""
    from lfbullet.system import interrupts

    ran = []

    def task(k: int) -> int:
        ran.append(k)
        if k == 1:
            interrupts.note_caught()
        return k

    interrupts.note_caught()  # an old one, from before this evaluation, is not counted
    with pytest.raises(KeyboardInterrupt):
        evaluate(task, [0, 1, 2, 3], backend="serial")
    assert ran == [0, 1]
    assert evaluate(task, [2, 3], backend="serial") == [2, 3]


def test_an_interrupted_process_pool_leaves_no_worker_running(tmp_path):
    """Ctrl-C in the caller ends the evaluation now: the workers' runs in progress and the
    tasks queued to them do not go on after the script has exited (they did, for minutes)."""
    import os
    import signal
    import subprocess
    import sys
    import time
    from pathlib import Path

    from tests.helpers import default_sigint

    program = (
        "import sys\nfrom lfbullet.system.parallel import evaluate\n"
        "from tests.tasks import note_pid_and_sleep\n"
        "try:\n"
        f"    evaluate(note_pid_and_sleep, [{str(tmp_path)!r}] * 6, backend='process', workers=2)\n"
        "except KeyboardInterrupt:\n    sys.exit(130)\n"
    )
    repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    caller = subprocess.Popen(
        [sys.executable, "-c", program], cwd=repo, preexec_fn=default_sigint,
        env={**os.environ, "PYTHONPATH": repo},
    )  # fmt: skip
    for _ in range(600):  # both workers started their task
        if len(list(tmp_path.iterdir())) == 2:
            break
        time.sleep(0.1)
    workers = [int(p.name) for p in tmp_path.iterdir()]
    assert len(workers) == 2
    caller.send_signal(signal.SIGINT)
    assert caller.wait(timeout=60) == 130

    def alive(pid: int) -> bool:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return False
        return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"  # a zombie is gone

    for _ in range(100):
        if not any(alive(pid) for pid in workers):
            break
        time.sleep(0.1)
    assert not any(alive(pid) for pid in workers)
