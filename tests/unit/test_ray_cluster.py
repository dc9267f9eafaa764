"""--backend ray: a private local instance unless a cluster is named (--ray-address or
RAY_ADDRESS), which is joined with lfbullet shipped as a runtime environment and checked node by
node before any work (issue 25, class 10). Tests never attach to a cluster they did not start."""

from __future__ import annotations

import argparse
import importlib
import os
import sys

import pytest

from lfbullet.system import ray_cluster
from lfbullet.system.parallel import add_parallel_arguments, evaluate
from lfbullet.system.ray_cluster import RayClusterError, check_ray_nodes, start_local_ray
from tests.tasks import square

ray = pytest.importorskip("ray", reason="the ray extra is part of the test extra")


class _Init:
    """Stands in for ray.init: records its arguments, then fails like an unreachable cluster."""

    def __init__(self) -> None:
        self.calls: list[dict] = []

    def __call__(self, **kwargs):
        self.calls.append(kwargs)
        raise ConnectionError("Failed to connect to GCS within 60 seconds\n(details)")


@pytest.fixture
def fake_init(monkeypatch):
    init = _Init()
    monkeypatch.setattr(ray, "init", init)
    monkeypatch.setattr(ray, "is_initialized", lambda: False)
    return init


@pytest.fixture
def no_address():
    saved = os.environ.pop("RAY_ADDRESS", None)
    yield
    os.environ.pop("RAY_ADDRESS", None)
    if saved is not None:
        os.environ["RAY_ADDRESS"] = saved


def test_the_local_instance_never_attaches_to_a_cluster_already_running(fake_init, no_address):
    with pytest.raises(ConnectionError):
        start_local_ray(2)
    (call,) = fake_init.calls
    # address="local" always starts a new instance; without it ray.init finds a running cluster
    # (ray start --head on the machine) and raises because num_cpus is given.
    assert call["address"] == "local" and call["num_cpus"] == 2


def test_without_an_address_evaluate_starts_a_private_instance(fake_init, no_address):
    with pytest.raises(ConnectionError):
        evaluate(square, [1, 2], backend="ray", workers=1)
    assert fake_init.calls[0]["address"] == "local"


@pytest.mark.parametrize("address", ["ray://head.example:10001", "10.0.0.9:6379", "auto"])
def test_a_named_cluster_is_joined_with_lfbullet_shipped_or_refused_in_one_line(
    fake_init, no_address, address, monkeypatch
):
    monkeypatch.setattr(ray_cluster, "_unreachable", lambda address: "")  # something answers
    os.environ["RAY_ADDRESS"] = address
    with pytest.raises(RayClusterError) as caught:
        evaluate(square, [1, 2], backend="ray", workers=1)
    (call,) = fake_init.calls
    assert call["address"] == address and "num_cpus" not in call
    (shipped,) = call["runtime_env"]["py_modules"]
    assert os.path.isfile(os.path.join(shipped, "simulation", "loop.py"))
    message = str(caught.value)
    assert "\n" not in message and repr(address) in message and "RAY_ADDRESS" in message


def test_the_ray_address_option_names_the_cluster_for_every_evaluation(no_address):
    parser = argparse.ArgumentParser()
    add_parallel_arguments(parser)
    args = parser.parse_args(["--backend", "ray", "--ray-address", "ray://head:10001"])
    assert args.ray_address == "ray://head:10001"
    assert ray_cluster.ray_address() == "ray://head:10001"
    for bad in ("", "   ", "ray://head\n:1"):
        with pytest.raises(SystemExit):
            parser.parse_args(["--ray-address", bad])


def test_an_empty_variable_means_no_cluster(no_address):
    os.environ["RAY_ADDRESS"] = "  "
    assert ray_cluster.ray_address() is None


def test_a_node_that_cannot_import_the_evaluation_is_named_before_any_work(local_ray, tmp_path):
    """The node check receives the evaluation's function on each node: one whose module exists
    only on the driver (as lfbullet would on a node it is not installed on) is reported."""
    module = tmp_path / "only_on_the_driver_i25.py"
    module.write_text("def double(x):\n    return 2 * x\n", encoding="utf-8")
    sys.path.insert(0, str(tmp_path))
    try:
        fn = importlib.import_module("only_on_the_driver_i25").double
    finally:
        sys.path.remove(str(tmp_path))
        module.unlink()
    try:
        problems = check_ray_nodes(local_ray.put(fn), timeout_s=120)
        assert problems and "only_on_the_driver_i25" in problems[0], problems
        assert check_ray_nodes(local_ray.put(square), timeout_s=120) == []
    finally:
        sys.modules.pop("only_on_the_driver_i25", None)


def test_an_address_nothing_answers_at_is_refused_at_once(no_address, fake_init):
    import socket

    with socket.socket() as s:  # a port that was free a moment ago: nothing listens there
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    os.environ["RAY_ADDRESS"] = f"127.0.0.1:{port}"
    with pytest.raises(RayClusterError, match="cannot reach"):
        evaluate(square, [1], backend="ray", workers=1)
    assert fake_init.calls == []  # refused before ray.init, which retries for minutes
