"""Tutuko et al. 2019's claims beyond Table I, measured: iterations to converge, DPSO vs OPSO path.

Tutuko et al. (2019) write that DPSO converges "with convergence of less than 150 iterations for
static obstacles and 200 iterations for moving obstacles", with "4 % shorter traveled lengths,
13 % more smoothness" than the original PSO.

Iterations to converge. A planning problem is the leader planner's cost at one tick, frozen (pose,
obstacle memory or scan, goal). A fresh swarm of each variant (the planner's swarm size and
schedule length T) runs ``CAP`` iterations on it from a random start in the planner's box; it
has converged at the first iteration whose best value is within ``TOL`` of the best value any
variant found on that problem. Problems are taken every ``EVERY_S`` seconds of a DPSO run on every
world, in both cost modes. On a moving-obstacle world the obstacles stand still while a probe
runs (the robot re-plans every tick, so a probe is one tick's problem).

Path and smoothness. Paired by world and seed over the runs in which both leaders reached the
goal: mean of L_DPSO / L_other − 1 (path length) and of S_DPSO / S_other − 1 (smoothness as heading
change per metre, rad/m; lower is smoother), so the paper's claims read −4 % and −13 %.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from lfbullet.planning.route import RoutePlanner
from lfbullet.pso.swarm import Swarm
from lfbullet.pso.variants import VARIANTS
from lfbullet.simulation.loop import Simulation
from lfbullet.studies.planner_setup import PLANNERS, REPO, configured
from lfbullet.system.parallel import Backend, evaluate
from lfbullet.world import load_world

CAP = 1000  # the paper's "1000 maximum iterations"
TOL = 1e-4  # m of cost: converged when within 0.1 mm of the best found
EVERY_S = 3.0
CLAIM_ITERATIONS = {"static": 150, "moving": 200}
CLAIM_PATH, CLAIM_SMOOTH = -0.04, -0.13


def best_history(
    planner: RoutePlanner, variant: str, rng: np.random.Generator, cap: int = CAP
) -> np.ndarray:
    """Best value after each of ``cap`` iterations of a fresh swarm on the planner's cost now."""
    lo, hi = planner.box
    p = planner.params
    swarm = Swarm(
        VARIANTS[variant](), lo.copy(), hi.copy(), p.particles, rng, budget=p.schedule_iterations
    )
    history = np.empty(cap + 1)
    for i in range(cap + 1):
        swarm.tell(planner.cost(swarm.ask()))
        history[i] = swarm.gbest_f
    return history


def probe_one(task: tuple[str, str, int]) -> list[dict[str, Any]]:
    """Iterations to converge of every variant on the problems of one DPSO run."""
    name, cost, seed = task
    world = configured(load_world(REPO / "worlds" / f"{name}.yaml", seed), "dpso", cost)
    leader = next(i for i, r in enumerate(world.robots) if r.role == "leader")
    every = max(1, round(EVERY_S * world.sim.control_hz))
    rng = np.random.default_rng(seed)
    rows: list[dict[str, Any]] = []
    sim = Simulation(world)  # closed below; the probe reads its agents while it runs

    def probe(t: float, _wall: float) -> None:
        if sim.tick % every:
            return
        planner = sim.agents[leader].planner
        histories = {v: best_history(planner, v, rng) for v in PLANNERS}
        reference = min(float(h[-1]) for h in histories.values())
        for variant, h in histories.items():
            hit = np.flatnonzero(h <= reference + TOL)
            rows.append(
                {
                    "world": name,
                    "cost": cost,
                    "seed": seed,
                    "t": round(t, 2),
                    "planner": variant,
                    "iterations": int(hit[0]) if hit.size else None,
                }
            )

    try:
        sim.run(progress=probe)
    finally:
        sim.close()
    return rows


def probe_all(
    worlds: tuple[str, ...],
    costs: tuple[str, ...],
    seeds: int,
    workers: int,
    backend: Backend = "process",
) -> list[dict[str, Any]]:
    """probe_one over every world, cost mode and seed."""
    tasks = [(w, c, s) for w in worlds for c in costs for s in range(seeds)]
    probed = evaluate(probe_one, tasks, backend, workers, progress="study_planners probes")
    return [row for rows in probed for row in rows]


def _paired(rows: list[dict[str, Any]], cost: str, other: str, key: str) -> tuple[float, int]:
    """Mean of DPSO / other − 1 of ``key`` over (world, seed) pairs both leaders finished."""
    done = {
        (r["world"], r["seed"], r["planner"]): float(r[key])
        for r in rows
        if r["cost"] == cost and r["role"] == "leader" and r["reached_goal"]
    }
    ratios = [
        v / done[(w, s, other)] - 1.0
        for (w, s, p), v in done.items()
        if p == "dpso" and (w, s, other) in done and done[(w, s, other)] > 0
    ]
    return (float(np.mean(ratios)) if ratios else float("nan")), len(ratios)


def claims_table(
    rows: list[dict[str, Any]], probes: list[dict[str, Any]], static: tuple[str, ...]
) -> str:
    """Markdown: iterations to converge per variant and mode; DPSO's path and smoothness."""
    costs = sorted({r["cost"] for r in rows}, key=["geodesic", "paper"].index)
    out = [
        "## The paper's other claims",
        "",
        f"Iterations to converge (fresh swarm on a frozen planning problem, within {TOL} of the "
        f"best any variant found in {CAP}; median over converged probes, share within the "
        "paper's bound, share never converged):",
        "",
        "| cost | obstacles | planner | probes | median | within bound | never |",
        "|---|---|---|---:|---:|---:|---:|",
    ]
    for cost in costs:
        for kind, bound in CLAIM_ITERATIONS.items():
            for p in PLANNERS:
                its = [
                    r["iterations"]
                    for r in probes
                    if r["cost"] == cost
                    and r["planner"] == p
                    and (r["world"] in static) == (kind == "static")
                ]
                if not its:
                    continue
                ok = [i for i in its if i is not None]
                median = f"{np.median(ok):.0f}" if ok else "–"
                within = sum(i <= bound for i in ok) / len(its)
                never = (len(its) - len(ok)) / len(its)
                out.append(
                    f"| {cost} | {kind} (≤ {bound}) | {p} | {len(its)} | {median} "
                    f"| {within:.2f} | {never:.2f} |"
                )
    out += [
        "",
        f"DPSO leader against another leader, paired by world and seed (paper vs OPSO: path "
        f"{CLAIM_PATH:+.0%}, smoothness {CLAIM_SMOOTH:+.0%}; negative = DPSO shorter / smoother):",
        "",
        "| cost | against | pairs | path length | smoothness (rad/m) |",
        "|---|---|---:|---:|---:|",
    ]
    for cost in costs:
        for other in (p for p in PLANNERS if p != "dpso"):
            length, n = _paired(rows, cost, other, "path_length_m")
            smooth, _ = _paired(rows, cost, other, "smoothness_rad_per_m")
            if n:
                out.append(f"| {cost} | {other} | {n} | {length:+.1%} | {smooth:+.1%} |")
    return "\n".join(out) + "\n"
