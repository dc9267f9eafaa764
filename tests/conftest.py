"""Shared fixtures."""

from __future__ import annotations

import os

import pytest

from lfbullet.system.ray_cluster import start_local_ray

# Tests never attach to a Ray cluster they did not start: --backend ray in a test (and in the
# scripts it runs) starts a private local instance even where RAY_ADDRESS names a cluster.
os.environ.pop("RAY_ADDRESS", None)


@pytest.fixture(scope="session")
def local_ray():
    """One local Ray instance with 2 CPUs for the whole test session (starting one takes ~6 s)."""
    ray = pytest.importorskip("ray", reason="the ray extra is part of the test extra")
    if not ray.is_initialized():
        start_local_ray(2)
    yield ray
    ray.shutdown()
