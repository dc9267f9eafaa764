"""Regenerate the hybrid-formation study under runs/study_hybrid/ (slow: tens of minutes).

nice python scripts/study_hybrid.py [--seeds 20] [--backend process|ray] [--workers 2] [--out DIR]
[--quick]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from lfbullet.parallel import add_parallel_arguments  # noqa: E402
from lfbullet.studies.hybrid import VARIANTS, WORLDS, load_rows, main, table  # noqa: E402

if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", type=int, default=20)
    p.add_argument("--worlds", nargs="+", choices=WORLDS, default=list(WORLDS))
    p.add_argument("--variants", nargs="+", choices=VARIANTS, default=list(VARIANTS))
    p.add_argument("--out", type=Path, default=Path("runs/study_hybrid"))
    p.add_argument("--quick", action="store_true", help="smoke run: one 20 s seed per cell")
    p.add_argument("--report", action="store_true", help="only re-make table.md from runs.csv")
    add_parallel_arguments(p, workers=2)
    a = p.parse_args()
    if a.report:
        text = table(load_rows(a.out / "runs.csv"))
        (a.out / "table.md").write_text(text, encoding="utf-8")
        print(text)
        sys.exit(0)
    main(a.out, a.seeds, a.backend, a.workers, tuple(a.worlds), tuple(a.variants), a.quick)
