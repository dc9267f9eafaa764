"""The route-planner study's tables: Table I per cost mode in the paper's layout with its figures
beside ours, path ratios to the A* shortest, one row per world, planner and mode, and the
swarm-size sweep (Tutuko et al. 2019 reproduction)."""

from __future__ import annotations

from typing import Any

import numpy as np

from lfbullet.studies.planner_setup import (
    COSTS,
    GLOBAL_SENSED,
    PLANNERS,
    SWEEP_SIZES,
    SWEEP_WORLDS,
    WORLDS,
)

# Tutuko et al. 2019 Table I: (block, planner) -> (leader, follower) for resource kB, time s,
# iterations.
PAPER_TABLE_I = {
    ("moving", "opso"): {"kb": (28.6, 28.8), "time": (23.32, 23.32), "iters": (1032, 1032)},
    ("moving", "gpso"): {"kb": (21.7, 21.8), "time": (16.84, 16.84), "iters": (771, 771)},
    ("moving", "dpso"): {"kb": (16.8, 17.0), "time": (14.94, 14.94), "iters": (599, 599)},
    ("static_and_moving", "opso"): {
        "kb": (28.7, 28.6),
        "time": (81.42, 81.42),
        "iters": (1035, 1035),
    },
    ("static_and_moving", "gpso"): {"kb": (22.0, 21.2), "time": (74.0, 74.0), "iters": (760, 771)},
    ("static_and_moving", "dpso"): {"kb": (20.1, 21.1), "time": (20.6, 20.6), "iters": (718, 718)},
}


PAPER_COLUMN = {"gpso_inertia": "gpso"}  # both Gaussian variants are set beside the paper's GPSO


BLOCKS = {
    "moving": ("moving_1", "moving_2", "moving_3", "moving_4"),
    "static_and_moving": ("static_and_moving",),
}


def _mean(rows: list[dict[str, Any]], key: str, only_success: bool = False) -> float:
    values = [
        float(r[key]) for r in rows if r[key] != "" and (r["reached_goal"] or not only_success)
    ]
    return float(np.mean(values)) if values else float("nan")


def _cell(rows: list[dict[str, Any]]) -> dict[str, float]:
    return {
        "success": float(np.mean([bool(r["success"]) for r in rows])) if rows else float("nan"),
        "time": _mean(rows, "time_to_goal_s", True),
        "iters": _mean(rows, "planner_iterations", True),
        "length": _mean(rows, "path_length_m", True),
        "ratio": _mean(rows, "path_ratio", True),
        "smooth": _mean(rows, "smoothness_rad_per_m", True),
        "static_hits": float(
            sum(int(r["collisions_obstacle"]) + int(r["collisions_wall"]) for r in rows)
        ),
        "moving_hits": float(sum(int(r["collisions_moving_obstacle"]) for r in rows)),
        "robot_hits": float(sum(int(r["collisions_robot"]) for r in rows)),
        "kb": _mean(rows, "peak_memory_kb"),
        "cpu": _mean(rows, "cpu_ms_per_tick"),
        "state": _mean(rows, "state_kb"),
        "events": _mean(rows, "plan_events", True),
        "per_event": _mean(rows, "event_iterations", True),
        "converged": _mean(rows, "event_convergence", True),
        "per_tick": _mean(rows, "iterations_per_tick"),
    }


def _probe_median(
    probes: list[dict[str, Any]], worlds: tuple[str, ...], cost: str, p: str
) -> float:
    """Median iterations to converge of the frozen per-tick problems (NaN: none converged)."""
    its = [
        r["iterations"]
        for r in probes
        if r["world"] in worlds
        and r["cost"] == cost
        and r["planner"] == p
        and r["iterations"] is not None
    ]
    return float(np.median(its)) if its else float("nan")


def _data_cell(cell: dict[str, float], probe: float, cost: str) -> str:
    """Iterations per planning event / to convergence: a global event, or one tick's search."""
    if cost.startswith("global"):
        per_event, converged = cell["per_event"], cell["converged"]
    else:
        per_event, converged = cell["per_tick"], probe
    if per_event != per_event:
        return "–"
    return f"{per_event:.0f} / {cell_text(converged, 0)}"


def cell_text(x: float, digits: int = 2) -> str:
    """A table cell: x to ``digits`` decimals, a dash for NaN (no data)."""
    return "–" if x != x else f"{x:.{digits}f}"


def _select(rows: list[dict[str, Any]], **match: Any) -> list[dict[str, Any]]:
    """Rows whose columns equal ``match`` (``world`` may be a tuple of worlds)."""
    out = []
    for r in rows:
        ok = True
        for key, value in match.items():
            ok &= r[key] in value if isinstance(value, tuple) else r[key] == value
        if ok:
            out.append(r)
    return out


def table_i(
    rows: list[dict[str, Any]], cost: str, probes: list[dict[str, Any]] | None = None
) -> str:
    """Markdown in the layout of Tutuko et al. 2019 Table I for one cost mode, with theirs.

    Data is iterations per planning event / iterations to convergence (the paper's "Data
    (iteration)" beside it); the run's total iterations and planning events are rows of their
    own. Resource is the per-tick peak (tracemalloc), State the arrays the leader's planner keeps.
    """
    out = [f"## Table I layout, cost: {cost} — ours (paper)", ""]
    for block, worlds in BLOCKS.items():
        if not _select(rows, world=worlds, cost=cost):
            continue
        out += [
            f"### {block.replace('_', ' ')} obstacles ({', '.join(worlds)})",
            "",
            "| | "
            + " | ".join(f"{p.upper()} leader | {p.upper()} follower" for p in PLANNERS)
            + " |",
            "|---|" + "---:|" * (2 * len(PLANNERS)),
        ]
        cells = {
            (p, role): _cell(_select(rows, world=worlds, cost=cost, planner=p, role=role))
            for p in PLANNERS
            for role in ("leader", "follower")
        }
        probe = {p: _probe_median(probes or [], worlds, cost, p) for p in PLANNERS}
        for label, key, digits in (
            ("Resource (kB per tick)", "kb", 1),
            ("State (kB, leader planner)", "state", 0),
            ("Time (s)", "time", 2),
            ("Data (iterations per planning event / to convergence)", "iters", 0),
            ("Planning events per run", "events", 1),
            ("Iterations per run", "run_iters", 0),
            ("Success rate", "success", 2),
            ("Static hits", "static_hits", 0),
            ("Moving-obstacle hits", "moving_hits", 0),
        ):
            line = f"| {label} |"
            for p in PLANNERS:
                paper = PAPER_TABLE_I[(block, PAPER_COLUMN.get(p, p))].get(key)
                for i, role in enumerate(("leader", "follower")):
                    c = cells[(p, role)]
                    if key == "iters":
                        ours = _data_cell(c, probe[p], cost) if role == "leader" else "–"
                    elif key == "run_iters":
                        ours = cell_text(c["iters"], 0) if role == "leader" else "–"
                    elif key in ("state", "events"):
                        ours = cell_text(c[key], digits) if role == "leader" else "–"
                    else:
                        ours = cell_text(c[key], digits)
                    line += f" {ours} ({paper[i]}) |" if paper else f" {ours} |"
            out.append(line)
        out.append("")
    return "\n".join(out)


MODES = (*COSTS, GLOBAL_SENSED)


def _modes(rows: list[dict[str, Any]]) -> tuple[str, ...]:
    present = {r["cost"] for r in rows}
    return tuple(m for m in MODES if m in present)


def ratio_table(rows: list[dict[str, Any]], worlds: tuple[str, ...]) -> str:
    """Leader successes / runs and the range of path / A* shortest, per world, mode, variant."""
    out = [
        "## Leader success and path / A* shortest",
        "",
        "Each cell: runs at the goal / runs, then the range (mean) of the leader's path over A*'s "
        "shortest path among them.",
        "",
        "| world | cost | " + " | ".join(PLANNERS) + " |",
        "|---|---|" + "---:|" * len(PLANNERS),
    ]
    for w in worlds:
        for cost in _modes(rows):
            cells = []
            for p in PLANNERS:
                picked = _select(rows, world=w, cost=cost, planner=p, role="leader")
                if not picked:
                    cells.append("–")
                    continue
                ok = [float(r["path_ratio"]) for r in picked if r["success"] and r["path_ratio"]]
                cell = f"{len(ok)}/{len(picked)}"
                if ok:
                    cell += f", {min(ok):.3f}–{max(ok):.3f} ({np.mean(ok):.3f})"
                cells.append(cell)
            if any(c != "–" for c in cells):
                out.append(f"| {w} | {cost} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def per_world(rows: list[dict[str, Any]], worlds: tuple[str, ...] = WORLDS) -> str:
    head = (
        "| world | cost | planner | role | success | time (s) | iterations | events | per event "
        "| path (m) | path/shortest | smoothness (rad/m) | static hits | moving hits | robot hits "
        "| peak kB/tick | state kB | ms/tick |"
    )
    out = ["## Per world", "", head, "|---|---|---|---|" + "---:|" * 14]
    for w in worlds:
        for cost in _modes(rows):
            for p in PLANNERS:
                for role in ("leader", "follower"):
                    c = _cell(_select(rows, world=w, cost=cost, planner=p, role=role))
                    if c["success"] != c["success"]:
                        continue
                    values = [w, cost, p, role, cell_text(c["success"]), cell_text(c["time"])]
                    values += [
                        cell_text(c["iters"], 0),
                        cell_text(c["events"], 1),
                        cell_text(c["per_event"], 0),
                        cell_text(c["length"]),
                        cell_text(c["ratio"], 3),
                    ]
                    values += [cell_text(c["smooth"])]
                    values += [f"{c[k]:.0f}" for k in ("static_hits", "moving_hits", "robot_hits")]
                    values += [cell_text(c["kb"], 1), cell_text(c["state"], 0)]
                    values += [cell_text(c["cpu"])]
                    out.append("| " + " | ".join(values) + " |")
    return "\n".join(out) + "\n"


def sweep_table(rows: list[dict[str, Any]]) -> str:
    out = [
        "## Swarm size sweep (§IV-C), leader, cost: geodesic",
        "",
        "| world | planner | particles | success | time (s) | iterations | path/shortest |",
        "|---|---|---:|---:|---:|---:|---:|",
    ]
    for w in SWEEP_WORLDS:
        for p in PLANNERS:
            for n in SWEEP_SIZES:
                c = _cell(_select(rows, world=w, planner=p, particles=n, role="leader"))
                values = [
                    w,
                    p,
                    str(n),
                    cell_text(c["success"]),
                    cell_text(c["time"]),
                    cell_text(c["iters"], 0),
                ]
                out.append("| " + " | ".join([*values, cell_text(c["ratio"], 3)]) + " |")
    return "\n".join(out) + "\n"
