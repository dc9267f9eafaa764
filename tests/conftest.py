"""Shared fixtures."""

from __future__ import annotations

import pytest

from lfbullet.system.parallel import start_local_ray


@pytest.fixture(scope="session")
def local_ray():
    """One local Ray instance with 2 CPUs for the whole test session (starting one takes ~6 s)."""
    ray = pytest.importorskip("ray", reason="the ray extra is part of the test extra")
    if not ray.is_initialized():
        start_local_ray(2)
    yield ray
    ray.shutdown()
