"""The pyswarms peer of the PSO bench runs without side effects: no report.log in the working
directory, the root logger's handlers and numpy's global generator as they were, and the same
best value for the same seed (pyswarms draws from numpy's global generator)."""

from __future__ import annotations

import logging
import logging.config
import os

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
    monkeypatch.chdir(tmp_path)
    root = logging.getLogger()
    handlers, level = root.handlers[:], root.level
    np.random.seed(123)  # noqa: NPY002
    expected = np.random.random()  # noqa: NPY002
    np.random.seed(123)  # noqa: NPY002
    with _pyswarms_sandbox(7):
        _configure_like_pyswarms()
        drawn = np.random.random()  # noqa: NPY002
    assert list(tmp_path.iterdir()) == []
    assert root.handlers == handlers and root.level == level
    # the global generator's state was put back:
    assert np.random.random() == expected  # noqa: NPY002
    np.random.seed(7)  # noqa: NPY002
    # inside, seeded with the run's seed:
    assert drawn == np.random.random()  # noqa: NPY002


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
