"""PSO peer check: our variants beside pyswarms' GlobalBestPSO on the standard functions.

Same swarm size, same number of swarm evaluations, clip-to-bounds on both sides; pyswarms runs
with the constriction-equivalent inertia coefficients (w = 0.7298, c1 = c2 = 1.4962) and no
velocity clamp, like our ``constriction`` variant. pyswarms draws from numpy's global generator
internally (it takes no Generator): each run hands its drawing modules a numpy whose ``random``
is a local ``RandomState`` seeded with the run's seed, so pyswarms' medians are deterministic per
seed and numpy's global state is never touched. pyswarms also
configures the root logger when it is imported and each time it builds an optimiser, with a
file handler writing ``report.log`` into the current directory; it runs in a temporary
directory and the root logger's handlers are put back (:func:`_pyswarms_sandbox`).
Timings (CPU time of this process, so other processes' load does not count) are per ask/tell
round on Sphere (cheap, so the optimiser's own cost dominates), best
of interleaved repeats so that load from other processes hits both sides alike.
"""

from __future__ import annotations

import contextlib
import logging
import os
import tempfile
import time
from collections.abc import Iterator

import numpy as np

from lfbullet.bench import installed
from lfbullet.pso.swarm import Swarm
from lfbullet.pso.testfunctions import FUNCTIONS, sphere
from lfbullet.pso.variants import DPSO, GPSO, OPSO, Constriction

VARIANTS = {
    "opso": (OPSO(), "global"),
    "gpso": (GPSO(), "global"),
    "gpso-ring": (GPSO(), "ring"),
    "dpso": (DPSO(), "global"),
    "constriction": (Constriction(), "global"),
    "constriction-ring": (Constriction(), "ring"),
}
PARTICLES = 40


def _ours(name: str, fn, half: float, d: int, iters: int, seed: int) -> tuple[float, float]:
    variant, topology = VARIANTS[name]
    lo = np.full(d, -half)
    swarm = Swarm(
        variant, lo, -lo, PARTICLES, np.random.default_rng(seed), budget=iters, topology=topology
    )
    t0 = time.process_time()
    stats = swarm.step(iters, fn)
    return stats.best_value, (time.process_time() - t0) / iters


class _NumpyWithOwnRandom:
    """numpy as a pyswarms module sees it, except that ``np.random`` is a seeded local
    ``RandomState``: pyswarms draws reproducibly and numpy's global state is never touched.
    A local instance, because pyswarms calls the legacy module-level draws (``uniform``,
    ``random_sample``) that a ``Generator`` does not offer."""

    def __init__(self, seed: int) -> None:
        self.random = np.random.RandomState(seed)

    def __getattr__(self, name: str) -> object:
        return getattr(np, name)


@contextlib.contextmanager
def _pyswarms_sandbox(seed: int) -> Iterator[None]:
    """Run pyswarms without side effects: in a temporary working directory (its logging
    configuration opens ``report.log`` in the current directory), its drawing modules given a
    numpy whose ``random`` is a local generator seeded with ``seed`` (put back after), the root
    logger's handlers and level put back (pyswarms replaces them with its own)."""
    root = logging.getLogger()
    handlers, level = root.handlers[:], root.level
    cwd = os.getcwd()
    with tempfile.TemporaryDirectory() as tmp:
        os.chdir(tmp)
        try:
            # pyswarms' modules that draw random numbers, all from ``np.random``:
            from pyswarms.backend import generators, operators
            from pyswarms.backend import handlers as bound_handlers

            modules = (generators, bound_handlers, operators)
            own = _NumpyWithOwnRandom(seed)
            for module in modules:
                module.np = own  # type: ignore[attr-defined]
            try:
                yield
            finally:
                for module in modules:
                    module.np = np  # type: ignore[attr-defined]
        finally:
            for handler in root.handlers:
                if handler not in handlers:
                    handler.close()
            root.handlers[:] = handlers
            root.setLevel(level)
            os.chdir(cwd)


def _pyswarms(fn, half: float, d: int, iters: int, seed: int) -> tuple[float, float]:
    with _pyswarms_sandbox(seed):
        from pyswarms.single import GlobalBestPSO

        logging.getLogger("pyswarms").setLevel(logging.ERROR)
        lo = np.full(d, -half)
        init = np.random.default_rng(seed).uniform(-half, half, (PARTICLES, d))
        opt = GlobalBestPSO(
            PARTICLES,
            d,
            options={"c1": 1.4962, "c2": 1.4962, "w": 0.7298},
            bounds=(lo, -lo),
            bh_strategy="nearest",
            init_pos=init,
        )
        t0 = time.process_time()
        best, _ = opt.optimize(fn, iters, verbose=False)
        elapsed = time.process_time() - t0
    return float(best), elapsed / iters


def _onboard_cost(variant_name: str, rounds: int, repeats: int = 5) -> tuple[float, float]:
    """µs per round for 30 particles in 2-D (best of ``repeats`` blocks): total, minus fitness."""
    variant, topology = VARIANTS[variant_name]
    swarm = Swarm(
        variant,
        -np.ones(2),
        np.ones(2),
        30,
        np.random.default_rng(0),
        budget=rounds,
        topology=topology,
    )
    swarm.step(10, sphere)
    total = fit = np.inf
    for _ in range(repeats):
        t0 = time.process_time()
        for _ in range(rounds):
            swarm.tell(sphere(swarm.ask()))
        total = min(total, (time.process_time() - t0) / rounds)
        rows = swarm._eval[: swarm.n]
        t0 = time.process_time()
        for _ in range(rounds):
            sphere(rows)
        fit = min(fit, (time.process_time() - t0) / rounds)
    return total * 1e6, (total - fit) * 1e6


def _timing(d: int, iters: int, repeats: int, have_pyswarms: bool) -> dict[str, float]:
    """Best-of-``repeats`` µs per iteration on Sphere, runs interleaved so load hits all alike."""
    best: dict[str, float] = {}
    for r in range(repeats):
        for name in [*VARIANTS, "pyswarms"] if have_pyswarms else VARIANTS:
            half = FUNCTIONS["sphere"][1]
            run_one = _pyswarms if name == "pyswarms" else lambda *a, n=name: _ours(n, *a)
            t = run_one(sphere, half, d, iters, r)[1] * 1e6
            best[name] = min(best.get(name, np.inf), t)
    return best


def run(quick: bool) -> str:
    seeds, iters = (2, 100) if quick else (10, 1000)
    have_pyswarms = installed("pyswarms")
    names = [*VARIANTS, "pyswarms"] if have_pyswarms else list(VARIANTS)
    lines = [
        "## PSO family",
        "",
        f"{PARTICLES} particles, {iters} swarm evaluations, {seeds} seeds; best value "
        "median [min, max]. pyswarms = GlobalBestPSO (w 0.7298, c 1.4962, clip)."
        + ("" if have_pyswarms else " pyswarms is not installed: no peer column."),
        "",
        "| function | d | " + " | ".join(names) + " |",
        "|---|---|" + "---|" * len(names),
    ]
    for fname, (fn, half) in FUNCTIONS.items():
        for d in (10, 30):
            cells = []
            for name in names:
                vals = np.array(
                    [
                        (
                            _pyswarms(fn, half, d, iters, s)
                            if name == "pyswarms"
                            else _ours(name, fn, half, d, iters, s)
                        )[0]
                        for s in range(seeds)
                    ]
                )
                cells.append(f"{np.median(vals):.2e} [{vals.min():.1e}, {vals.max():.1e}]")
            lines.append(f"| {fname} | {d} | " + " | ".join(cells) + " |")
    repeats = 2 if quick else 5
    timing = {d: _timing(d, iters, repeats, have_pyswarms) for d in (10, 30)}
    ratio = have_pyswarms
    lines += [
        "",
        f"Per-iteration time on Sphere (µs, incl. the fitness; best of {repeats} "
        "interleaved runs)" + (" and ratio to pyswarms:" if ratio else ":"),
        "",
        "| variant | 10-D | 30-D |" + (" ratio 10-D | ratio 30-D |" if ratio else ""),
        "|---|---|---|" + ("---|---|" if ratio else ""),
    ]
    for name in names:
        row = f"| {name} | {timing[10][name]:.1f} | {timing[30][name]:.1f} |"
        if ratio:
            row += " | ".join(f" {timing[d][name] / timing[d]['pyswarms']:.2f}" for d in (10, 30))
            row += " |"
        lines.append(row)
    rounds = 500 if quick else 20000
    lines += [
        "",
        f"On-board cost, 30 particles in 2-D, Sphere, best of 5 x {rounds} rounds "
        "(µs per iteration):",
        "",
        "| variant | total | excluding fitness |",
        "|---|---|---|",
    ]
    for name in VARIANTS:
        total, core = _onboard_cost(name, rounds)
        lines.append(f"| {name} | {total:.1f} | {core:.1f} |")
    return "\n".join(lines) + "\n"
