"""The hybrid formation's fault sweep (issue 26): leader motor failure at every 5 s from 5 s to
40 s and blackouts of every robot's radio from 0.25 s to 5 s, each run by the product's hybrid
stack and by the paper's components alone, in worlds/hybrid_formation.yaml (docs/hybrid.md).

The unseen check (``--unseen``): fault times drawn at random (a fixed generator seed), blackout
lengths that are not in the sweep, a follower failing while the team has no leader, leader
removal, a ring dropout with a failure, in the bundled scene and in :data:`UNSEEN_SCENE` (a
scene of our own: the obstacles mirrored and moved, the first box nearer)."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any

import numpy as np

from lfbullet.studies.hybrid import (
    COLUMNS,
    REPO,
    Task,
    load_rows,
    mean_cell,
    run_task,
    save_rows,
)
from lfbullet.studies.summary import StudySummary
from lfbullet.system.parallel import evaluate
from lfbullet.world import load_world, parse_world
from lfbullet.world.spec import FaultSpec, WorldSpec

SWEEP_FAILURE_S = (5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0)  # leader r1's motors stop


SWEEP_BLACKOUT_S = (0.25, 0.5, 1.0, 2.0, 3.0, 5.0)  # every robot deaf and mute from 10 s


SWEEP_BLACKOUT_START_S = 10.0


SWEEP_VARIANTS = ("hybrid", "paper_only")


UNSEEN_SEED = 2612  # the generator of the unseen check's fault times


UNSEEN_BLACKOUT_S = (0.4, 0.75, 1.5, 2.5, 4.0, 7.0)  # none of them in SWEEP_BLACKOUT_S


UNSEEN_SCENE = """
name: hybrid_formation_unseen
description: the hybrid formation's scene mirrored and moved (issue 26's unseen check)
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 100, stop: any_at_goal}
arena: {size: [3.0, 1.8], walls: true}
goal: {position: [1.15, 0.1], tolerance: 0.1}
obstacles:
  - {shape: box, center: [-0.45, -0.15], size: [0.2, 0.6], yaw: 0.0}
  - {shape: cylinder, center: [0.15, 0.4], radius: 0.12}
  - {shape: box, center: [0.6, -0.3], size: [0.2, 0.5], yaw: -0.3}
  - {shape: box, center: [0.85, 0.5], size: [0.4, 0.08], yaw: 0.0}
  - shape: cylinder
    radius: 0.05
    motion: {waypoints: [[0.35, -0.8], [0.35, 0.8]], speed_mps: 0.05, mode: pingpong}
robots:
  - {name: r1, role: member, pose: [-1.05, 0.0, 0.0]}
  - {name: r2, role: member, pose: [-1.25, -0.15, 0.0]}
  - {name: r3, role: member, pose: [-1.25, 0.15, 0.0]}
  - {name: r4, role: member, pose: [-1.45, 0.0, 0.0]}
formation:
  offsets: {r1: [0.0, 0.0], r2: [-0.2, -0.15], r3: [-0.2, 0.15], r4: [-0.4, 0.0]}
agents:
  member: {stack: hybrid_formation}
sensors:
  member: {ring: {rays: 16, range_m: 0.3}}
"""


@dataclasses.dataclass(frozen=True)
class SweepTask:
    world: WorldSpec
    variant: str
    seed: int
    scenario: str


def sweep_scenarios() -> list[tuple[str, tuple[FaultSpec, ...]]]:
    """(name, faults) of the sweep: the leader r1's motors stopping at each of
    :data:`SWEEP_FAILURE_S`, and every robot's radio out from :data:`SWEEP_BLACKOUT_START_S`
    for each of :data:`SWEEP_BLACKOUT_S`."""
    failures: list[tuple[str, tuple[FaultSpec, ...]]] = [
        (f"leader motors stop at {t:g} s", (FaultSpec("motor_failure", t, robot="r1"),))
        for t in SWEEP_FAILURE_S
    ]
    start = SWEEP_BLACKOUT_START_S
    blackouts: list[tuple[str, tuple[FaultSpec, ...]]] = [
        (f"blackout of all, {d:g} s", (FaultSpec("radio_blackout", start, start + d),))
        for d in SWEEP_BLACKOUT_S
    ]
    # Interleaved, so that a sweep cut short still has both kinds.
    out = [x for pair in zip(failures, blackouts, strict=False) for x in pair]
    return out + failures[len(blackouts) :]


def unseen_scenarios(seed: int = UNSEEN_SEED) -> list[tuple[str, tuple[FaultSpec, ...]]]:
    """(name, faults) of the unseen check, times drawn from ``numpy.random.default_rng(seed)``:
    no fault (the scene's own control), the leader's motors stopping at three random times, the
    leader removed, every robot's radio out for three lengths of :data:`UNSEEN_BLACKOUT_S`, the
    leader's radio alone out, a follower's motors stopping 0.5–3 s after the leader's (while the
    team follows the virtual leader), a follower's motors alone, the leader's motors stopping
    inside a blackout of everyone, and the leader's motors stopping during a ring dropout of a
    follower."""
    rng = np.random.default_rng(seed)

    def at(low: float, high: float) -> float:
        return round(float(rng.uniform(low, high)), 1)

    def span(low: float, high: float) -> float:  # a blackout length the sweep has not
        d = at(low, high)
        return round(d + 0.1, 1) if d in SWEEP_BLACKOUT_S else d

    out: list[tuple[str, tuple[FaultSpec, ...]]] = [("no fault", ())]
    for _ in range(3):
        t = at(3.0, 38.0)
        out.append((f"leader motors stop at {t:g} s", (FaultSpec("motor_failure", t, robot="r1"),)))
    t = at(3.0, 38.0)
    out.append((f"leader removed at {t:g} s", (FaultSpec("robot_removed", t, robot="r1"),)))
    for length in rng.choice(UNSEEN_BLACKOUT_S, size=3, replace=False):
        t, d = at(3.0, 30.0), float(length)
        fault = FaultSpec("radio_blackout", t, round(t + d, 2))
        out.append((f"blackout of all from {t:g} s, {d:g} s", (fault,)))
    t, d = at(5.0, 30.0), span(1.0, 6.0)
    fault = FaultSpec("radio_blackout", t, round(t + d, 2), robot="r1")
    out.append((f"blackout of the leader from {t:g} s, {d:g} s", (fault,)))
    t, lag = at(5.0, 30.0), at(0.5, 3.0)
    both = (
        FaultSpec("motor_failure", t, robot="r1"),
        FaultSpec("motor_failure", round(t + lag, 2), robot="r3"),
    )
    out.append((f"leader motors stop at {t:g} s, r3's {lag:g} s later", both))
    t = at(5.0, 35.0)
    out.append((f"r4's motors stop at {t:g} s", (FaultSpec("motor_failure", t, robot="r4"),)))
    t, d = at(5.0, 30.0), span(1.0, 4.0)
    inside = (
        FaultSpec("radio_blackout", round(t - 0.5, 2), round(t - 0.5 + d, 2)),
        FaultSpec("motor_failure", t, robot="r1"),
    )
    out.append((f"leader motors stop at {t:g} s inside a {d:g} s blackout", inside))
    t = at(5.0, 30.0)
    dropout = (
        FaultSpec("sensor_dropout", round(t - 1, 2), round(t + 3, 2), robot="r2", sensor="ring"),
        FaultSpec("motor_failure", t, robot="r1"),
    )
    out.append((f"leader motors stop at {t:g} s, r2's ring out 4 s", dropout))
    return out


def _scenario_key(name: str) -> tuple[str, float]:
    kind, _, number = name.rpartition(" ")[0].rpartition(" ")
    try:
        return kind, float(number)
    except ValueError:
        return name, 0.0


def run_sweep_task(task: SweepTask) -> dict[str, Any]:
    row = run_task(Task(task.world, task.variant, task.seed))
    row["scenario"] = task.scenario
    return row


def sweep_table(rows: list[dict[str, Any]], within_s: float = 10.0) -> str:
    """One line per sweep scenario and variant, and the pooled line per variant."""
    head = (
        "| scenario | variant | runs | success % | time s | path / straight line | "
        "contacts robot / obstacle+wall+moving | formation back within 10 s | "
        "one leader within 1 s of the radio back | mode changes per robot (max) |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n"
    )
    lines = []
    names = sorted(dict.fromkeys(r["scenario"] for r in rows), key=_scenario_key)
    kinds = [k for k in dict.fromkeys(_scenario_key(n)[0] for n in names)]
    pooled = [k for k in kinds if sum(_scenario_key(n)[0] == k for n in names) > 1]

    def member(scenario: str, row: dict[str, Any]) -> bool:
        if scenario == "all":
            return True
        if scenario.startswith("all: "):
            return _scenario_key(row["scenario"])[0] == scenario[5:]
        return bool(row["scenario"] == scenario)

    for scenario in names + [f"all: {k}" for k in pooled] + ["all"]:
        for variant in SWEEP_VARIANTS:
            cell = [r for r in rows if r["variant"] == variant and member(scenario, r)]
            if not cell:
                continue
            ok = [r for r in cell if r["success"]]
            robot = np.mean([r["collisions_robot"] for r in cell])
            other = np.mean(
                [
                    r["collisions_obstacle"]
                    + r["collisions_wall"]
                    + r["collisions_moving_obstacle"]
                    for r in cell
                ]
            )
            back = [r.get("recovery_s", math.nan) for r in cell]
            back = [b for b in back if isinstance(b, float) and not math.isnan(b)]
            settle = [r.get("leader_settle_s", math.nan) for r in cell]
            settle = [x for x in settle if isinstance(x, float) and not math.isnan(x)]
            changes = [int(r["max_mode_changes"]) for r in cell]
            label = scenario.rstrip(",").removesuffix(" at")
            label = f"**{label}**" if scenario.startswith("all") else scenario
            lines.append(
                f"| {label} | {variant} | {len(cell)} | {100.0 * len(ok) / len(cell):.0f} | "
                f"{mean_cell([r['time_s'] for r in ok])} | "
                f"{mean_cell([r['path_ratio'] for r in ok], 2)} | {robot:.2f} / {other:.2f} | "
                + (f"{sum(b <= within_s for b in back)}/{len(back)}" if back else "–")
                + " | "
                + (f"{sum(x <= 1.0 for x in settle)}/{len(settle)}" if settle else "–")
                + f" | {np.mean(changes):.1f} ({max(changes)}) |"
            )
    return head + "\n".join(lines) + "\n"


def run_sweep(
    out: Path,
    seeds: int = 10,
    backend: str = "process",
    workers: int | None = 2,
    variants: tuple[str, ...] = SWEEP_VARIANTS,
    engine: str | None = None,
    ablation_seeds: int | None = None,
    scenarios: tuple[str, ...] | None = None,
    unseen: bool = False,
) -> StudySummary:
    """The fault sweep in ``worlds/hybrid_formation.yaml`` (``sweep_runs.csv``,
    ``sweep_table.md`` under ``out``, rewritten after each scenario). ``engine`` overrides the
    world's; ``ablation_seeds``: fewer seeds for the paper_only rows. ``unseen``: instead, the
    unseen check (:func:`unseen_scenarios` in the bundled scene and in :data:`UNSEEN_SCENE`;
    ``unseen_runs.csv``, ``unseen_table.md``)."""
    bundled = load_world(REPO / "worlds" / "hybrid_formation.yaml")
    scenes = [("", bundled)]
    if unseen:
        scenes.append(("unseen scene: ", parse_world(UNSEEN_SCENE, "UNSEEN_SCENE")))
    if engine is not None:
        scenes = [
            (label, dataclasses.replace(w, sim=dataclasses.replace(w.sim, engine=engine)))
            for label, w in scenes
        ]
    rows: list[dict[str, Any]] = []
    columns = ("scenario", *COLUMNS[:-1])
    stem = "unseen" if unseen else "sweep"
    saved = (out / f"{stem}_runs.csv", out / f"{stem}_table.md")
    plan = [
        (label + name, dataclasses.replace(base, faults=faults))
        for label, base in scenes
        for name, faults in (unseen_scenarios() if unseen else sweep_scenarios())
        if scenarios is None or any(s in name for s in scenarios)
    ]
    counts = {v: seeds if v != "paper_only" else (ablation_seeds or seeds) for v in variants}
    # Seed by seed over every scenario, so that a sweep cut short has every scenario with the
    # same number of seeds (give or take one).
    for seed in range(max(counts.values(), default=0)):
        for name, spec in plan:
            tasks = [SweepTask(spec, v, seed, name) for v in variants if seed < counts[v]]
            rows += evaluate(
                run_sweep_task,
                tasks,
                backend=backend,  # type: ignore[arg-type]
                workers=workers,
                progress=f"study_hybrid {stem} seed {seed} {name}",
                describe=lambda t: f"{t.scenario} {t.variant} seed {t.seed}",
            )
            save_rows(rows, columns, sweep_table, *saved)
    return StudySummary(sweep_table(rows), saved)


def remake_sweep_table(out: Path, seeds: int | None = None, unseen: bool = False) -> StudySummary:
    """Rewrite ``sweep_table.md`` (``unseen_table.md``) under ``out`` from the runs a (maybe cut
    short) sweep left, keeping seeds below ``seeds`` only (complete rounds)."""
    stem = "unseen" if unseen else "sweep"
    rows = load_rows(out / f"{stem}_runs.csv")
    rows = [r for r in rows if seeds is None or r["seed"] < seeds]
    text = sweep_table(rows)
    (out / f"{stem}_table.md").write_text(text, encoding="utf-8")
    return StudySummary(text, (out / f"{stem}_table.md",))
