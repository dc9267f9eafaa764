"""Regenerate the hybrid-formation study under runs/study_hybrid/ (slow: tens of minutes).

nice python scripts/study_hybrid.py [--seeds 20] [--backend process|ray] [--workers 2] [--out DIR]
[--quick]
nice python scripts/study_hybrid.py --sweep [--seeds 10] [--ablation-seeds N] [--engine kinematic]
[--scenarios TEXT ...]   (leader failure at 5..40 s, blackouts of 0.25..5 s; hybrid and paper_only;
seed by seed over the scenarios; --report [--seeds N] re-makes sweep_table.md from seeds < N)
nice python scripts/study_hybrid.py --sweep --unseen [--seeds 2] [--variants hybrid]
(random fault times, other blackout lengths and combined faults, in a second scene too)
"""

from __future__ import annotations

import os
import sys

# Before anything slow: Ctrl-C / SIGTERM exit 130 with one line, also while modules import.
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from scripts._support import count, exit_on_interrupt, output_dir, run, script_parser

exit_on_interrupt(__name__)

from pathlib import Path

from lfbullet.studies import hybrid, hybrid_sweep  # noqa: E402
from lfbullet.system.parallel import add_parallel_arguments  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    p = script_parser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", type=count(), default=20)
    p.add_argument("--worlds", nargs="+", choices=hybrid.WORLDS, default=list(hybrid.WORLDS))
    p.add_argument("--variants", nargs="+", choices=hybrid.VARIANTS, default=list(hybrid.VARIANTS))
    p.add_argument("--out", type=output_dir, default=Path("runs/study_hybrid"))
    p.add_argument("--quick", action="store_true", help="smoke run: one short seed per cell")
    p.add_argument("--report", action="store_true", help="only re-make table.md from runs.csv")
    p.add_argument("--sweep", action="store_true", help="the fault sweep (sweep_table.md)")
    p.add_argument("--engine", choices=("dynamic", "kinematic"), default=None)
    p.add_argument("--ablation-seeds", type=count(), default=None, help="seeds of paper_only rows")
    p.add_argument("--scenarios", nargs="+", default=None, help="sweep scenarios containing")
    p.add_argument("--unseen", action="store_true", help="with --sweep: the unseen fault check")
    add_parallel_arguments(p, workers=2)
    a = p.parse_args(argv)
    if a.report and a.sweep:  # --seeds given: only the seeds below it (complete rounds)
        seeds = a.seeds if "--seeds" in (argv if argv is not None else sys.argv) else None
        print(hybrid_sweep.remake_sweep_table(a.out, seeds, a.unseen))
        return 0
    if a.report:
        print(hybrid.remake_table(a.out))
        return 0
    if a.sweep:
        summary = hybrid_sweep.run_sweep(
            a.out,
            a.seeds,
            a.backend,
            a.workers,
            engine=a.engine,
            ablation_seeds=a.ablation_seeds,
            scenarios=tuple(a.scenarios) if a.scenarios else None,
            unseen=a.unseen,
            **({"variants": tuple(a.variants)} if a.variants != list(hybrid.VARIANTS) else {}),
        )
        print(summary)
        return 0
    worlds, variants = tuple(a.worlds), tuple(a.variants)
    print(hybrid.run(a.out, a.seeds, a.backend, a.workers, worlds, variants, a.quick))
    return 0


if __name__ == "__main__":
    run(main)
