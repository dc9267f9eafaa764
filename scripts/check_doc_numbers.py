#!/usr/bin/env python3
"""Re-run the numbers docs/ and BENCHMARKS.md state and fail when one drifts beyond its spread.

python scripts/check_doc_numbers.py [--cheap] [--only WORD ...] [--from DIR ...]
python scripts/check_doc_numbers.py --compare DOC "DOC HEADING" STUDY_FILE ["STUDY HEADING"]

Each claim (lfbullet/bench/claims.py) names the command that produced its number; this script
re-measures it (the tracking study's ten seeds take many minutes) and prints one line per claim:
ok, DRIFTED, or skipped (its command needs an optional package that is not installed), the
doc's value, the re-run's and the spread. ``--from DIR`` reads the study tables (table.md,
fig5.md, engines.md) from finished runs' folders instead of re-running the studies: the first
folder holding the file counts, and a claim whose row is not in it is reported, not run.

``--compare`` checks a doc table copied from a study's markdown table cell by cell: every number
of the table after the line DOC HEADING in DOC against the cell of the same row (first cell) and
column (header) of the table after STUDY HEADING in STUDY_FILE (no heading: its first table;
a heading "## A >> ### B" is the first line B after line A, for a heading that recurs);
``--tolerance`` allows a difference. Exit 0 when every claim or cell holds, 1 when one drifted,
2 for bad arguments. The cheap claims also run in the test suite (tests/unit/test_doc_numbers.py).
"""

from __future__ import annotations

import os
import sys

# Before anything slow: Ctrl-C / SIGTERM exit 130 with one line, also while modules import.
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from scripts._support import exit_on_interrupt, run, script_parser

exit_on_interrupt(__name__)

from pathlib import Path  # noqa: E402

from lfbullet.bench import claims_docs  # noqa: E402
from lfbullet.bench.claims import CLAIMS, check  # noqa: E402


def compare(args: list[str], tolerance: float) -> int:
    doc, doc_heading, study, *rest = args
    study_heading = rest[0] if rest else None
    texts = []
    for name in (doc, study):
        try:
            texts.append(Path(name).read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError) as exc:
            print(f"check_doc_numbers: --compare: {name}: cannot read ({exc})", file=sys.stderr)
            return 2
    for name, text, heading in ((doc, texts[0], doc_heading), (study, texts[1], study_heading)):
        try:
            claims_docs.markdown_table(text, heading)
        except ValueError as exc:  # a heading or table not found
            print(f"check_doc_numbers: --compare: {name}: {exc}", file=sys.stderr)
            return 2
    compared, bad = claims_docs.compare_tables(
        texts[0], doc_heading, texts[1], study_heading, tolerance
    )
    for m in bad:
        print(f"DRIFTED  {doc}: {m.row} | {m.column}: doc {m.doc!r}, study {m.study!r}")
    print(f"{compared - len(bad)} cells agree, {len(bad)} differ ({doc} against {study})")
    return 1 if bad else 0


def main(argv: list[str] | None = None) -> int:
    p = script_parser(description=__doc__.splitlines()[0])
    p.add_argument("--cheap", action="store_true", help="only the claims the test suite runs")
    p.add_argument("--only", nargs="+", default=(), help="claims whose name contains a word")
    p.add_argument(
        "--from",
        dest="folders",
        nargs="+",
        type=Path,
        default=(),
        help="read study tables from these finished runs' folders; run no study",
    )
    p.add_argument(
        "--compare",
        nargs="+",
        metavar="ARG",
        help="DOC 'DOC HEADING' STUDY_FILE ['STUDY HEADING']: a doc table against a study's",
    )
    p.add_argument("--tolerance", type=float, default=0.0, help="--compare: allowed difference")
    args = p.parse_args(argv)
    if args.compare is not None:
        if not 3 <= len(args.compare) <= 4:
            p.error("--compare: DOC 'DOC HEADING' STUDY_FILE ['STUDY HEADING']")
        return compare(args.compare, args.tolerance)
    for folder in args.folders:
        if not folder.is_dir():
            p.error(f"--from: {folder}: not a folder")
    claims_docs.FROM[:] = args.folders
    claims = [
        c
        for c in CLAIMS
        if (c.cheap or not args.cheap) and (not args.only or any(w in c.name for w in args.only))
    ]
    if not claims:
        p.error("--only: no claim matches")
    drifted = skipped = 0
    for claim in claims:
        claim.stated()  # a doc that no longer states the number fails here, --from or not
        try:
            result = check(claim)
        except FileNotFoundError as missing:
            if not args.folders:
                raise
            result = None
            note = str(missing)
        else:
            note = result.note if args.folders else ""
        if note:  # --from: the folders hold no table with this row (another run's)
            skipped += 1
            print(f"{'absent':8s} {claim.doc}: {claim.name}: {note}", flush=True)
            continue
        assert result is not None
        skipped += bool(result.skipped)
        drifted += not result.skipped and not result.ok
        print(result.line(), flush=True)
    passed = len(claims) - drifted - skipped
    print(f"{passed} passed, {drifted} failed, {skipped} not re-run")
    return 1 if drifted else 0


if __name__ == "__main__":
    run(main)
