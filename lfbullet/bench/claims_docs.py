"""docs/*.md result tables as claims (lfbullet/bench/claims.py): a doc cell against the same
cell of the table its study writes (``table.md`` in the study's ``--out``), found by the row's
first cells and the column's header. The studies take minutes to hours, so these run only from
``scripts/check_doc_numbers.py`` (``--only WORD`` picks them by name), never in the test suite.
"""

from __future__ import annotations

import dataclasses
import re
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from functools import cache, partial
from pathlib import Path

from lfbullet.bench.doc_claim import REPO, Claim, numbers


@cache
def study_output(command: tuple[str, ...], output: str, out_name: str = "") -> str:
    """The text of ``output`` that ``python <command> --out TMP[/out_name]`` writes into TMP
    (run once a process; ``out_name``: for a study whose --out names a file)."""
    with tempfile.TemporaryDirectory() as tmp:
        target = str(Path(tmp, out_name))
        subprocess.run(
            [sys.executable, str(REPO / command[0]), *command[1:], "--out", target],
            check=True,
            stdout=subprocess.DEVNULL,
        )
        return (Path(tmp) / output).read_text(encoding="utf-8")


def study_outputs(command: tuple[str, ...], output: str, out_name: str = "") -> list[str]:
    """The texts to read a study's table from: with ``FROM`` set (``check_doc_numbers.py
    --from DIR ...``), ``output`` of every one of those folders holding it (nothing is run);
    otherwise the one the command writes (:func:`study_output`)."""
    if not FROM:
        return [study_output(command, output, out_name)]
    found = [(f / output).read_text(encoding="utf-8") for f in FROM if (f / output).is_file()]
    if not found:
        raise FileNotFoundError(f"{output}: in none of {', '.join(map(str, FROM))}")
    return found


FROM: list[Path] = []
"""Study output folders to read instead of re-running the studies (``--from``)."""


def markdown_table(text: str, heading: str | None) -> list[list[str]]:
    """The cells of the first markdown table after the line ``heading`` (None: the text's first
    table; ``"## A >> ### B"``: the first line B after the first line A): the header row, then
    the body rows (the |---| line dropped)."""
    lines = text.splitlines()
    start = 0
    for part in heading.split(" >> ") if heading is not None else ():  # "## A >> ### B"
        try:
            start = next(i for i in range(start, len(lines)) if lines[i].strip() == part) + 1
        except StopIteration:
            raise ValueError(f"no heading {part!r}") from None
    table = []
    for line in lines[start:]:
        if line.startswith("|"):
            table.append([c.strip() for c in line.strip().strip("|").split("|")])
        elif table:
            break
    if not table:
        raise ValueError(f"no table after {heading!r}")
    return [table[0], *table[2:]]


def table_value(
    text: str, heading: str | None, key: tuple[str, ...], column: str | int, part: int = 0
) -> float:
    """The ``part``-th number (0: the first) of the cell in column ``column`` (its header, or
    its 0-based position where two headers read alike) of the row whose first cells are
    ``key``, in the first markdown table after the line ``heading`` (None: the first table)."""
    header, *rows = markdown_table(text, heading)
    index = column if isinstance(column, int) else header.index(column)
    for row in rows:
        if tuple(row[: len(key)]) == key:
            found = numbers(row[index])
            return found[part] if len(found) > part else float("nan")
    raise ValueError(f"{heading}: no row {key}")


@dataclass(frozen=True)
class Mismatch:
    row: str
    column: str
    doc: str
    study: str


def compare_tables(
    doc_text: str,
    doc_heading: str,
    study_text: str,
    study_heading: str | None,
    tolerance: float = 0.0,
) -> tuple[int, list[Mismatch]]:
    """Every cell of a doc table against the study table's cell of the same row (its first
    cell) and column (its header): (cells compared, the cells whose numbers differ by more
    than ``tolerance``). A row or column the study table lacks is a mismatch; the doc's
    parenthesised paper figures are compared too (the study writes them beside ours)."""
    doc_header, *doc_rows = markdown_table(doc_text, doc_heading)
    study_header, *study_rows = markdown_table(study_text, study_heading)
    by_key = {row[0]: row for row in study_rows}
    compared, bad = 0, []
    for row in doc_rows:
        for index, (column, value) in enumerate(zip(doc_header, row, strict=False)):
            if index == 0 or not numbers(value):
                continue
            compared += 1
            other = by_key.get(row[0])
            # a header that recurs ("mean abs" twice) is matched by its occurrence
            nth = doc_header[:index].count(column)
            where = [i for i, h in enumerate(study_header) if h == column]
            if other is None or len(where) <= nth:
                bad.append(Mismatch(row[0], column, value, "(not in the study's table)"))
                continue
            theirs = other[where[nth]]
            a, b = numbers(value), numbers(theirs)
            if len(a) != len(b) or any(abs(x - y) > tolerance for x, y in zip(a, b, strict=True)):
                bad.append(Mismatch(row[0], column, value, theirs))
    return compared, bad


@dataclass(frozen=True)
class DocTable:
    """A doc's result table and the study table it copies (``output``: the file the command
    writes into its ``--out`` folder; a ``.md`` beside a ``.csv`` when ``--out`` names the CSV)."""

    name: str
    doc: str
    doc_heading: str
    doc_columns: tuple[str, ...]  # the doc table's header cells
    command: tuple[str, ...]  # scripts/X.py and its arguments (the doc's command, without --out)
    output: str
    output_heading: str | None
    tolerance: float
    out_name: str = ""  # --out TMP/out_name (a study whose --out is a file)

    def claim(
        self,
        key: tuple[str, ...],
        column: str | int,
        part: int = 0,
        study_key: tuple[str, ...] | None = None,
        study_column: str | int | None = None,
        tolerance: float | None = None,
        what: str = "",
        study_part: int | None = None,
    ) -> Claim:
        """The ``part``-th number of the doc's cell (``key``, ``column``) against the
        ``study_part``-th of the study's (``study_key``, ``study_column``; by default the
        same)."""
        text = " ".join(str(p) for p in ("python", *self.command))
        index = column if isinstance(column, int) else self.doc_columns.index(column)
        label = self.doc_columns[index] or "value"
        return Claim(
            f"{self.name}: {' '.join(key)}: {label}{what}",
            self.doc,
            cell_text(key, index, after=self.doc_heading),
            text,
            partial(
                _measure,
                self,
                study_key or key,
                column if study_column is None else study_column,
                part if study_part is None else study_part,
            ),
            tolerance=self.tolerance if tolerance is None else tolerance,
            part=part,
        )


def cell_text(key: tuple[str, ...], column: int, after: str = "") -> str:
    """Pattern whose one group is the whole text of cell ``column`` (0-based) of the markdown
    row whose first cells are ``key``, after the text ``after`` ("A >> B": B after A)."""
    head = "".join(re.escape(h) + ".*?" for h in after.split(" >> ")) if after else ""
    row = r"\| " + r" \| ".join(re.escape(k) for k in key) + r" \|"
    return head + row + r"[^|]*\|" * (column - len(key)) + r"([^|]*)\|"


def _measure(table: DocTable, key: tuple[str, ...], column: str | int, part: int = 0) -> float:
    texts = study_outputs(table.command, table.output, table.out_name)
    for text in texts[:-1]:  # --from: the first folder whose table has the row
        try:
            return table_value(text, table.output_heading, key, column, part)
        except ValueError:
            continue
    return table_value(texts[-1], table.output_heading, key, column, part)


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


TABLE_I_BLOCKS = ("moving obstacles (moving_1, moving_2, moving_3, moving_4)",
                  "static and moving obstacles (static_and_moving)")  # fmt: skip


def table_i(cost: str, block: str) -> DocTable:
    """route_planning.md's Table I block of ``cost`` against the study's (the doc's command: six
    worlds, ``--costs COST``, 10 seeds): every number of every cell, paper figures included,
    ±0.01 (the study is deterministic per seed; its printed precision)."""
    return DocTable(
        f"planners: Table I, {cost}, {block.split(' (')[0]}",
        "docs/route_planning.md",
        f"### Table I layout, cost: {cost} — ours (paper) >> #### {block}",
        (),
        ("scripts/study_planners.py", "--worlds",
         "moving_1,moving_2,moving_3,moving_4,static_and_moving,u_trap", "--costs", cost,
         "--seeds", "10", "--sweep-seeds", "0", "--no-panels", "--workers", "1"),
        "table.md",
        f"## Table I layout, cost: {cost} — ours (paper) >> ### {block}",
        tolerance=0.01,
    )  # fmt: skip


def docs_claims() -> tuple[Claim, ...]:
    success = [
        ROUTE_SUCCESS.claim((world, cost), planner)
        for world in PLANNER_WORLDS
        for cost in ("paper", "geodesic")
        for planner in PLANNERS
    ]
    blocks = [
        claim
        for cost in ("paper", "geodesic")
        for block in TABLE_I_BLOCKS
        for claim in table_claims(table_i(cost, block))
    ]
    return (*success, *blocks)


def table_claims(
    table: DocTable,
    keys: int = 1,
    tolerance: float | None = None,
    skip: tuple[str, ...] = (),
) -> list[Claim]:
    """A claim for every number of every cell of the doc table after ``table.doc_heading``
    (rows keyed by their first ``keys`` cells; columns whose header is in ``skip`` left out),
    read from the doc as it is now: the doc may be re-measured, and its claims follow it. A doc
    without that table gives one claim that fails, so the tests say so."""
    text = (REPO / table.doc).read_text(encoding="utf-8")
    try:
        header, *rows = markdown_table(text, table.doc_heading)
    except ValueError:
        return [table.claim(("(the table is gone)",), 0)]
    table = dataclasses.replace(table, doc_columns=tuple(header))
    claims = []
    for row in rows:
        for index in range(keys, min(len(row), len(header))):
            if header[index] in skip:
                continue
            for part in range(len(numbers(row[index]))):
                claims.append(
                    table.claim(
                        tuple(row[:keys]),
                        index,
                        part,
                        study_column=header[index],
                        tolerance=tolerance,
                        what=f" [{part}]" if part else "",
                    )
                )
    return claims
