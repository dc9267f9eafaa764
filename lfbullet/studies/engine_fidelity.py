"""Kinematic against dynamic engine on the bundled worlds, beside the dynamic engine's own spread.

A run through clutter is chaotic: an on-board decision (the gap the route planner's swarm
settles on, a ray grazing a cylinder that hits on one run and misses on the other) flips on a
sub-millimetre difference, and from there two runs go separate ways. Two engines can then agree
run by run only where the dynamic engine agrees with itself. So every world and seed runs three
times: on the dynamic engine, on the kinematic engine, and on the dynamic engine again with the
leader's start ``NUDGE_M`` (0.1 mm) further along x — the *nudged* run, how far a run moves for
a difference no engine could avoid.

Per world, over seeds and robots (the leader's success decides a run):

- success and collision episodes on each engine;
- path difference d = path / path_dynamic - 1 per robot and run, for the kinematic and for the
  nudged run: the mean of d (a bias; 95 % Student-t interval) and the mean of |d| (the spread);
  beside them the dynamic engine's seed-to-seed spread (:func:`seed_spread`);
- agreement: the kinematic engine's leader successes and collisions differ from the dynamic's no
  more than the nudged run's do, and its mean |d| exceeds the nudged run's by at most
  ``PATH_AGREEMENT_PCT`` (3 %). Where a nudge changes nothing this is the run-by-run rule:
  the same success and collisions, paths within 3 %.

Used for BENCHMARKS.md ("Kinematic vs dynamic fidelity") and the table of docs/kinematic.md.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import numpy as np

from lfbullet.metrics.mission import robot_metrics
from lfbullet.results.document import write_csv
from lfbullet.simulation.loop import Simulation
from lfbullet.studies.planner_setup import WORLDS  # the route-planner reproduction's worlds
from lfbullet.studies.statistics import interval95
from lfbullet.studies.summary import StudySummary
from lfbullet.system.parallel import evaluate
from lfbullet.world import load_world
from lfbullet.world.spec import WorldSpec

RUNS = ("dynamic", "kinematic", "nudged")  # nudged: the dynamic engine, leader started NUDGE_M on
NUDGE_M = 1e-4
PATH_AGREEMENT_PCT = 3.0  # the fidelity target of docs/kinematic.md
Task = tuple[str, str, int, float | None]  # world file, run kind, seed, duration cap (s)


def configured(path: str, kind: str, seed: int, duration_s: float | None = None) -> WorldSpec:
    """World ``path`` with ``seed`` on the engine ``kind`` names (nudged: dynamic, the leader
    ``NUDGE_M`` along x); ``duration_s`` cuts the run at that time (a smoke run)."""
    world = load_world(path, seed_override=seed)
    sim = dataclasses.replace(world.sim, engine="kinematic" if kind == "kinematic" else "dynamic")
    if duration_s is not None:
        sim = dataclasses.replace(sim, duration_s=min(duration_s, sim.duration_s))
    robots = world.robots
    if kind == "nudged":
        leader = next(i for i, r in enumerate(robots) if r.role == "leader")
        pose = dataclasses.replace(robots[leader].pose, x=robots[leader].pose.x + NUDGE_M)
        robots = tuple(dataclasses.replace(r, pose=pose) if i == leader else r
                       for i, r in enumerate(robots))  # fmt: skip
    return dataclasses.replace(world, sim=sim, robots=robots)


def run_one(task: Task) -> list[dict[str, Any]]:
    """Per-robot outcome of one run: leader or not, goal reached, collisions, path length."""
    path, kind, seed, duration_s = task
    world = configured(path, kind, seed, duration_s)
    with Simulation(world) as sim:
        result = sim.run()
    rows = []
    for i, robot in enumerate(world.robots):
        m = robot_metrics(world, result.trajectory, i)
        rows.append(
            {
                "leader": robot.role == "leader",
                "reached_goal": bool(m.get("reached_goal", False)),
                "collisions": sum(m["collisions"].values()),
                "path_length_m": m["path_length_m"],
            }
        )
    return rows


def compare(
    worlds_dir: Path,
    backend: str,
    workers: int | None,
    seeds: int = 1,
    worlds: tuple[str, ...] = WORLDS,
    duration_s: float | None = None,
) -> list[dict[str, Any]]:
    """One row per (world, seed, robot): the three runs' outcomes and path differences."""
    tasks: list[Task] = [
        (str(worlds_dir / f"{w}.yaml"), kind, seed, duration_s)
        for w in worlds
        for seed in range(seeds)
        for kind in RUNS
    ]
    results = evaluate(run_one, tasks, backend, workers, progress="engines")
    by_task = dict(zip(tasks, results, strict=True))
    table = []
    for w in worlds:
        for seed in range(seeds):
            dyn, kin, nud = (by_task[(str(worlds_dir / f"{w}.yaml"), k, seed, duration_s)]
                             for k in RUNS)  # fmt: skip
            for robot, (d, k, n) in enumerate(zip(dyn, kin, nud, strict=True)):
                row: dict[str, Any] = {"world": w, "seed": seed, "robot": robot,
                                       "leader": d["leader"]}  # fmt: skip
                for kind, r in zip(RUNS, (d, k, n), strict=True):
                    row[f"success_{kind}"] = r["reached_goal"]
                    row[f"collisions_{kind}"] = r["collisions"]
                    row[f"path_{kind}_m"] = r["path_length_m"]
                for kind in RUNS[1:]:
                    row[f"path_diff_{kind}_pct"] = _pct(row[f"path_{kind}_m"], d["path_length_m"])
                table.append(row)
    return table


def _pct(path_m: float, reference_m: float) -> float:
    return 100.0 * (path_m / reference_m - 1.0) if reference_m > 0 else 0.0


def per_world(table: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The rows of ``compare`` summarised per world (see the module docstring)."""
    out = []
    for w in dict.fromkeys(r["world"] for r in table):
        rows = [r for r in table if r["world"] == w]
        leaders = [r for r in rows if r["leader"]]
        robots = len(rows) // max(1, len(leaders))
        entry: dict[str, Any] = {"world": w, "runs": len(leaders), "robots": robots}
        for kind in RUNS:
            entry[f"success_{kind}"] = sum(r[f"success_{kind}"] for r in leaders)
            entry[f"collisions_{kind}"] = sum(r[f"collisions_{kind}"] for r in rows)
        entry["seed_sd_pct"] = seed_spread(rows)
        for kind in RUNS[1:]:
            diffs = np.array([r[f"path_diff_{kind}_pct"] for r in rows])
            mean, half = interval95(diffs)
            entry[f"bias_{kind}_pct"], entry[f"bias_{kind}_ci95"] = mean, half
            entry[f"spread_{kind}_pct"] = float(np.abs(diffs).mean())
        entry["agree"] = agrees(entry)
        out.append(entry)
    return out


def seed_spread(rows: list[dict[str, Any]]) -> float:
    """The dynamic engine's seed-to-seed spread: per robot, the standard deviation of its
    dynamic path over seeds relative to its mean (%), averaged over robots (NaN for one seed)."""
    paths: dict[int, list[float]] = {}
    for r in rows:
        paths.setdefault(r["robot"], []).append(r["path_dynamic_m"])
    if min(len(p) for p in paths.values()) < 2:
        return float("nan")
    return float(np.mean([100.0 * np.std(p, ddof=1) / np.mean(p) for p in paths.values()]))


def agrees(entry: dict[str, Any], path_pct: float = PATH_AGREEMENT_PCT) -> bool:
    """The kinematic engine differs from the dynamic one no more than a nudge does (see above)."""
    return (
        all(
            abs(entry[f"{q}_kinematic"] - entry[f"{q}_dynamic"])
            <= abs(entry[f"{q}_nudged"] - entry[f"{q}_dynamic"])
            for q in ("success", "collisions")
        )
        and entry["spread_kinematic_pct"] - entry["spread_nudged_pct"] <= path_pct
    )


def markdown(summary: list[dict[str, Any]]) -> str:
    """The per-world comparison as the markdown table of BENCHMARKS.md."""
    rows = [
        "| world | runs × robots | leader at goal dyn / kin / nudged | collisions dyn / kin / "
        "nudged | path kin vs dyn: mean ± 95 % | mean abs | path nudged vs dyn: mean ± 95 % "
        "| mean abs | dyn seed-to-seed sd | agree |",
        "|---|---:|---|---|---:|---:|---:|---:|---:|---|",
    ]
    for e in summary:
        counts = [" / ".join(str(e[f"{q}_{k}"]) for k in RUNS) for q in ("success", "collisions")]
        paths = [
            f"{_signed(e[f'bias_{k}_pct'], e[f'bias_{k}_ci95'])} | {e[f'spread_{k}_pct']:.1f} %"
            for k in RUNS[1:]
        ]
        rows.append(
            f"| {e['world']} | {e['runs']} × {e['robots']} | {counts[0]} | {counts[1]} | "
            f"{paths[0]} | {paths[1]} | {_plain(e['seed_sd_pct'])} | "
            f"{'yes' if e['agree'] else 'no'} |"
        )
    return "\n".join(rows)


def _plain(pct: float) -> str:
    return "—" if np.isnan(pct) else f"{pct:.1f} %"


def _signed(mean: float, half: float) -> str:
    return f"{mean:+.1f} %" if np.isnan(half) else f"{mean:+.1f} ± {half:.1f} %"


def run(
    worlds_dir: Path,
    out: Path,
    backend: str,
    workers: int | None,
    seeds: int = 1,
    worlds: tuple[str, ...] = WORLDS,
    duration_s: float | None = None,
) -> StudySummary:
    """Compare the engines on ``worlds`` (files in ``worlds_dir``) over seeds 0 … ``seeds`` - 1;
    write every robot's row to ``out`` (CSV) and the per-world table beside it (``.md``)."""
    table = compare(worlds_dir, backend, workers, seeds, worlds, duration_s)
    summary = per_world(table)
    out.parent.mkdir(parents=True, exist_ok=True)
    write_csv(out, list(table[0]), ([r[k] for k in table[0]] for r in table))
    text = markdown(summary)
    verdict = (
        f"{seeds} seed(s); kinematic within the dynamic engine's own spread (a "
        f"{NUDGE_M * 1e3:g} mm nudge) + {PATH_AGREEMENT_PCT:g} % on every world: "
        f"{all(e['agree'] for e in summary)}"
    )
    md = out.with_suffix(".md")
    md.write_text(f"{text}\n\n{verdict}\n", encoding="utf-8")
    return StudySummary(f"{text}\n\n{verdict}", (out, md))
