"""Tutuko et al. 2019 Table III, Fig. 9 and Fig. 10 (after scripts/tune_fuzzy.py).

Writes runs/study_fuzzy/.
"""

from __future__ import annotations

import os
import sys

# Before anything slow: Ctrl-C / SIGTERM exit 130 with one line, also while modules import.
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from scripts._support import count, exit_on_interrupt, output_dir, run, script_parser, seconds

exit_on_interrupt(__name__)

import json
import math
import time
from pathlib import Path

from lfbullet.studies.fuzzy import TARGETS  # noqa: E402
from lfbullet.studies.fuzzy_report import format_table_iii  # noqa: E402
from lfbullet.studies.fuzzy_table import (  # noqa: E402
    FIG10_WORLDS,
    acceptance,
    fig10,
    fig10_summary,
    plot_responses,
    summarise,
    table_iii,
)
from lfbullet.system.parallel import add_parallel_arguments  # noqa: E402


def study_main(argv: list[str] | None = None) -> int:
    ap = script_parser(description="Tutuko et al. 2019 Table III, Fig. 9 and Fig. 10")
    ap.add_argument("--seeds", type=count(), default=10, help="step-response seeds 0..N-1")
    ap.add_argument("--targets", nargs="*", default=list(TARGETS), choices=list(TARGETS))
    ap.add_argument(
        "--step-duration", type=seconds(), default=None, help="Table III record length (s)"
    )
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
    ap.add_argument("--fig10-seeds", type=count(), default=1)
    ap.add_argument("--out", type=output_dir, default=Path("runs/study_fuzzy"))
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


if __name__ == "__main__":
    run(study_main)
