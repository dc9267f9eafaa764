"""Every script under scripts/ keeps the promise (issue 25, class 5): NaN, infinite, zero, negative
or absurd durations and counts are one-line usage errors with exit 2 before any work; Ctrl-C or
SIGTERM ends it with exit 130 and one line, no traceback — also while its modules import."""

from __future__ import annotations

import ast
import os
import runpy
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.helpers import default_sigint

REPO = Path(__file__).resolve().parents[2]
SCRIPTS = sorted(p for p in (REPO / "scripts").glob("*.py") if not p.name.startswith("_"))
MAIN = {"study_fuzzy": "study_main", "tune_fuzzy": "tune_main"}

HOSTILE = [
    ("study_swarm", ["--duration", "nan"], "--duration"),
    ("study_swarm", ["--duration", "inf"], "--duration"),
    ("study_swarm", ["--duration", "-inf"], "--duration"),
    ("study_swarm", ["--duration", "0"], "--duration"),
    ("study_swarm", ["--duration", "-2"], "--duration"),
    ("study_swarm", ["--duration", "1e300"], "--duration"),
    ("study_swarm", ["--seeds", "nan"], "--seeds"),
    ("study_swarm", ["--seeds", "0"], "--seeds"),
    ("study_swarm", ["--seeds", "2.5"], "--seeds"),
    ("study_swarm", ["--seeds", "1000000000000"], "--seeds"),
    ("study_swarm", ["--acceptance-seeds", "-1"], "--acceptance-seeds"),
    ("study_swarm", ["--workers", "nan"], "--workers"),
    ("study_fuzzy", ["--step-duration", "nan"], "--step-duration"),
    ("study_fuzzy", ["--fig10-seeds", "0"], "--fig10-seeds"),
    ("study_fuzzy", ["--seeds", "inf"], "--seeds"),
    ("study_pso_tuning", ["--noise-duration", "inf"], "--noise-duration"),
    ("study_pso_tuning", ["--noise-duration", "nan"], "--noise-duration"),
    ("study_pso_tuning", ["--particles", "1"], "--particles"),
    ("study_pso_tuning", ["--iterations", "0"], "--iterations"),
    ("study_pso_tuning", ["--noise-iterations", "99999999"], "--noise-iterations"),
    ("check_same_runs", ["snapshot", "runs/x", "--duration", "nan"], "--duration"),
    ("check_same_runs", ["snapshot", "runs/x", "--seed", "-1"], "--seed"),
    ("compare_engines", ["--seeds", "0"], "--seeds"),
    ("plan_li_chen", ["--iterations", "0"], "--iterations"),
    ("plan_li_chen", ["--iterations", "nan"], "--iterations"),
    ("plan_li_chen", ["--seed", "-3"], "--seed"),
    ("study_planners", ["--seeds", "nan"], "--seeds"),
    ("study_planners", ["--sweep-seeds", "-1"], "--sweep-seeds"),
    ("study_hybrid", ["--seeds", "0"], "--seeds"),
    ("study_tracking", ["--seeds", "inf"], "--seeds"),
    ("study_followers", ["--seeds", "10000000000"], "--seeds"),
    ("study_localization", ["--seed", "-5"], "--seed"),
    ("tune_fuzzy", ["--populations", "8", "0"], "--populations"),
    ("tune_fuzzy", ["--iterations", "nan"], "--iterations"),
    ("tune", ["--workers", "0"], "--workers"),
    ("study_swarm", ["--no-such-option"], "--no-such-option"),
]


def _main(name: str):
    return runpy.run_path(str(REPO / "scripts" / f"{name}.py"), run_name=f"script_{name}")[
        MAIN.get(name, "main")
    ]


@pytest.mark.parametrize(("script", "argv", "option"), HOSTILE)
def test_a_bad_count_or_duration_is_one_line_and_exit_2(script, argv, option, capsys, tmp_path):
    with pytest.raises(SystemExit) as caught:
        _main(script)([*argv, "--out", str(tmp_path / "out")] if script != "check_same_runs"
                      else argv)  # fmt: skip
    assert caught.value.code == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and option in lines[0], err
    assert "usage:" not in err and "Traceback" not in err
    assert not (tmp_path / "out").exists()


def test_every_script_handles_interrupts_before_its_first_slow_import():
    """Structure, for every script present and future: the interrupt handling is set up before
    any lfbullet import, and main runs under the shared ending (exit 130 / one-line errors)."""
    for path in SCRIPTS:
        tree = ast.parse(path.read_text(encoding="utf-8"))
        body = [node for node in tree.body if not isinstance(node, ast.Expr | ast.ImportFrom)
                or isinstance(node, ast.ImportFrom) and node.module != "__future__"]  # fmt: skip
        setup = next(
            i for i, node in enumerate(tree.body)
            if isinstance(node, ast.Expr) and isinstance(node.value, ast.Call)
            and getattr(node.value.func, "id", "") == "exit_on_interrupt"
        )  # fmt: skip
        for node in tree.body[:setup]:
            if isinstance(node, ast.Import | ast.ImportFrom):
                names = [a.name for a in node.names] if isinstance(node, ast.Import) else []
                module = getattr(node, "module", None) or ""
                assert module in ("__future__", "scripts._support") or set(names) <= {
                    "os",
                    "sys",
                }, f"{path.name}: {ast.unparse(node)} before exit_on_interrupt"
        guard = tree.body[-1]
        assert isinstance(guard, ast.If) and "run" in ast.unparse(guard), path.name
        assert body  # the script has a body


def _interrupt(script: str, argv: list[str], delay_s: float, signum: int, cwd: Path):
    proc = subprocess.Popen(
        [sys.executable, str(REPO / "scripts" / script), *argv],
        cwd=cwd,
        env={**os.environ, "PYTHONPATH": str(REPO)},
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        preexec_fn=default_sigint,
    )
    time.sleep(delay_s)
    proc.send_signal(signum)
    try:
        _, err = proc.communicate(timeout=300)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        pytest.fail(f"{script} went on for 300 s after the signal")
    return proc.returncode, err.decode()


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM], ids=["ctrl-c", "sigterm"])
@pytest.mark.parametrize("delay_s", [0.6, 2.0, 5.0])
def test_ctrl_c_or_sigterm_at_any_moment_exits_130_without_a_traceback(signum, delay_s, tmp_path):
    """0.6 s lands while numpy, pybullet and lfbullet import (seconds on a loaded machine); the
    later ones while the study builds or runs its worlds."""
    code, err = _interrupt(
        "study_swarm.py", ["--quick", "--workers", "1", "--out", str(tmp_path / "o")],
        delay_s, signum, tmp_path,
    )  # fmt: skip
    assert code == 130, err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert "interrupted" in err


@pytest.mark.parametrize("where", ["while importing", "inside main"])
def test_an_interrupt_a_c_extension_turned_into_an_import_error_still_exits_130(where, tmp_path):
    """A Ctrl-C landing inside a C extension's import (scipy's HiGHS, seen in CI) surfaces as
    ``ImportError: initialization failed`` caused by the KeyboardInterrupt: still exit 130 and
    one line, before ``run`` (the excepthook) and inside it."""
    failing = (
        "try:\n    raise KeyboardInterrupt\n"
        "except KeyboardInterrupt as cause:\n"
        "    raise ImportError('initialization failed') from cause\n"
    )
    body = failing if where == "while importing" else (
        "def main():\n" + "".join("    " + line + "\n" for line in failing.splitlines())
        + "run(main)\n"
    )  # fmt: skip
    script = tmp_path / "interrupted.py"
    script.write_text(
        "from scripts._support import exit_on_interrupt, run\n"
        "exit_on_interrupt('__main__')\n" + body
    )
    done = subprocess.run(
        [sys.executable, str(script)],
        env={**os.environ, "PYTHONPATH": str(REPO)},
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 130, done.stderr
    assert "Traceback" not in done.stderr and "interrupted" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1, done.stderr


def test_a_signal_stops_a_serial_study_after_the_run_it_ended(tmp_path):
    """With --workers 1 the runs are in the script's own process: the run that catches SIGTERM
    ends early and keeps its results, and the study stops there (it went on with every other
    run before: 10 seeds of 60 s here, minutes of work)."""
    argv = ["--only", "fig4a", "--seeds", "10", "--duration", "60", "--workers", "1"]
    code, err = _interrupt(
        "study_swarm.py", [*argv, "--out", str(tmp_path / "o")], 5.0, signal.SIGTERM, tmp_path
    )
    assert code == 130, err
    assert "Traceback" not in err and "interrupted" in err


FOLDER_OUTS = ["study_fuzzy", "tune", "study_hybrid", "study_planners", "train_ppo",
               "study_followers", "study_tracking", "plan_li_chen", "study_swarm",
               "study_pso_tuning"]  # fmt: skip
FILE_OUTS = ["compare_engines", "readme_picture"]


@pytest.mark.parametrize("script", FOLDER_OUTS + FILE_OUTS)
def test_an_out_of_the_wrong_kind_is_one_line_and_exit_2_before_any_work(script, capsys, tmp_path):
    """--out naming a file where a folder is written (or a folder where a file is) was a
    FileExistsError / IsADirectoryError traceback after the runs."""
    wrong = tmp_path / "taken"
    if script in FILE_OUTS:
        wrong.mkdir()
    else:
        wrong.write_text("a file the user keeps\n")
    with pytest.raises(SystemExit) as caught:
        _main(script)(["--out", str(wrong)])
    assert caught.value.code == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "--out" in lines[0] and "Traceback" not in lines[0], lines
    assert wrong.is_dir() if script in FILE_OUTS else wrong.read_text() == "a file the user keeps\n"
