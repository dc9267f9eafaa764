#!/usr/bin/env python3
"""Every bundled world run at one seed for a few seconds, its results.json (minus the wall-time
and version fields) and trajectory.csv kept, so that two code versions can be shown to give
byte-identical runs (a refactor's acceptance check).

python scripts/check_same_runs.py snapshot runs/before [--seed 1] [--duration 5] [--workers 2]
python scripts/check_same_runs.py compare runs/before runs/after

``snapshot`` runs each world through the command line (``python -m lfbullet.cli``) in its own
process and writes DIR/<world>/results.json (normalised) and DIR/<world>/trajectory.csv;
``compare`` prints one line per world that differs and exits 1 if any does.
"""

from __future__ import annotations

import os
import sys

# Before anything slow: Ctrl-C / SIGTERM exit 130 with one line, also while modules import.
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from scripts._support import count, exit_on_interrupt, run, script_parser, seconds

exit_on_interrupt(__name__)

import json
import subprocess
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
from lfbullet.system.parallel import add_parallel_arguments, evaluate  # noqa: E402

# Fields that differ between two runs of the same code (wall clock) or two commits (version).
VOLATILE = ("wall_time_s", "real_time_factor", "cpu_ms_per_tick", "version", "cpu_s", "peak_kb")
WORLDS = ROOT / "worlds"
NOT_WORLDS = ("tuned", "tuning")  # tuned controller files and tuning set-ups, not worlds


def bundled_world_files() -> list[Path]:
    """Every bundled world file, sub-folders included."""
    return sorted(
        p for p in WORLDS.rglob("*.yaml") if p.relative_to(WORLDS).parts[0] not in NOT_WORLDS
    )


def _strip(value: object) -> object:
    """``value`` without the volatile fields, at any depth."""
    if isinstance(value, dict):
        return {k: _strip(v) for k, v in value.items() if k not in VOLATILE}
    if isinstance(value, list):
        return [_strip(v) for v in value]
    return value


def run_one(task: tuple[str, int, float, str]) -> str:
    """Run one world into ``out/<name>``; returns the world's name."""
    world, seed, duration, out = task
    name = Path(world).relative_to(WORLDS).with_suffix("").as_posix().replace("/", "__")
    target = Path(out) / name
    target.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "lfbullet.cli", world, "--seed", str(seed)]
        cmd += ["--duration", str(duration), "--out", tmp, "--quiet"]
        done = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
        if done.returncode != 0:
            (target / "error.txt").write_text(f"exit {done.returncode}\n{done.stderr}")
            return name
        document = json.loads((Path(tmp) / "results.json").read_text())
        (target / "results.json").write_text(json.dumps(_strip(document), indent=1) + "\n")
        (target / "trajectory.csv").write_bytes((Path(tmp) / "trajectory.csv").read_bytes())
    return name


def compare(a: Path, b: Path) -> list[str]:
    """One line per world whose files differ between snapshots ``a`` and ``b``."""
    names = sorted({p.name for p in a.iterdir()} | {p.name for p in b.iterdir()})
    differ = []
    for name in names:
        for file in ("results.json", "trajectory.csv", "error.txt"):
            left, right = a / name / file, b / name / file
            if left.exists() != right.exists():
                differ.append(f"{name}: {file} only in {a if left.exists() else b}")
            elif left.exists() and left.read_bytes() != right.read_bytes():
                differ.append(f"{name}: {file} differs")
    return differ


def main(argv: list[str] | None = None) -> int:
    ap = script_parser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)
    snap = sub.add_parser("snapshot", help="run every bundled world into DIR")
    snap.add_argument("out", type=Path)
    snap.add_argument("--seed", type=count(least=0, most=2**63 - 1), default=1)
    snap.add_argument("--duration", type=seconds(), default=5.0)
    add_parallel_arguments(snap)
    cmp = sub.add_parser("compare", help="compare two snapshots")
    cmp.add_argument("a", type=Path)
    cmp.add_argument("b", type=Path)
    args = ap.parse_args(argv)
    if args.command == "compare":
        differ = compare(args.a, args.b)
        print("\n".join(differ) if differ else f"identical: {len(list(args.a.iterdir()))} worlds")
        return 1 if differ else 0
    tasks = [(str(w), args.seed, args.duration, str(args.out)) for w in bundled_world_files()]
    names = evaluate(run_one, tasks, args.backend, args.workers, progress="worlds")
    failed = [n for n in names if (args.out / n / "error.txt").exists()]
    print(f"{len(names)} worlds into {args.out}; {len(failed)} failed: {', '.join(failed)}")
    return 0


if __name__ == "__main__":
    run(main)
