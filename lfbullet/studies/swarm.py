"""The e-puck swarm study (Cosson, Mermoud, Portela & Schlyter 2021, section VI-2) and the
acceptance checks of every bundled swarm world.

Experiments, each over ``seeds`` seeds (mean and 95 % Student-t interval):

- Fig. 4a: Mataric follower, P / PI / NPI (and the course code's PI / NPI on the integrated
  bearing error), five robots, the group's test_obstacles scene (45 s);
- Fig. 4b: Laplacian follower with the course code's law (÷(|N_i| + 1), u = K_u Δr) on the
  code's E = 4 / 8 / 10 edge sets, same scene;
- Table I: Mataric PI with N = 3 / 5 / 7 in the scene at the course's leader speed (0.103 m/s,
  the worlds'), at ours (0.06 m/s) and with the group's avoidance, and in the corridor worlds;
  the paper's 0.3687 / 0.2508 / 0.1872 beside; ``table1_code``: the same in the scene with the
  group's code as a whole (its avoidance and its PI on the integrated bearing error);
- Mataric against Laplacian on the crossing, the corridor and the scene (each world's own stop
  rule);
- crossings: two wedges meeting at courses −150° … 180° apart in generated scenes
  (:mod:`lfbullet.studies.swarm_crossings`), the rule of the road against the old detour, in
  the acceptance table's columns;
- unseen: generated post fields, wall gaps, rock fields with N = 4 / 5 / 6 and crossings at
  new courses, written without any robustness key (:mod:`lfbullet.studies.swarm_scenes`), in
  the acceptance table's columns;
- acceptance: every bundled swarm world and seed — no robot–robot contact, each leader at its
  goal, no follower left behind (flocks: no contact, flock centroid within 0.3 m of the goal).

Every run goes through :func:`lfbullet.system.parallel.evaluate` (``backend``, ``workers``, a
progress line). Writes ``runs.csv`` (one row per run and team), ``fig4a.csv`` / ``fig4b.csv`` /
``table1.csv`` / ``compare.csv`` / ``crossings.csv`` / ``acceptance.csv`` (summaries),
``fig4a.png`` / ``fig4b.png`` (metric over time, mean over seeds), ``table1.png`` and
``summary.md`` (the tables).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from lfbullet.metrics.swarm import team_series
from lfbullet.results.document import build_results, write_csv
from lfbullet.simulation.loop import Simulation
from lfbullet.simulation.recorder import Trajectory
from lfbullet.studies.summary import StudySummary
from lfbullet.studies.swarm_crossings import COURSES_DEG, DEFAULTS, RULES, crossing_name
from lfbullet.studies.swarm_scenes import UNSEEN, UNSEEN_COURSES_DEG
from lfbullet.studies.swarm_setup import (  # noqa: F401  (re-exported: the study's API)
    AVOIDANCE_VARIANTS,
    COURSE_AVOID_ENTER,
    COURSE_EDGES,
    COURSE_LEADER_SPEED_MPS,
    OUR_LEADER_SPEED_MPS,
    SCENE,
    UNTIL_GOAL_S,
    WORLDS,
    SwarmRun,
    configured,
)
from lfbullet.studies.swarm_summary import (
    PAPER_TABLE_I,
    acceptance,
    run_label,
    summarise,
)
from lfbullet.system.parallel import evaluate
from lfbullet.world.spec import WorldSpec
from lfbullet.world.team_spec import TeamSpec
from lfbullet.world.teams import team_members

FLOCK_BEHIND_SPACINGS = 3.0  # a flocker farther than this many spacings from the centroid is behind


def run_one(task: SwarmRun) -> list[dict[str, Any]]:
    """One run: a row per team with its metric, outcome and its metric over time (1 Hz)."""
    world = configured(task)
    with Simulation(world) as sim:
        result = sim.run()
    doc = build_results(result, {})
    rows = []
    assert world.formation is not None
    for team in world.formation.teams:
        kind = "flocking" if team.leader is None else "formation"
        entry = doc["team"][kind][team.name]
        series = team_series(world, result.trajectory, team)
        every = max(1, world.sim.control_hz)
        row = {
            "world": task.world,
            "follower": world.agents["follower"].stack if "follower" in world.agents else "",
            "controller": _controller(world) + ("-code" if task.integrand == "bearing" else ""),
            "leader_speed_mps": _leader_speed(world),
            "edges": task.edges or "",
            "laplacian": task.laplacian or "",
            "avoidance": task.avoidance or "",
            "laws": task.laws or "world",
            "seed": task.seed,
            "team": team.name,
            "kind": kind,
            "metric": entry["mean"],
            **{f"term_{k}": v for k, v in entry["terms_mean"].items()},
            "robot_contacts": entry["robot_contacts"],
            "static_contacts": _static_contacts(world, result.trajectory, team),
            **_avoid_shares(world, result.trajectory, team),
            "sim_time_s": round(result.sim_time_s, 3),
            "leader_reached_goal": entry.get("leader_reached_goal", ""),
            "left_behind": " ".join(entry.get("left_behind", [])),
            "max_place_error_m": max(entry.get("final_place_error_m", {"": 0.0}).values()),
            "curve_t": series.t[::every].round(3).tolist(),
            "curve": series.value[::every].round(5).tolist(),
        }
        if kind == "flocking":
            goal = team.goal or (world.goal.position if world.goal else None)
            index = {r.name: i for i, r in enumerate(world.robots)}
            names = team_members(team)
            final = result.trajectory.pose[-1, [index[m] for m in names], :2]
            centroid = final.mean(axis=0)
            row["flock_goal_distance_m"] = (
                round(float(np.hypot(*(centroid - goal))), 4) if goal else ""
            )
            # a flocker pinned on a post or cut off by a wall ends far from its mates
            apart = np.hypot(*(final - centroid).T)
            far = FLOCK_BEHIND_SPACINGS * team.flock_spacing_m
            row["left_behind"] = " ".join(m for m, d in zip(names, apart, strict=True) if d > far)
        rows.append(row)
    return rows


def _static_contacts(world: WorldSpec, traj: Trajectory, team: TeamSpec) -> int:
    """Contact episodes of the team's robots with anything but a robot (rocks, walls, movers)."""
    index = {r.name: i for i, r in enumerate(world.robots)}
    members = {index[m] for m in team_members(team)}
    return sum(1 for c in traj.contacts if c.kind != "robot" and c.robot in members)


def _avoid_shares(world: WorldSpec, traj: Trajectory, team: TeamSpec) -> dict[str, float]:
    """The share of ticks the team's robots (and its leader) spent in Braitenberg avoidance."""
    index = {r.name: i for i, r in enumerate(world.robots)}
    members = [index[m] for m in team_members(team)]
    avoiding = np.array([[row[i] == "avoid" for i in members] for row in traj.modes], dtype=bool)
    if avoiding.size == 0:
        return {"avoid_share": 0.0, "leader_avoid_share": 0.0}
    leader = float(avoiding[:, 0].mean()) if team.leader is not None else 0.0
    return {"avoid_share": round(float(avoiding.mean()), 4), "leader_avoid_share": round(leader, 4)}


def _leader_speed(world: WorldSpec) -> float | str:
    leader = world.agents.get("leader")
    return getattr(leader.params, "max_speed_mps", "") if leader is not None else ""


def _controller(world: WorldSpec) -> str:
    follower = world.agents.get("follower")
    gains = getattr(follower.params, "gains", None) if follower is not None else None
    return getattr(gains, "controller", "")


def experiments(
    seeds: int,
    duration_s: float | None = None,
    acceptance_seeds: int | None = None,
    own_duration_s: float | None = None,
    worlds: tuple[str, ...] = (),
) -> dict[str, list[SwarmRun]]:
    """Every experiment's runs; a run shared by two experiments is listed in both (and run once).

    The figure and table runs of the corridor last until the leader is at its goal, so they are
    the acceptance runs of their worlds too; ``duration_s`` runs them for exactly that long
    instead. ``acceptance_seeds`` (default ``seeds``) is the
    number of seeds of the worlds no figure uses. ``own_duration_s`` runs the rest, which keep
    their world's stop rule (the comparison and the acceptance runs), exactly that long instead
    (a smoke run: no leader gets to its goal in a few seconds). ``worlds`` (default: all)
    limits the acceptance and the comparison to those bundled worlds.
    """
    s = range(seeds)
    d = duration_s
    bundled = sorted(
        [p.stem for p in WORLDS.glob("swarm_*.yaml")]
        + [f"swarm/{p.stem}" for p in (WORLDS / "swarm").glob("*.yaml")]
    )
    unknown = set(worlds) - set(bundled)
    if unknown:
        raise ValueError(f"worlds: not a bundled swarm world: {', '.join(sorted(unknown))}")
    scene = [w for w in bundled if w.startswith(SCENE)]
    five = f"{SCENE}5"
    lap = "laplacian_follower"
    P = "paper"
    fig4a = [(c, None) for c in ("P", "PI", "NPI")] + [("PI", "bearing"), ("NPI", "bearing")]
    return {
        "fig4a": [SwarmRun(five, k, controller=None if c == "PI" else c, integrand=i,
                           duration_s=d, laws=P) for c, i in fig4a for k in s],
        "fig4b": [SwarmRun(five, k, follower=lap, edges=e, laplacian="course", duration_s=d,
                           laws=P) for e in ("e4", "e8", "e10") for k in s],
        # the paper's laws with our avoidance and with the group's; the worlds as they are
        # (our formation feedback and hold rule on)
        "table1": [SwarmRun(f"{SCENE}{n}", k, duration_s=d, avoidance=a, laws=law)
                   for a, law in ((None, P), ("course", P), (None, None))
                   for n in (3, 5, 7) for k in s],
        "table1_speed": [SwarmRun(f"{SCENE}{n}", k, duration_s=d, laws=P,
                                  leader_speed_mps=OUR_LEADER_SPEED_MPS)
                         for n in (3, 5, 7) for k in s],
        "table1_corridor": [SwarmRun(f"swarm/mataric_n{n}", k, duration_s=d)
                            for n in (3, 5, 7) for k in s],
        # the group's code as a whole: its avoidance, its PI on the integrated bearing error
        "table1_code": [SwarmRun(f"{SCENE}{n}", k, duration_s=d, integrand="bearing",
                                 avoidance="course", laws=P) for n in (3, 5, 7) for k in s],
        "compare": [SwarmRun(w, k, follower=f, laplacian=law, duration_s=own_duration_s,
                             laws=P if w == five else None)
                    for w, f, law in (("swarm_crossing", None, None),
                                      ("swarm_crossing", lap, None),
                                      ("swarm_obstacles", None, None),
                                      ("swarm_obstacles", "mataric_follower", None),
                                      (five, None, None), (five, lap, None),
                                      (five, lap, "course"))
                    if not worlds or w in worlds
                    for k in s],
        # generated crossings at any angle, the rule of the road against the old detour
        "crossings": [SwarmRun(crossing_name(c, rule), k, duration_s=own_duration_s)
                      for c in COURSES_DEG for rule in RULES for k in s],
        # scenes no bundled world has, written without rule keys (the stacks' defaults)
        "unseen": [SwarmRun(w, k, duration_s=own_duration_s)
                   for w in (*UNSEEN, *(crossing_name(c, DEFAULTS) for c in UNSEEN_COURSES_DEG))
                   for k in s],
        "acceptance": [SwarmRun(w, k, duration_s=own_duration_s,
                                until_goal_s=UNTIL_GOAL_S if w in scene and not own_duration_s
                                else None)
                       for w in bundled if not worlds or w in worlds
                       for k in range(acceptance_seeds or seeds)],
    }  # fmt: skip


def _table(rows: list[dict], columns: list[str]) -> str:
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(str(r.get(c, "")) for c in columns) + " |" for r in rows]
    return "\n".join(lines)


def _curves_png(path: Path, name: str, runs: list[SwarmRun], rows: dict) -> Path:
    """Metric over time, mean over seeds, one curve per variant."""
    from lfbullet.render.plots import Series, save_plot

    by_label: dict[str, list[list[float]]] = {}
    times: dict[str, list[float]] = {}
    for task in runs:
        for row in rows[task]:
            by_label.setdefault(run_label(name, row), []).append(row["curve"])
            times[run_label(name, row)] = row["curve_t"]
    series = []
    for label, curves in by_label.items():
        length = min(len(c) for c in curves)
        mean = np.mean([c[:length] for c in curves], axis=0)
        series.append(Series(label, np.array(times[label][:length]), mean))
    return save_plot(path, series, title=f"{name}: formation metric, mean over seeds",
                     xlabel="t [s]", ylabel="formation metric", ylim=(0.0, 1.0))  # fmt: skip


def _table1_png(path: Path, summary: list[dict]) -> Path:
    from lfbullet.render.plots import Series, save_plot

    groups: dict[str, list[dict]] = {}
    for r in summary:
        family = r["world"].replace("swarm/", "").rsplit("_n", 1)[0]
        groups.setdefault(f"{family}, {r['variant']}", []).append(r)
    series = []
    for i, (label, rows) in enumerate(groups.items()):
        rows = sorted(rows, key=lambda r: int(r["world"].rsplit("n", 1)[1]))
        # Each family a little apart in N, so their ±95 % error bars do not overlap.
        n = np.array([int(r["world"].rsplit("n", 1)[1]) for r in rows], dtype=float)
        n += 0.1 * (i - (len(groups) - 1) / 2)
        mean = np.array([r["mean"] for r in rows], dtype=float)
        half = np.array([r["ci95"] for r in rows], dtype=float)
        series.append(
            Series(label, n, mean, kind="line+markers", low=mean - half, high=mean + half)
        )
    highs = [h for s in series if s.high is not None for h in s.high if np.isfinite(h)]
    top = max([0.7, *[h + 0.02 for h in highs]])  # no error bar cut off at the top
    paper = sorted(PAPER_TABLE_I.items())
    series.append(Series("paper", np.array([k for k, _ in paper], dtype=float),
                         np.array([v for _, v in paper]), color=(60, 60, 60),
                         kind="dashed"))  # fmt: skip
    return save_plot(
        path, series, title="Table I: Mataric PI, formation metric against N",
        xlabel="N robots", ylabel="formation metric (mean over seeds)", ylim=(0.0, top),
        xticks=[(float(k), str(k)) for k, _ in paper], note="bars: 95 % interval of the mean",
    )  # fmt: skip


SUMMARY_COLUMNS = ["experiment", "world", "variant", "runs", "mean", "ci95", "paper", "distance",
                   "velocity", "avoid_share", "leader_avoid_share", "contacts"]  # fmt: skip
ACCEPT_COLUMNS = ["world", "runs", "robot_contacts", "static_contacts", "leader_missed_goal",
                  "left_behind", "flock_far", "passed"]  # fmt: skip
RUN_COLUMNS = ["world", "follower", "controller", "leader_speed_mps", "edges", "laplacian",
               "avoidance", "laws", "seed", "team", "kind", "metric",
               "term_distance", "term_velocity", "term_orientation", "robot_contacts",
               "static_contacts", "avoid_share", "leader_avoid_share",
               "sim_time_s", "leader_reached_goal", "left_behind", "max_place_error_m",
               "flock_goal_distance_m"]  # fmt: skip


def run(
    out: Path,
    seeds: int = 10,
    backend: str = "process",
    workers: int | None = 2,
    only: tuple[str, ...] = (),
    duration_s: float | None = None,
    acceptance_seeds: int | None = None,
    own_duration_s: float | None = None,
    worlds: tuple[str, ...] = (),
) -> StudySummary:
    """Run the study (``only``: a subset of the experiments), write its files under ``out`` and
    return its tables (summary.md's text).

    The acceptance table counts every run of the plan that is a world's own (no stack or
    controller changed, run to its stop rule or for ``own_duration_s``): the figure runs of a
    world are acceptance runs too.
    """
    every = experiments(seeds, duration_s, acceptance_seeds, own_duration_s, worlds)
    plan = {k: v for k, v in every.items() if not only or k in only}
    unique = list(dict.fromkeys(task for runs in plan.values() for task in runs))
    results = evaluate(run_one, unique, backend=backend, workers=workers, progress="swarm study")
    rows = dict(zip(unique, results, strict=True))
    out.mkdir(parents=True, exist_ok=True)
    flat = [row for task in unique for row in rows[task]]
    write_csv(out / "runs.csv", RUN_COLUMNS, ([r.get(c, "") for c in RUN_COLUMNS] for r in flat))
    files = [out / "runs.csv"]
    text = [f"# e-puck swarm study: {seeds} seeds per variant (mean ± 95 % interval)", ""]
    for name, runs in plan.items():
        if name in ("crossings", "unseen"):
            table = acceptance(runs, rows)
            columns = ACCEPT_COLUMNS
        elif name == "acceptance":
            listed = set(runs)  # the scene's run to the leader's goal; others: any own run
            own = [t for t in unique
                   if t in listed or (t == SwarmRun(t.world, t.seed, duration_s=own_duration_s)
                                      and not t.world.startswith(SCENE))]  # fmt: skip
            table = acceptance(own, rows)
            columns = ACCEPT_COLUMNS
        else:
            table = summarise(name, runs, rows)
            columns = SUMMARY_COLUMNS
        write_csv(out / f"{name}.csv", columns, ([r.get(c, "") for c in columns] for r in table))
        files.append(out / f"{name}.csv")
        text += [f"## {name}", "", _table(table, columns), ""]
        if name in ("fig4a", "fig4b"):
            files.append(_curves_png(out / f"{name}.png", name, runs, rows))
        if name == "table1":
            files.append(_table1_png(out / "table1.png", table))
    (out / "summary.md").write_text("\n".join(text))
    return StudySummary("\n".join(text), (*files, out / "summary.md"))
