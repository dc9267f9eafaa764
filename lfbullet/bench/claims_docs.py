"""docs/*.md result tables as claims (lfbullet/bench/claims.py): a doc cell against the same
cell of the table its study writes (``table.md`` in the study's ``--out``), found by the row's
first cells and the column's header. The studies take minutes to hours, so these run only from
``scripts/check_doc_numbers.py`` (``--only WORD`` picks them by name), never in the test suite.
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from functools import cache, partial
from pathlib import Path

from lfbullet.bench.claims_bench import NUMBER, cell
from lfbullet.bench.doc_claim import REPO, Claim


@cache
def study_output(command: tuple[str, ...], output: str) -> str:
    """The text of ``output`` that ``python <command> --out TMP`` writes (run once a process)."""
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run(
            [sys.executable, str(REPO / command[0]), *command[1:], "--out", tmp],
            check=True,
            stdout=subprocess.DEVNULL,
        )
        return (Path(tmp) / output).read_text(encoding="utf-8")


def table_value(text: str, heading: str, key: tuple[str, ...], column: str) -> float:
    """The first number of the cell in column ``column`` (its header) of the row whose first
    cells are ``key``, in the first markdown table after the line ``heading``."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.strip() == heading)
    table = []
    for line in lines[start + 1 :]:
        if line.startswith("|"):
            table.append([c.strip() for c in line.strip().strip("|").split("|")])
        elif table:
            break
    header = table[0]
    for row in table[2:]:
        if tuple(row[: len(key)]) == key:
            match = re.search(NUMBER, row[header.index(column)])
            return float(match.group(1)) if match else float("nan")
    raise ValueError(f"{heading}: no row {key}")


@dataclass(frozen=True)
class DocTable:
    """A doc's result table and the study table it copies."""

    name: str
    doc: str
    doc_heading: str
    doc_columns: tuple[str, ...]  # the doc table's header cells
    command: tuple[str, ...]  # scripts/X.py and its arguments (the doc's command, without --out)
    output: str
    output_heading: str
    tolerance: float

    def claim(self, key: tuple[str, ...], column: str) -> Claim:
        text = " ".join(str(p) for p in ("python", *self.command))
        return Claim(
            f"{self.name}: {' '.join(key)}: {column}",
            self.doc,
            cell(key, self.doc_columns.index(column), after=self.doc_heading),
            text,
            partial(_measure, self, key, column),
            tolerance=self.tolerance,
        )


def _measure(table: DocTable, key: tuple[str, ...], column: str) -> float:
    text = study_output(table.command, table.output)
    return table_value(text, table.output_heading, key, column)


PLANNERS = ("opso", "gpso", "gpso_inertia", "dpso")
PLANNER_WORLDS = ("static_simple", "rectangular_room", "cluttered_1", "cluttered_2", "u_trap",
                  "dense_clutter", "deep_u", "moving_1", "moving_2", "moving_3", "moving_4",
                  "static_and_moving")  # fmt: skip
ROUTE_SUCCESS = DocTable(
    "planners: leader successes of 10",
    "docs/route_planning.md",
    "### Leader success and path / A* shortest, every world",
    ("world", "cost", *PLANNERS),
    ("scripts/study_planners.py", "--seeds", "10", "--workers", "2"),
    "table.md",
    "## Leader success and path / A* shortest",
    tolerance=1.0,  # one run in ten
)


def docs_claims() -> tuple[Claim, ...]:
    return tuple(
        ROUTE_SUCCESS.claim((world, cost), planner)
        for world in PLANNER_WORLDS
        for cost in ("paper", "geodesic")
        for planner in PLANNERS
    )
