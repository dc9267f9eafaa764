"""The Ray cluster that :mod:`lfbullet.system.parallel`'s ray backend runs on: a private local
instance unless ``RAY_ADDRESS`` / ``--ray-address`` names one (docs/parallel.md); a named
cluster's nodes are checked before any work."""

from __future__ import annotations

import os
import re
import socket
from collections.abc import Callable
from typing import Any

ANSI_ESCAPES = re.compile(r"\x1b\[[0-9;]*m")  # Ray colours its messages
_checked_clusters: set[str] = set()  # addresses whose nodes were checked in this process


RAY_ADDRESS_VARIABLE = "RAY_ADDRESS"


class RayClusterError(RuntimeError):
    """The Ray cluster named cannot be joined or cannot run lfbullet; ``str()`` is one line."""


def ray_address() -> str | None:
    """The cluster to join: ``--ray-address`` (which sets it) or the ``RAY_ADDRESS`` variable;
    None (or empty) starts a private local instance."""
    return os.environ.get(RAY_ADDRESS_VARIABLE, "").strip() or None


def start_local_ray(cpus: int) -> None:
    """Start a private local Ray instance with ``cpus`` CPUs whose workers run at the caller's
    priority.

    ``address="local"`` always starts a new instance: a Ray cluster already running on the
    machine (another user's ``ray start --head``) is neither joined nor disturbed (a plain
    ``ray.init(num_cpus=...)`` would find it and raise). By default Ray raises its workers'
    niceness (its ``worker_niceness`` setting: a driver at nice 10 got workers at 19) to keep
    its own daemons responsive; on a machine where anything else runs, those workers then get a
    small share of the CPU (a tuning measured 0.31× serial on a loaded 2-core machine). The
    process pool's workers run at the caller's priority, and with ``worker_niceness`` 0 so do
    Ray's.
    """
    import ray

    ray.init(
        address="local",
        num_cpus=cpus,
        log_to_driver=False,
        include_dashboard=False,
        _system_config={"worker_niceness": 0},
    )


_PACKAGE_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # lfbullet/


def join_ray_cluster(address: str) -> None:
    """Join the Ray cluster at ``address`` (``ray://host:10001``, ``host:6379`` or ``auto``)
    with this lfbullet shipped to its workers as a runtime environment (``py_modules``; the
    nodes need its dependencies, ``pip install lfbullet`` installs them);
    :class:`RayClusterError` (one line) when it cannot be reached. docs/parallel.md describes
    running on a cluster."""
    import ray

    unreachable = _unreachable(address)
    if unreachable:  # ray.init would retry for minutes
        raise RayClusterError(
            f"--backend ray: cannot reach the Ray cluster at {address!r} ({unreachable}); "
            f"unset {RAY_ADDRESS_VARIABLE} (or drop --ray-address) for a local instance"
        )
    try:
        ray.init(address=address, log_to_driver=False, runtime_env={"py_modules": [_PACKAGE_DIR]})
    except Exception as exc:  # noqa: BLE001 - whatever Ray raises, the user gets one line
        raise RayClusterError(
            f"--backend ray: cannot join the Ray cluster at {address!r} ({_first_line(exc)}); "
            f"unset {RAY_ADDRESS_VARIABLE} (or drop --ray-address) for a local instance"
        ) from None


def _unreachable(address: str, timeout_s: float = 10.0) -> str:
    """Why nothing answers at ``address`` (HOST:PORT or ray://HOST:PORT), or '' when something
    does or the address is not of that form (``auto``: Ray finds the local cluster itself)."""
    host, sep, port = address.removeprefix("ray://").rpartition(":")
    if not sep or not port.isdigit() or not host:
        return ""
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=timeout_s).close()
    except OSError as exc:
        return f"{host}:{port}: {exc.strerror or type(exc).__name__}"
    return ""


def _can_run(fn: Callable) -> str:
    """On a Ray node: receiving ``fn`` imported its module, so lfbullet and what that module
    needs import there (a node that cannot fails this task instead)."""
    return "" if callable(fn) else f"received {type(fn).__name__}, not a function"


def check_ray_nodes(fn_ref: Any, timeout_s: float = 300.0) -> list[str]:
    """Run :func:`_can_run` with the evaluation's function on every alive node of the joined
    cluster, before any task: one line per node that cannot run it (empty: all can)."""
    import ray
    from ray.util.scheduling_strategies import NodeAffinitySchedulingStrategy

    check = ray.remote(num_cpus=0)(_can_run)
    refs = {
        check.options(
            scheduling_strategy=NodeAffinitySchedulingStrategy(n["NodeID"], soft=False)
        ).remote(fn_ref): n.get("NodeManagerAddress") or n["NodeID"]
        for n in ray.nodes()
        if n.get("Alive")
    }
    problems = []
    for ref, where in refs.items():
        try:
            problem = ray.get(ref, timeout=timeout_s)
        except Exception as exc:  # noqa: BLE001 - a node that cannot import lfbullet, say
            problem = f"{type(exc).__name__}: {_first_line(exc)}"
        if problem:
            problems.append(f"node {where}: {problem}")
    return problems


def _check_cluster(fn_ref: Any) -> None:
    """Once per joined cluster: refuse (RayClusterError, one line) before any work when a node
    cannot run the evaluation."""
    address = ray_address()
    if address is None or address in _checked_clusters:
        return
    problems = check_ray_nodes(fn_ref)
    if problems:
        more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
        raise RayClusterError(
            f"--backend ray: the cluster at {address!r} cannot run this evaluation: "
            f"{problems[0]}{more} (install lfbullet's dependencies on every node: docs/parallel.md)"
        )
    _checked_clusters.add(address)


def _first_line(exc: BaseException) -> str:
    lines = [line.strip() for line in ANSI_ESCAPES.sub("", str(exc)).splitlines() if line.strip()]
    return lines[-1] if lines else type(exc).__name__
