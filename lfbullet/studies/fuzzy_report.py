"""Command lines of Tutuko et al. 2019 §IV-D: the Fuzzy-DPSO tuning sweep (tuned files, convergence
CSV /
PNG like Fig. 8, tuned input MFs like Table II) and the comparison (Table III, Fig. 9, Fig. 10)."""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np

from lfbullet.control.fuzzy import memberships
from lfbullet.parallel import add_parallel_arguments
from lfbullet.render.plots import Series, save_plot
from lfbullet.results import write_csv
from lfbullet.studies.fuzzy import BUNDLED_TUNED, POPULATIONS, TARGETS, SweepEntry, sweep
from lfbullet.studies.fuzzy_table import (
    AXES,
    FIG10_WORLDS,
    PAPER_TABLE_III,
    acceptance,
    fig10,
    fig10_summary,
    plot_responses,
    summarise,
    table_iii,
)

# Table II of Tutuko et al. 2019: the first particles' 7 input-MF numbers and their fitness (as
# printed).
PAPER_TABLE_II = (
    ("S1", "-1.5, -1, -1, 1.1, 1.3, 1.2, 1.5", 2.0),
    ("S13", "-1.3, -0.2, -0.6, 0.1, 1.7, 1.1, 1.7", 1.61),
    ("S45", "0.4, 1, 0.4, 0.7, 1.58, 0.3, 1.58", 1.4),
    ("S50", "-1.3, -0.3, -1.2, 1.2, 1.4, 1.7, 1.4", 1.61),
)


def _cost_curve(entry: SweepEntry) -> tuple[np.ndarray, np.ndarray]:
    """(x, best cost): the hand-tuned start's cost at x = 0 (when the swarm started from one),
    then the swarm's best after each round at x = 1, 2, ..."""
    history = np.asarray(entry.result.history, float)
    start = entry.result.start_cost
    costs = history if start is None else np.concatenate([[start], history])
    return np.arange(len(costs)), costs


def write_convergence(entries: list[SweepEntry], out: Path) -> list[Path]:
    """convergence.csv and one convergence_<target>_<kind>.png per tuned (target, kind)."""
    out.mkdir(parents=True, exist_ok=True)
    write_csv(
        out / "convergence.csv",
        ["target", "controller", "population", "iteration", "best_cost"],
        (
            [e.target, e.kind, e.population, i, f"{c:.5f}"]
            for e in entries
            for i, c in enumerate(e.result.history)
        ),
    )
    paths = []
    for target, kind in dict.fromkeys((e.target, e.kind) for e in entries):
        mine = [e for e in entries if e.target == target and e.kind == kind]
        series = [
            Series(f"{e.population} particles", *_cost_curve(e), kind="line+markers") for e in mine
        ]
        path = out / f"convergence_{target}_{kind}.png"
        save_plot(
            path,
            series,
            title=f"DPSO tuning of the {kind} {target} controller (Fig. 8)",
            xlabel="round (0: the hand-tuned start, then the swarm's best after each round)",
            ylabel="best step cost [s]",
        )
        paths.append(path)
    return paths


def write_memberships(entries: list[SweepEntry], out: Path) -> list[Path]:
    """The tuned e_d and e_θ membership functions of each population (Fig. 8 a–e)."""
    paths = []
    for e in entries:
        if e.kind != "fuzzy":
            continue
        points = e.result.best_vector.reshape(4, 7)
        for var, name in ((0, "e_d"), (1, "e_theta")):
            lo, hi = points[var].min(), points[var].max()
            x = np.linspace(lo - 0.1 * (hi - lo + 1e-9), hi + 0.1 * (hi - lo + 1e-9), 400)
            mu = memberships(points[var], x)
            series = [Series(t, x, mu[:, k]) for k, t in enumerate("NZP")]
            path = out / f"mf_{e.target}_p{e.population}_{name}.png"
            save_plot(
                path,
                series,
                title=f"{e.target}: tuned {name} MFs, {e.population} particles",
                xlabel=name,
                ylabel="membership",
                size=(640, 360),
                ylim=(0.0, 1.05),
            )
            paths.append(path)
    return paths


def table_ii(entries: list[SweepEntry]) -> str:
    """Per population: the tuned e_d input MFs (7 numbers) and the best cost, beside the paper's."""
    lines = ["Table II (ours: tuned e_d input MFs N(a,b) Z(c,d,e) P(f,g) and best step cost [s])"]
    for e in entries:
        if e.kind == "fuzzy":
            mf = ", ".join(f"{v:.3f}" for v in e.result.best_vector[:7])
            lines.append(
                f"  {e.target:8s} {e.population:2d} particles: {mf}   cost {e.result.best_cost:.3f}"
            )
    lines.append("Paper's Table II (input MFs, fitness; universes not stated):")
    lines += [f"  {name:3s} {mf}   {fit}" for name, mf, fit in PAPER_TABLE_II]
    return "\n".join(lines)


def tune_main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Fuzzy-DPSO tuning sweep (Tutuko et al. 2019 Fig. 8)")
    ap.add_argument("--targets", nargs="+", default=list(TARGETS), choices=list(TARGETS))
    ap.add_argument(
        "--kinds", nargs="+", default=["fuzzy", "proportional"], choices=["fuzzy", "proportional"]
    )
    ap.add_argument("--populations", nargs="+", type=int, default=list(POPULATIONS))
    ap.add_argument("--proportional-population", type=int, default=20)
    ap.add_argument(
        "--iterations", type=int, default=None, help="DPSO moves (default: per target, ITERATIONS)"
    )
    ap.add_argument("--seed", type=int, default=0)
    add_parallel_arguments(ap)
    ap.add_argument(
        "--out", type=Path, default=Path("runs/study_fuzzy"), help="everything is written here"
    )
    ap.add_argument(
        "--quick",
        action="store_true",
        help="smoke run: leader, proportional, 2 particles, 1 iteration (checks the pipeline)",
    )
    ap.add_argument(
        "--update-bundled",
        action="store_true",
        help="also copy the tuned files into worlds/tuned/ (the ones the bundled worlds load)",
    )
    args = ap.parse_args(argv)
    if args.quick:
        args.targets, args.kinds, args.iterations = ["leader"], ["proportional"], 1
        args.populations, args.proportional_population = [2], 2
    start = time.perf_counter()
    tuned_dir = args.out / "tuned"
    entries = sweep(
        tuple(args.targets),
        tuple(args.kinds),
        tuple(args.populations),
        args.iterations,
        args.seed,
        tuned_dir,
        args.proportional_population,
        args.backend,
        args.workers,
    )
    if args.update_bundled:
        for path in sorted(tuned_dir.glob("*.yaml")):
            (BUNDLED_TUNED / path.name).write_text(path.read_text(encoding="utf-8"), "utf-8")
        print(f"copied {len(list(tuned_dir.glob('*.yaml')))} tuned files into {BUNDLED_TUNED}")
    paths = write_convergence(entries, args.out) + write_memberships(entries, args.out)
    text = table_ii(entries)
    (args.out / "table_ii.txt").write_text(text + "\n", encoding="utf-8")
    print(text)
    total = sum(e.result.simulations for e in entries)
    print(
        f"{total} simulations in {time.perf_counter() - start:.0f} s wall; wrote {len(paths)} PNGs"
        f" and convergence.csv under {args.out}"
    )
    return 0


def _cell(value: float, undefined: int, digits: int) -> str:
    text = "osc" if math.isnan(value) else f"{value:.{digits}f}"
    return text + (f"({undefined}!)" if undefined and not math.isnan(value) else "")


def format_table_iii(
    target: str, summary: dict[str, dict], n_seeds: int, duration_s: float | None = None
) -> str:
    """Our Table III (means over seeds; "osc": never settled; (k!): k seeds undefined)."""
    head = (
        f"{'controller':22s} {'rise x/y/θ [s]':24s} {'overshoot x/y/θ [%]':24s} settling x/y/θ [s]"
    )
    record = "" if duration_s is None else f", {duration_s:g} s records"
    title = f"Table III, {target} step world, mean over {n_seeds} seeds (5 % settling band{record})"
    lines = [title, head]
    for name, s in summary.items():
        cols = []
        for key, digits in (("rise_time_s", 2), ("overshoot_pct", 1), ("settling_time_s", 2)):
            cells = [_cell(s[f"{a}.{key}"], s[f"{a}.{key}.undefined"], digits) for a in AXES]
            cols.append(" / ".join(cells))
        lines.append(
            f"{name:22s} {cols[0]:24s} {cols[1]:24s} {cols[2]}   collisions {s['collisions']}"
        )
    lines.append("Paper's Table III (Tutuko et al. 2019; plant and units not stated):")
    for name, (rise, over, settle) in PAPER_TABLE_III.items():
        st = " / ".join("osc" if v is None else f"{v}" for v in settle)
        lines.append(
            f"{name:22s} {' / '.join(map(str, rise)):24s} {' / '.join(map(str, over)):24s} {st}"
        )
    return "\n".join(lines)


def study_main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Tutuko et al. 2019 Table III, Fig. 9 and Fig. 10")
    ap.add_argument("--seeds", type=int, default=10, help="step-response seeds 0..N-1")
    ap.add_argument("--targets", nargs="*", default=list(TARGETS), choices=list(TARGETS))
    ap.add_argument("--step-duration", type=float, default=None, help="Table III record length (s)")
    ap.add_argument(
        "--fig10-worlds",
        nargs="+",
        default=list(FIG10_WORLDS),
        help=f"route-planner worlds of Fig. 10 (default: {' '.join(FIG10_WORLDS)})",
    )
    ap.add_argument("--no-fig10", action="store_true", help="skip Fig. 10")
    ap.add_argument(
        "--quick", action="store_true", help="smoke run: one seed, the leader, one Fig. 10 world"
    )
    ap.add_argument("--fig10-seeds", type=int, default=1)
    ap.add_argument("--out", type=Path, default=Path("runs/study_fuzzy"))
    add_parallel_arguments(ap)
    args = ap.parse_args(argv)
    if args.quick:
        args.seeds, args.targets, args.fig10_seeds = 1, ["leader"], 1
        args.fig10_worlds = args.fig10_worlds[:1]
    parallel = {"backend": args.backend, "workers": args.workers}
    args.out.mkdir(parents=True, exist_ok=True)
    seeds = list(range(args.seeds))
    report: dict = {"seeds": seeds}
    for target in args.targets:
        start = time.perf_counter()
        table = table_iii(target, seeds, args.step_duration, **parallel)
        summary = summarise(table)
        text = format_table_iii(target, summary, len(seeds), args.step_duration)
        accept = acceptance(table)
        (args.out / f"table_iii_{target}.txt").write_text(text + "\n", encoding="utf-8")
        plot_responses(target, table, args.out, seeds[0])
        print(text)
        print(f"Fuzzy-DPSO better on k of {len(seeds)} seeds (rise, settling, overshoot no worse):")
        for key, counts in accept.items():
            print(f"  {key:32s} {counts}")
        print(f"({time.perf_counter() - start:.0f} s wall)")
        report[target] = {"summary": summary, "acceptance": accept}
    if not args.no_fig10:
        seeds10 = list(range(args.fig10_seeds))
        cut = 3.0 if args.quick else None
        rows = fig10(tuple(args.fig10_worlds), seeds10, args.out, **parallel, duration_s=cut)
        report["fig10"] = rows
        print(
            "Fig. 10: world, mode, seed: success, time to goal, collisions, min clearance (team /"
            " leader), formation error"
        )
        for r in rows:
            print(
                f"  {r['world']:14s} {r['mode']:10s} s{r['seed']}: {r['success']}, "
                f"{r['time_to_goal_s']}, {r['collisions']}, {r['min_clearance_m']:.3f} / "
                f"{r['leader_min_clearance_m']:.3f} m, {r['formation_error_mean_m']}"
            )
        report["fig10_summary"] = fig10_summary(rows)
        print("Fig. 10 per world and mode (means over seeds; collisions summed):")
        for r in report["fig10_summary"]:
            print(
                f"  {r['world']:14s} {r['mode']:10s} goal {r['successes']}/{r['runs']}, "
                f"{r['time_to_goal_s']:.1f} s, collisions {r['collisions']}, clearance "
                f"{r['min_clearance_m']:.3f} m (leader {r['leader_min_clearance_m']:.3f} m)"
            )
    (args.out / "results.json").write_text(json.dumps(report, indent=1, default=_json), "utf-8")
    return 0


def _json(value: object) -> object:
    return None if isinstance(value, float) and math.isnan(value) else str(value)
