"""BENCHMARKS.md's numbers as claims (lfbullet/bench/claims.py): each re-measured the way its
suite of ``scripts/bench.py`` measures it, one cell at a time.

Deterministic numbers (PSO best values: fixed seeds) are held to their printed precision and
the cheapest of them run in the test suite; timings get a factor (machine load moves them) and
run only from ``scripts/check_doc_numbers.py``.
"""

from __future__ import annotations

import re
import time
from functools import cache, partial

import numpy as np

from lfbullet.bench.doc_claim import Claim

BENCH = "BENCHMARKS.md"
NUMBER = r"([-+]?[0-9][0-9.]*(?:e[-+]?[0-9]+)?)"


def cell(key: tuple[str, ...], column: int, after: str = "") -> str:
    """Pattern of the number opening cell ``column`` (0-based, over the whole row) of the
    markdown table row whose first cells are ``key``; ``after``: a text the row comes after
    (the table's heading, when rows of two tables start alike)."""
    head = re.escape(after) + ".*?" if after else ""
    row = r"\| " + r" \| ".join(re.escape(k) for k in key) + r" \|"
    return head + row + r"[^|]*\|" * (column - len(key)) + r" " + NUMBER


# --- PSO family (scripts/bench.py pso) ----------------------------------------------------

PSO_VARIANTS = ("opso", "gpso", "gpso-ring", "dpso", "constriction", "constriction-ring")


@cache
def pso_median(variant: str, function: str, d: int, seeds: int = 10, iters: int = 1000) -> float:
    """Median best value over ``seeds`` of ``variant`` on ``function`` in ``d`` dimensions."""
    from lfbullet.bench.pso import _ours
    from lfbullet.pso.testfunctions import FUNCTIONS

    fn, half = FUNCTIONS[function]
    return float(np.median([_ours(variant, fn, half, d, iters, s)[0] for s in range(seeds)]))


@cache
def pyswarms_median(function: str, d: int, seeds: int = 10, iters: int = 1000) -> float:
    """pyswarms' median best value over ``seeds`` (seeded per run; needs the bench extra)."""
    from lfbullet.bench.pso import _pyswarms
    from lfbullet.pso.testfunctions import FUNCTIONS

    fn, half = FUNCTIONS[function]
    return float(np.median([_pyswarms(fn, half, d, iters, s)[0] for s in range(seeds)]))


def pso_sphere_us(variant: str, d: int) -> float:
    """µs per iteration on Sphere incl. the fitness, best of 5 (as the suite's timing table)."""
    from lfbullet.bench.pso import _ours
    from lfbullet.pso.testfunctions import FUNCTIONS

    _, half = FUNCTIONS["sphere"]
    from lfbullet.pso.testfunctions import sphere

    return min(_ours(variant, sphere, half, d, 1000, r)[1] for r in range(5)) * 1e6


@cache
def pyswarms_sphere_us(d: int) -> float:
    """pyswarms' µs per iteration on Sphere, best of 5 (needs the bench extra)."""
    from lfbullet.bench.pso import _pyswarms
    from lfbullet.pso.testfunctions import FUNCTIONS, sphere

    return min(_pyswarms(sphere, FUNCTIONS["sphere"][1], d, 1000, r)[1] for r in range(5)) * 1e6


def pso_ratio(variant: str, d: int) -> float:
    """Ours over pyswarms' µs per iteration on Sphere (the timing table's ratio columns)."""
    return pso_sphere_us(variant, d) / pyswarms_sphere_us(d)


def pso_onboard_us(variant: str) -> float:
    """On-board µs per iteration excluding the fitness, 30 particles in 2-D."""
    from lfbullet.bench.pso import _onboard_cost

    return _onboard_cost(variant, 20000)[1]


def _pso_claims() -> list[Claim]:
    from lfbullet.pso.testfunctions import FUNCTIONS

    cheap = {("constriction", "sphere", 10), ("opso", "sphere", 10), ("dpso", "rastrigin", 10)}
    claims = [
        Claim(
            f"pso: {variant} median best value, {function} {d}-D",
            BENCH,
            cell((function, str(d)), 2 + PSO_VARIANTS.index(variant)),
            "python scripts/bench.py pso",
            partial(pso_median, variant, function, d),
            factor=1.006,  # three significant figures; the seeds are fixed
            cheap=(variant, function, d) in cheap,
        )
        for function in FUNCTIONS
        for d in (10, 30)
        for variant in PSO_VARIANTS
    ]
    claims += [
        Claim(
            f"pso: pyswarms median best value, {function} {d}-D",
            BENCH,
            cell((function, str(d)), 2 + len(PSO_VARIANTS)),
            "python scripts/bench.py pso",
            partial(pyswarms_median, function, d),
            factor=1.006,  # seeded per run since 2026-12-22 (numpy's global generator)
        )
        for function in FUNCTIONS
        for d in (10, 30)
    ]
    claims += [
        Claim(
            f"pso: {variant} µs per iteration on Sphere {d}-D",
            BENCH,
            cell((variant,), 1 + (d == 30), after="Per-iteration time on Sphere"),
            "python scripts/bench.py pso",
            partial(pso_sphere_us, variant, d),
            factor=3.0,
        )
        for variant in PSO_VARIANTS
        for d in (10, 30)
    ]
    timing = "Per-iteration time on Sphere"
    claims += [
        Claim(
            f"pso: {variant} ratio to pyswarms on Sphere {d}-D",
            BENCH,
            cell((variant,), 3 + (d == 30), after=timing),
            "python scripts/bench.py pso",
            partial(pso_ratio, variant, d),
            factor=1.5,
        )
        for variant in PSO_VARIANTS
        for d in (10, 30)
    ]
    claims += [
        Claim(
            f"pso: pyswarms µs per iteration on Sphere {d}-D",
            BENCH,
            cell(("pyswarms",), 1 + (d == 30), after=timing),
            "python scripts/bench.py pso",
            partial(pyswarms_sphere_us, d),
            factor=3.0,
        )
        for d in (10, 30)
    ]
    claims += [
        Claim(
            f"pso: {variant} on-board µs per iteration excluding the fitness",
            BENCH,
            cell((variant,), 2, after="On-board cost, 30 particles in 2-D"),
            "python scripts/bench.py pso",
            partial(pso_onboard_us, variant),
            factor=3.0,
        )
        for variant in PSO_VARIANTS
    ]
    return claims


# --- full loop, route planner, noise, swarm stacks, kinematic scale -----------------------


@cache
def loop_rtfs(n: int, duration_s: float = 20.0) -> tuple[float, float]:
    from lfbullet.bench.loop import measure

    return measure(n, duration_s)


def loop_rtf(n: int, which: int) -> float:
    """The full loop's (0) or bare stepping's (1) real-time factor on CPU time, 20 s sim."""
    return loop_rtfs(n)[which]


def loop_overhead(n: int) -> float:
    """Overhead full/bare: bare stepping's RTF over the full loop's."""
    full, bare = loop_rtfs(n)
    return bare / full


def route_value(variant: str, particles: int, which: int) -> float:
    return route_measure(variant, particles)[which]


@cache
def route_measure(variant: str, particles: int) -> tuple[float, float, float, float]:
    from lfbullet.bench.route import measure

    return measure(variant, particles, 2000)


@cache
def noise_us(n: int, which: int = 0) -> float:
    """Per-robot streams' (0) or one stream per kind's (1) µs per tick for ``n`` robots."""
    from lfbullet.bench.noise import measure

    return measure(n)[which]


@cache
def swarm_stack_us(world: str) -> tuple[float, float]:
    """(the stack's, go_to_goal's) µs per robot-tick on ``world`` cut to 10 s, as the suite."""
    from lfbullet.bench.swarm import WORLDS, _shortened, agent_us_per_robot_tick, go_to_goal_twin
    from lfbullet.world import load_world

    spec = _shortened(load_world(WORLDS / f"{world}.yaml"), 10.0)
    return agent_us_per_robot_tick(spec), agent_us_per_robot_tick(go_to_goal_twin(spec))


def range_bearing_us(n: int) -> float:
    from lfbullet.bench.swarm import sensor_us_per_robot_tick

    return sensor_us_per_robot_tick(n, 1000)


def kinematic_rtf_cpu(n: int, duration_s: float) -> float:
    from lfbullet.bench.scale import lfbullet_rtf

    return lfbullet_rtf(n, duration_s, "kinematic")[1]


def fuzzy_batch_us() -> float:
    from lfbullet.bench.fuzzy import input_grid
    from lfbullet.control.fuzzy import FuzzyController

    controller = FuzzyController()
    e_d, e_theta = input_grid(controller)
    best = np.inf
    for _ in range(5):
        t0 = time.process_time()
        controller(e_d, e_theta)
        best = min(best, (time.process_time() - t0) / e_d.size * 1e6)
    return float(best)


LOOP = "## Full loop vs bare pybullet stepping, issue 14"


def _other_claims() -> list[Claim]:
    route = "## Route planner per control tick"
    claims: list[Claim] = [
        Claim(
            f"loop: full-loop RTF (CPU) at N = {n}",
            BENCH,
            cell((str(n),), 1, after=LOOP),
            "python scripts/bench.py loop",
            partial(loop_rtf, n, 0),
            factor=1.5,
        )
        for n in (5, 100)
    ]
    claims.append(
        Claim(
            "loop: overhead full/bare at N = 5",
            BENCH,
            cell(("5",), 3, after=LOOP),
            "python scripts/bench.py loop",
            partial(loop_overhead, 5),
            factor=1.25,
        )
    )
    claims += [
        Claim(
            f"route: {variant} with {particles} particles, peak kB per tick",
            BENCH,
            cell((variant, str(particles)), 4, after=route),
            "python scripts/bench.py route",
            partial(route_value, variant, particles, 2),
            tolerance=0.5,
        )
        for variant in ("opso", "gpso", "dpso")
        for particles in (10, 30, 50)
    ]
    claims += [
        Claim(
            f"route: {variant} with {particles} particles, {what}",
            BENCH,
            cell((variant, str(particles)), column, after=route),
            "python scripts/bench.py route",
            partial(route_value, variant, particles, which),
            factor=3.0,
        )
        for variant in ("opso", "gpso", "dpso")
        for particles in (10, 30, 50)
        for column, which, what in (
            (2, 0, "ms per tick with a scan"),
            (3, 1, "ms per tick without a scan"),
            (5, 3, "bare Swarm.step(5) ms"),
        )
    ]
    claims += [
        Claim(
            f"noise: {label} µs per tick, {n} robots",
            BENCH,
            cell((str(n),), 1 + which, after="## Sensor noise"),
            "python scripts/bench.py noise",
            partial(noise_us, n, which),
            factor=3.0,
        )
        for n in (5, 20, 100)
        for which, label in ((0, "per-robot streams"), (1, "one stream per kind"))
    ]
    claims += [
        Claim(
            f"swarm: {label} {what}",
            BENCH,
            cell((label, world), column),
            "python scripts/bench.py swarm",
            partial(lambda world, which: swarm_stack_us(world)[which], world, which),
            factor=3.0,
        )
        for label, world in (
            ("laplacian_follower + swarm_leader", "swarm_obstacles"),
            ("mataric_follower (PI) + swarm_leader", "swarm/mataric_n5"),
            ("flocking", "swarm_flocking"),
        )
        for column, which, what in ((2, 0, "µs per robot-tick"), (3, 1, "go_to_goal µs"))
    ]
    claims += [
        Claim(
            f"swarm: range-and-bearing sensor µs per robot-tick, {n} robots",
            BENCH,
            cell((str(n),), 1, after="| range-and-bearing sensor, robots |"),
            "python scripts/bench.py swarm",
            partial(range_bearing_us, n),
            factor=3.0,
        )
        for n in (5, 20, 100)
    ]
    claims += [
        Claim(
            f"scale: kinematic RTF on CPU time at N = {n}",
            BENCH,
            r"\| " + str(n) + r" \| [0-9]+ / [-—0-9.]+ / [-—0-9.]+ \| [^|]*\| " + NUMBER + r" / ",
            "python scripts/bench.py scale",
            partial(kinematic_rtf_cpu, n, d),
            factor=1.5,
        )
        for n, d in ((10, 20.0), (100, 20.0), (1000, 2.0))
    ]
    claims.append(
        Claim(
            "fuzzy: µs per evaluation in a batch of 2500",
            BENCH,
            cell(("batch of 2500 (µs per evaluation)",), 1),
            "python scripts/bench.py fuzzy",
            fuzzy_batch_us,
            factor=3.0,
        )
    )
    return claims


@cache
def profile_shares(n: int) -> dict[str, float]:
    from lfbullet.bench.profile import shares

    return shares(n, 20.0)


PROFILE_SPREAD = 5.0
"""Percentage points a cProfile share may move between runs (see BENCHMARKS.md)."""


def _profile_claims() -> list[Claim]:
    from lfbullet.bench.profile import COUNTS, REST, STAGES

    return [
        Claim(
            f"profile: {label}, N = {n}",
            BENCH,
            cell((label,), 1 + COUNTS.index(n), after="## Where the full loop's time goes"),
            "python scripts/bench.py profile",
            partial(lambda n, label: profile_shares(n)[label], n, label),
            tolerance=PROFILE_SPREAD,
        )
        for label in [s.label for s in STAGES] + [REST]
        for n in COUNTS
    ]


def bench_claims() -> tuple[Claim, ...]:
    return (*_pso_claims(), *_other_claims(), *_profile_claims())
