"""The evaluation interface returns results in task order on every local backend."""

from __future__ import annotations

import pytest

from lfbullet.parallel import evaluate


def _square(x: int) -> int:
    return x * x


@pytest.mark.parametrize("backend", ["serial", "process"])
def test_results_in_task_order(backend):
    assert evaluate(_square, list(range(7)), backend=backend, workers=2) == [
        x * x for x in range(7)
    ]


def test_unknown_backend_is_an_error():
    with pytest.raises(ValueError, match="unknown backend"):
        evaluate(_square, [1, 2], backend="carrier-pigeon", workers=2)
