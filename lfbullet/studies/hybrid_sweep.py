"""The hybrid formation's fault sweep (issue 26): leader motor failure at every 5 s from 5 s to
40 s and blackouts of every robot's radio from 0.25 s to 5 s, each run by the product's hybrid
stack and by the paper's components alone, in worlds/hybrid_formation.yaml (docs/hybrid.md)."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any

import numpy as np

from lfbullet.studies.hybrid import COLUMNS, REPO, Task, mean_cell, run_task, save_rows
from lfbullet.studies.summary import StudySummary
from lfbullet.system.parallel import evaluate
from lfbullet.world import load_world
from lfbullet.world.spec import FaultSpec, WorldSpec

SWEEP_FAILURE_S = (5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0)  # leader r1's motors stop


SWEEP_BLACKOUT_S = (0.25, 0.5, 1.0, 2.0, 3.0, 5.0)  # every robot deaf and mute from 10 s


SWEEP_BLACKOUT_START_S = 10.0


SWEEP_VARIANTS = ("hybrid", "paper_only")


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
    scenarios = sorted(dict.fromkeys(r["scenario"] for r in rows), key=_scenario_key) + ["all"]
    for scenario in scenarios:
        for variant in SWEEP_VARIANTS:
            cell = [
                r for r in rows if r["variant"] == variant and scenario in ("all", r["scenario"])
            ]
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
            label = "**all**" if scenario == "all" else scenario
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
) -> StudySummary:
    """The fault sweep in ``worlds/hybrid_formation.yaml`` (``sweep_runs.csv``,
    ``sweep_table.md`` under ``out``, rewritten after each scenario). ``engine`` overrides the
    world's; ``ablation_seeds``: fewer seeds for the paper_only rows."""
    base = load_world(REPO / "worlds" / "hybrid_formation.yaml")
    if engine is not None:
        base = dataclasses.replace(base, sim=dataclasses.replace(base.sim, engine=engine))
    rows: list[dict[str, Any]] = []
    columns = ("scenario", *COLUMNS[:-1])
    saved = (out / "sweep_runs.csv", out / "sweep_table.md")
    for name, faults in sweep_scenarios():
        if scenarios is not None and not any(s in name for s in scenarios):
            continue
        spec = dataclasses.replace(base, faults=faults)
        tasks = [
            SweepTask(spec, v, s, name)
            for v in variants
            for s in range(seeds if v != "paper_only" else (ablation_seeds or seeds))
        ]
        rows += evaluate(
            run_sweep_task,
            tasks,
            backend=backend,  # type: ignore[arg-type]
            workers=workers,
            progress=f"study_hybrid sweep {name}",
            describe=lambda t: f"{t.scenario} {t.variant} seed {t.seed}",
        )
        save_rows(rows, columns, sweep_table, *saved)
    return StudySummary(sweep_table(rows), saved)
