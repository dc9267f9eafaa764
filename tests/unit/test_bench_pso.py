"""The pyswarms peer of the PSO bench runs without side effects: no report.log in the working
directory, the root logger's handlers as they were, numpy's global generator untouched, and the
same best value for the same seed (pyswarms' drawing modules get a seeded local generator)."""

from __future__ import annotations

import logging
import logging.config
import os
import sys
import types

import numpy as np
import pytest

from lfbullet.bench import installed
from lfbullet.bench.pso import _pyswarms, _pyswarms_sandbox


def _configure_like_pyswarms() -> None:
    """What pyswarms' Reporter does at import and for every optimiser it builds."""
    logging.config.dictConfig(
        {
            "version": 1,
            "disable_existing_loggers": False,
            "handlers": {
                "file": {
                    "class": "logging.FileHandler",
                    "filename": os.path.join(os.getcwd(), "report.log"),
                }
            },
            "root": {"handlers": ["file"], "level": "INFO"},
        }
    )


def test_the_sandbox_leaves_no_file_and_restores_logging_and_numpy(tmp_path, monkeypatch):
    """pyswarms' drawing modules (stand-ins here, so the test runs without the bench extra) see a
    local generator seeded with the run's seed; numpy's global state is never touched."""
    names = ("generators", "handlers", "operators")
    drawing = {name: types.ModuleType(f"pyswarms.backend.{name}") for name in names}
    for package in ("pyswarms", "pyswarms.backend"):
        monkeypatch.setitem(sys.modules, package, types.ModuleType(package))
    for name, module in drawing.items():
        module.np = np  # type: ignore[attr-defined]
        monkeypatch.setitem(sys.modules, module.__name__, module)
        setattr(sys.modules["pyswarms.backend"], name, module)
    monkeypatch.chdir(tmp_path)
    root = logging.getLogger()
    handlers, level = root.handlers[:], root.level
    before = np.random.get_state()  # noqa: NPY002
    with _pyswarms_sandbox(7):
        _configure_like_pyswarms()
        drawn = [module.np.random.random() for module in drawing.values()]
        assert all(module.np.zeros(2).shape == (2,) for module in drawing.values())
    assert list(tmp_path.iterdir()) == []
    assert root.handlers == handlers and root.level == level
    after = np.random.get_state()  # noqa: NPY002
    assert before[0] == after[0] and np.array_equal(before[1], after[1]) and before[2:] == after[2:]
    assert all(module.np is np for module in drawing.values())
    # one stream seeded with 7, shared by the modules in turn:
    assert drawn == list(np.random.RandomState(7).random(3))


def test_pyswarms_is_deterministic_per_seed_and_writes_nothing(tmp_path, monkeypatch):
    if not installed("pyswarms"):  # not importorskip: importing pyswarms writes report.log
        pytest.skip("pyswarms (the bench extra) is not installed")
    from lfbullet.pso.testfunctions import FUNCTIONS

    monkeypatch.chdir(tmp_path)
    fn, half = FUNCTIONS["rastrigin"]
    first = [_pyswarms(fn, half, 5, 50, seed)[0] for seed in (0, 1)]
    again = [_pyswarms(fn, half, 5, 50, seed)[0] for seed in (0, 1)]
    assert first == again
    assert list(tmp_path.iterdir()) == []
