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
    order = ["geodesic", "paper", "global", "global_sensed"]
    costs = sorted({r["cost"] for r in rows} & {r["cost"] for r in probes}, key=order.index)
    costs_paired = sorted({r["cost"] for r in rows}, key=order.index)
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
    for cost in costs_paired:
        for other in (p for p in PLANNERS if p != "dpso"):
            length, n = _paired(rows, cost, other, "path_length_m")
            smooth, _ = _paired(rows, cost, other, "smoothness_rad_per_m")
            if n:
                out.append(f"| {cost} | {other} | {n} | {length:+.1%} | {smooth:+.1%} |")
    return "\n".join(out) + "\n"


def _leader_mean(rows: list[dict[str, Any]], key: str, **match: Any) -> float:
    values = [
        float(r[key])
        for r in rows
        if r["role"] == "leader"
        and r["reached_goal"]
        and r[key] != ""
        and all((r[k] in v) if isinstance(v, tuple) else r[k] == v for k, v in match.items())
    ]
    return float(np.mean(values)) if values else float("nan")


def _rate(rows: list[dict[str, Any]], **match: Any) -> float:
    picked = [
        bool(r["success"])
        for r in rows
        if r["role"] == "leader"
        and all((r[k] in v) if isinstance(v, tuple) else r[k] == v for k, v in match.items())
    ]
    return float(np.mean(picked)) if picked else float("nan")


def _hits(rows: list[dict[str, Any]], kinds: tuple[str, ...], **match: Any) -> int:
    return sum(
        int(r[f"collisions_{k}"])
        for r in rows
        for k in kinds
        if all((r[q] in v) if isinstance(v, tuple) else r[q] == v for q, v in match.items())
    )


def _fmt(x: float, spec: str = ".2f") -> str:
    return "–" if x != x else format(x, spec)


def claims_by_mode(
    rows: list[dict[str, Any]],
    probes: list[dict[str, Any]],
    costs: tuple[str, ...],
    table_worlds: tuple[str, ...],
    static: tuple[str, ...],
) -> str:
    """Markdown: which of the paper's claims each cost mode reproduces, with the measured values.

    Verdicts are mechanical (yes / no / "–" when the runs needed were not made); the reasons
    where a claim fails are in docs/route_planning.md.
    """
    trap = ("u_trap",)
    gauss = ("gpso", "gpso_inertia")
    header = "| claim (paper) | " + " | ".join(costs) + " |"
    out = ["## Which of the paper's claims each cost mode reproduces", "", header]
    out.append("|---|" + "---|" * len(costs))

    def row(label: str, cells: list[str]) -> None:
        out.append(f"| {label} | " + " | ".join(cells) + " |")

    cells = []
    for c in costs:
        o = _rate(rows, world=trap, cost=c, planner="opso")
        cells.append("–" if o != o else f"OPSO {o:.2f} at goal: {'yes' if o == 0 else 'no'}")
    row("OPSO stops in the U-trap (Figs 3a/d, 5j)", cells)
    cells = []
    for c in costs:
        rates = [_rate(rows, world=trap, cost=c, planner=p) for p in gauss]
        g = max((r for r in rates if r == r), default=float("nan"))
        d = _rate(rows, world=trap, cost=c, planner="dpso")
        ok = g > 0 and d > 0
        verdict = "–" if g != g else ("yes" if ok else "no")
        cells.append("–" if d != d else f"GPSO {_fmt(g)}, DPSO {_fmt(d)}: {verdict}")
    row("GPSO and DPSO leave the U-trap (Fig. 5k/l)", cells)
    cells = []
    for c in costs:
        t_o = _leader_mean(rows, "time_to_goal_s", world=table_worlds, cost=c, planner="opso")
        best = None
        for p in gauss:
            t_g = _leader_mean(rows, "time_to_goal_s", world=table_worlds, cost=c, planner=p)
            hits = _hits(rows, ("obstacle", "wall"), world=table_worlds, cost=c, planner=p)
            if t_g == t_g and (best is None or t_g < best[1]):
                best = (p, t_g, hits)
        if best is None or t_o != t_o:
            cells.append("–")
            continue
        ok = best[1] < t_o and best[2] > 0
        cells.append(
            f"{best[0]} {best[1]:.1f} s vs OPSO {t_o:.1f} s, {best[2]} static hits: "
            + ("yes" if ok else "no")
        )
    row("GPSO faster than OPSO but hits walls (Fig. 3b/e)", cells)
    cells = []
    for c in costs:
        times = {
            p: _leader_mean(rows, "time_to_goal_s", world=table_worlds, cost=c, planner=p)
            for p in PLANNERS
        }
        known = {p: t for p, t in times.items() if t == t}
        if "dpso" not in known:
            cells.append("–")
            continue
        fastest = min(known, key=known.__getitem__)
        cells.append(
            f"DPSO {known['dpso']:.1f} s, fastest {fastest} {known[fastest]:.1f} s: "
            + ("yes" if fastest == "dpso" else "no")
        )
    row("DPSO fastest (Table I)", cells)
    cells = []
    for c in costs:
        n = _hits(rows, ("obstacle", "wall", "moving_obstacle"), cost=c, planner="dpso")
        runs = sum(1 for r in rows if r["cost"] == c and r["planner"] == "dpso")
        cells.append("–" if not runs else f"{n} hits: {'yes' if n == 0 else 'no'}")
    row("DPSO collision-free, leader and follower", cells)
    cells = []
    for c in costs:
        length, n = _paired(rows, c, "opso", "path_length_m")
        smooth, _ = _paired(rows, c, "opso", "smoothness_rad_per_m")
        if not n:
            cells.append("–")
            continue
        ok = length <= CLAIM_PATH / 2 and smooth <= CLAIM_SMOOTH / 2
        cells.append(f"{length:+.1%} / {smooth:+.1%} ({n} pairs): {'yes' if ok else 'no'}")
    row("DPSO path −4 % / smoothness −13 % vs OPSO (half the size counts)", cells)
    cells = []
    for c in costs:
        parts = []
        for kind, bound in CLAIM_ITERATIONS.items():
            worlds = tuple(
                w for w in {r["world"] for r in rows} if (w in static) == (kind == "static")
            )
            if c.startswith("global"):
                v = _leader_mean(rows, "event_convergence", world=worlds, cost=c, planner="dpso")
            else:
                its = [
                    r["iterations"]
                    for r in probes
                    if r["cost"] == c and r["planner"] == "dpso" and r["world"] in worlds
                ]
                ok_its = [i for i in its if i is not None]
                v = float(np.median(ok_its)) if ok_its else float("nan")
            if v == v:
                parts.append(f"{kind} {v:.0f} {'≤' if v <= bound else '>'} {bound}")
        within = all("≤" in q for q in parts)
        cells.append(("; ".join(parts) + f": {'yes' if within else 'no'}") if parts else "–")
    row("DPSO converges in < 150 (static) / < 200 (moving) iterations", cells)
    return "\n".join(out) + "\n"
