"""The swarm study's tables: the metric per variant of an experiment (mean, 95 % interval,
its terms, avoidance shares, contacts) and the acceptance of every bundled swarm world, from the
rows :func:`lfbullet.studies.swarm.run_one` writes (Cosson, Mermoud, Portela & Schlyter 2021)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Protocol

import numpy as np

from lfbullet.studies.statistics import interval95

PAPER_TABLE_I = {3: 0.3687, 5: 0.2508, 7: 0.1872}
FLOCK_GOAL_M = 0.3


class Run(Protocol):
    """What the tables read of a study run: the world it ran."""

    @property
    def world(self) -> str: ...


def run_label(name: str, row: dict[str, Any]) -> str:
    """The variant a row belongs to within experiment ``name``."""
    if name == "fig4a":
        return row["controller"]
    if name == "fig4b":
        return row["edges"]
    if name == "compare":
        return row["follower"] + (f" ({row['laplacian']})" if row["laplacian"] else "")
    if name.startswith("table1"):
        avoidance = f", {row['avoidance']} avoidance" if row.get("avoidance") else ""
        law = f", {row['controller']}" if name == "table1_code" else ""
        rules = ", world rules" if row.get("laws") == "world" and name == "table1" else ""
        return f"leader {float(row['leader_speed_mps']):.3f} m/s{avoidance}{law}{rules}"
    return row["world"].replace("swarm/", "")


def summarise(name: str, runs: Sequence[Run], rows: Mapping[Any, list[dict]]) -> list[dict]:
    """Mean and 95 % interval of the metric per variant of an experiment (teams pooled), with
    the means of its terms, the share of ticks in avoidance and the contacts."""
    groups: dict[tuple[str, str], list[dict]] = {}
    for task in runs:
        for row in rows[task]:
            groups.setdefault((task.world, run_label(name, row)), []).append(row)
    out = []
    for (world, label), group in groups.items():
        mean, half = interval95([r["metric"] for r in group], single_half=0.0)
        entry = {"experiment": name, "world": world, "variant": label, "runs": len(group),
                 "mean": round(mean, 4), "ci95": round(half, 4)}  # fmt: skip
        if name.startswith("table1"):
            n = int(world.rsplit("n", 1)[1])
            entry["paper"] = PAPER_TABLE_I[n]
        for column in ("term_distance", "term_velocity", "avoid_share", "leader_avoid_share"):
            values = [r[column] for r in group if r.get(column, "") != ""]
            entry[column.removeprefix("term_")] = round(float(np.mean(values)), 4) if values else ""
        entry["contacts"] = sum(r.get("robot_contacts", 0) + r.get("static_contacts", 0)
                                for r in group)  # fmt: skip
        out.append(entry)
    return out


def acceptance(runs: Sequence[Run], rows: Mapping[Any, list[dict]]) -> list[dict]:
    """Per bundled world: runs, contacts, leaders at goal, followers left behind, flock at goal."""
    per_world: dict[str, dict[str, Any]] = {}
    for task in runs:
        entry = per_world.setdefault(
            task.world, {"world": task.world, "runs": 0, "robot_contacts": 0,
                         "static_contacts": 0, "leader_missed_goal": 0, "left_behind": 0,
                         "flock_far": 0},
        )  # fmt: skip
        entry["runs"] += 1
        for row in rows[task]:
            entry["robot_contacts"] += row["robot_contacts"]
            entry["static_contacts"] += row.get("static_contacts", 0)
            if row["kind"] == "formation":
                entry["leader_missed_goal"] += 0 if row["leader_reached_goal"] else 1
                entry["left_behind"] += len(row["left_behind"].split())
            else:
                entry["left_behind"] += len(row["left_behind"].split())
                if (row.get("flock_goal_distance_m") or 0.0) > FLOCK_GOAL_M:
                    entry["flock_far"] += 1
    for entry in per_world.values():
        entry["passed"] = not (
            entry["robot_contacts"] or entry["static_contacts"] or entry["leader_missed_goal"]
            or entry["left_behind"] or entry["flock_far"]
        )  # fmt: skip
    return list(per_world.values())
