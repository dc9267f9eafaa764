"""Figures that summarise a table elsewhere, as claims (lfbullet/bench/claims.py): BENCHMARKS.md's
targets table, docs/kinematic.md's speed figures and its nine-world fidelity row. Each number
must be the number (or the least / greatest of the numbers) of a named cell of the table it
summarises, in BENCHMARKS.md or a doc; those cells are re-measured by their own claims. These
read the docs only, so they all run in the test suite: a table re-measured without its summary
updated fails there.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from lfbullet.bench.claims_docs import cell_text, markdown_table
from lfbullet.bench.doc_claim import REPO, Claim, numbers

BENCH = "BENCHMARKS.md"
TARGETS = "## Targets (issues 2, 3, 5, 6, 7) and where we stand"
LOOP = "## Full loop vs bare pybullet stepping, issue 14 (CPU time)"
SCALE = "## Scale: kinematic and dynamic engines beside IR-SIM (issue 14)"
PSO = "## PSO family"
ROUTE_DOC = "docs/route_planning.md"


@dataclass(frozen=True)
class Source:
    """Cells of one table: the first table after the line opening with ``heading`` in ``doc``
    (``"A >> B"``: the line B after the line A) whose header has ``column``; the ``part``-th
    number of that column's cell in the rows whose first cells are one of ``rows`` (empty: every
    row), reduced by ``pick`` ("only", "min" or "max")."""

    command: str
    heading: str
    column: str | int  # a header, or its 0-based position where two headers read alike
    rows: tuple[tuple[str, ...], ...] = ()
    part: int = 0
    pick: str = "only"
    doc: str = BENCH

    def value(self) -> float:
        values = [numbers(cell)[self.part] for cell in self.cells()]
        if self.pick == "only":
            if len(values) != 1:
                raise ValueError(f"{self.doc}: {self.heading}: {len(values)} cells, not one")
            return values[0]
        return min(values) if self.pick == "min" else max(values)

    def cells(self) -> list[str]:
        lines = (REPO / self.doc).read_text(encoding="utf-8").splitlines()
        start = 0
        for part in self.heading.split(" >> "):
            start = _line(lines, start, lambda line, part=part: line.strip().startswith(part))
        while True:  # the first table after the heading whose header has the column
            start = _line(lines, start, lambda line: line.startswith("|"))
            header, *rows = markdown_table("\n".join(lines[start:]), None)
            if self.column in header or isinstance(self.column, int):
                break
            start = _line(lines, start, lambda line: not line.startswith("|"))
        index = self.column if isinstance(self.column, int) else header.index(self.column)
        chosen = [r[index] for r in rows if not self.rows or any(_keyed(r, k) for k in self.rows)]
        if not chosen:
            raise ValueError(f"{self.doc}: {self.heading}: no row {self.rows}")
        return chosen


def _keyed(row: list[str], key: tuple[str, ...]) -> bool:
    return tuple(row[: len(key)]) == key


def _line(lines: list[str], start: int, wanted) -> int:
    try:
        return next(i for i in range(start, len(lines)) if wanted(lines[i]))
    except StopIteration:
        raise ValueError(f"no line after {start} as wanted") from None


@dataclass(frozen=True)
class TextSource:
    """A number in a doc's running text (the pattern's one group), whitespace runs as one."""

    command: str
    pattern: str
    doc: str = BENCH

    def value(self) -> float:
        text = " ".join((REPO / self.doc).read_text(encoding="utf-8").split())
        match = re.search(self.pattern, text)
        if match is None:
            raise ValueError(f"{self.doc}: no text {self.pattern!r}")
        return float(match.group(1))


@dataclass(frozen=True)
class Several:
    """The least or greatest of several sources' values."""

    command: str
    sources: tuple[Source, ...]
    pick: str

    def value(self) -> float:
        values = [s.value() for s in self.sources]
        return min(values) if self.pick == "min" else max(values)


LOOP_CMD = "python scripts/bench.py loop (the loop table)"
SCALE_CMD = "python scripts/bench.py scale (the scale tables)"
PSO_CMD = "python scripts/bench.py pso (the PSO tables)"
VIDEO = "## Video export vs bare getCameraImage"
VIDEO_CMD = "python scripts/bench.py render (the video table)"
FUZZY = "## Fuzzy controller vs scikit-fuzzy"
FUZZY_CMD = "python scripts/bench.py fuzzy (the fuzzy table)"
SWARM = "## Swarm stacks: on-board cost per robot-tick"
SWARM_CMD = "python scripts/bench.py swarm (the swarm stacks table)"
ROUTE = "## Route planner per control tick"
ROUTE_CMD = "python scripts/bench.py route (the route planner table)"
TUNING = "## Tuning throughput (serial vs process pool vs Ray)"
TUNING_CMD = "python scripts/bench.py tuning (the tuning throughput table)"
TABLE_I_CMD = "python scripts/study_planners.py (docs/route_planning.md's Table I blocks)"
OURS = tuple((v,) for v in ("opso", "gpso", "gpso-ring", "dpso", "constriction",
                            "constriction-ring"))  # fmt: skip
KMS = "ms per robot-s: kin / dyn / IR-SIM"


def _leaders(cost: str, pick: str) -> Several:
    """The least or greatest leader Resource (kB per tick) of a cost mode's two Table I blocks."""
    return Several(
        TABLE_I_CMD,
        tuple(
            Source(
                TABLE_I_CMD,
                f"### Table I layout, cost: {cost} — ours (paper) >> {block}",
                f"{variant} leader",
                (("Resource (kB per tick)",),),
                doc=ROUTE_DOC,
            )  # fmt: skip
            for block in (
                "#### moving obstacles (moving_1, moving_2, moving_3, moving_4)",
                "#### static and moving obstacles (static_and_moving)",
            )  # fmt: skip
            for variant in ("OPSO", "GPSO", "GPSO_INERTIA", "DPSO")
        ),
        pick,
    )


TARGET_ROWS: tuple[tuple[str, tuple[Source | TextSource | Several, ...]], ...] = (
    ("full loop ≥ 25× real time at N = 5, 240 Hz physics",
     (Source(LOOP_CMD, LOOP, "full loop RTF", (("5",),)),)),
    ("overhead full/bare ≤ 1.3 at N = 5 and N = 100 (issue 28: ≤ 1.5 at N = 5)",
     (Source(LOOP_CMD, LOOP, "overhead full/bare", (("5",),)),
      Source(LOOP_CMD, LOOP, "overhead full/bare", (("100",),)))),
    ("kinematic engine ≥ 1× real time at N = 1000 on one core (issue 14)",
     (Source(SCALE_CMD, SCALE, "RTF CPU: kin / dyn / IR-SIM", (("1000",),)),)),
    ("kinematic ≥ 10× IR-SIM's real-time factor at N = 100",
     (Source(SCALE_CMD, SCALE, "kin / IR-SIM (CPU)", (("100",),)),)),
    ("cost per robot-second grows ≤ 1.3× from N = 10 to 1000 (kinematic)",
     (Source(SCALE_CMD, SCALE, KMS, (("10",),)), Source(SCALE_CMD, SCALE, KMS, (("1000",),)))),
    ("peak RSS of a 1000-robot 600 s kinematic run ≤ 1 GB",
     (TextSource(SCALE_CMD, r"600 s kinematic run \(.*?\) holds ([0-9]+) MB resident"),)),
    ("10,000 kinematic robots (go_to_goal on odometry, 16-ray ring, 20 Hz) loaded from a file at "
     "≥ 1× real time on one core, peak RSS ≤ 2 GB (issue 28)",
     (Source(SCALE_CMD, SCALE, "RTF CPU", (("10000",),)),
      Source(SCALE_CMD, SCALE, "peak RSS MB", (("10000",),)))),
    ("kinematic ≥ 1.5× IR-SIM at N = 5 and ≥ 20× at N = 1000 (issue 28)",
     (Source(SCALE_CMD, SCALE, "kin / IR-SIM (CPU)", (("5",),)),
      Source(SCALE_CMD, SCALE, "kin / IR-SIM (CPU)", (("1000",),)))),
    ("cost per robot-second grows no faster than linearly, N = 5 → 100 (dynamic)",
     (Source(SCALE_CMD, SCALE, KMS, (("5",),), part=1),
      Source(SCALE_CMD, SCALE, KMS, (("100",),), part=1))),
    ("60 s video at 320×240 in ≤ 60 s wall; 640×480 in ≤ 120 s",
     (Source(VIDEO_CMD, VIDEO, "export wall s", (("tiny", "320x240"),)),
      Source(VIDEO_CMD, VIDEO, "export wall s", (("tiny", "640x480"),)))),
    ("PSO 2-D / 30 particles < 25 µs per iteration",
     (Source(PSO_CMD, PSO, "excluding fitness", OURS, pick="min"),
      Source(PSO_CMD, PSO, "excluding fitness", OURS, pick="max"))),
    ("PSO time ≤ 0.5 × pyswarms at 40 × 10-D",
     (Source(PSO_CMD, PSO, "ratio 10-D", OURS, pick="min"),
      Source(PSO_CMD, PSO, "ratio 10-D", OURS, pick="max"),
      Source(PSO_CMD, PSO, "ratio 30-D", OURS, pick="min"),
      Source(PSO_CMD, PSO, "ratio 30-D", OURS, pick="max"))),
    ("fuzzy: < 50 µs per single evaluation, ≥ 100× scikit-fuzzy",
     (Source(FUZZY_CMD, FUZZY, "lfbullet µs", (("single evaluation (scalar inputs)",),)),
      Source(FUZZY_CMD, FUZZY, "speed-up", (("single evaluation (scalar inputs)",),)),
      Source(FUZZY_CMD, FUZZY, "speed-up", (("batch of 2500 (µs per evaluation)",),)))),
    ("swarm stacks add ≤ 30 µs per robot-tick over go_to_goal",
     tuple(Source(SWARM_CMD, SWARM, "added µs", ((stack,),))
           for stack in ("laplacian_follower + swarm_leader",
                         "mataric_follower (PI) + swarm_leader", "flocking"))),
    ("route planner working memory ≤ 16 kB per tick",
     (Source(ROUTE_CMD, ROUTE, "peak kB/tick", tuple((v, "30") for v in ("opso", "gpso", "dpso")),
             pick="min"),
      Source(ROUTE_CMD, ROUTE, "peak kB/tick", tuple((v, "30") for v in ("opso", "gpso", "dpso")),
             pick="max"),
      _leaders("geodesic", "min"), _leaders("geodesic", "max"),
      _leaders("paper", "min"), _leaders("paper", "max"))),
    ("tuning: process pool (2 workers) reaches ≥ 0.85 of the speed-up its cores allow (CPU "
     "time; on 2 free cores, ≥ 1.7× serial evaluations/s)",
     tuple(Source(TUNING_CMD, TUNING, column, (("process pool, 2 workers",),))
           for column in ("of the speed-up its cores allow", "speed-up vs serial",
                          "CPU cores obtained"))),
)  # fmt: skip
"""Each row of the targets table (its first cell) and the sources of the numbers its second
cell opens with, in order; the cell's words after them may hold other numbers (N = 5, ...)."""


KINEMATIC_SPEED = "docs/kinematic.md"
SUMMARIES: tuple[tuple[str, str, str, Source], ...] = (
    ("kinematic.md: RTF at N = 1000", KINEMATIC_SPEED, r"1000 kinematic robots with 16-ray rings "
     r"run at ([0-9.]+)× real time", Source(SCALE_CMD, SCALE, "RTF CPU: kin / dyn / IR-SIM",
                                            (("1000",),))),
    ("kinematic.md: ms per robot-second at N = 1000", KINEMATIC_SPEED,
     r"× real time, ([0-9.]+) ms per robot-second", Source(SCALE_CMD, SCALE, KMS, (("1000",),))),
    ("kinematic.md: kinematic RTF at N = 100", KINEMATIC_SPEED,
     r"kinematic loop runs at ([0-9.]+)× real time", Source(SCALE_CMD, SCALE,
                                                           "RTF CPU: kin / dyn / IR-SIM",
                                                           (("100",),))),
    ("kinematic.md: dynamic RTF at N = 100", KINEMATIC_SPEED, r"the dynamic engine's ([0-9.]+)×",
     Source(SCALE_CMD, SCALE, "RTF CPU: kin / dyn / IR-SIM", (("100",),), part=1)),
    ("kinematic.md: IR-SIM RTF at N = 100", KINEMATIC_SPEED, r"IR-SIM's ([0-9.]+)×\.",
     Source(SCALE_CMD, SCALE, "RTF CPU: kin / dyn / IR-SIM", (("100",),), part=2)),
)  # fmt: skip
"""Figures in a doc's text that copy a BENCHMARKS.md cell: (name, doc, pattern, the cell)."""


FIDELITY = "## Kinematic vs dynamic fidelity"
FIDELITY_CMD = "python scripts/compare_engines.py --seeds 3 (BENCHMARKS.md's fidelity table)"
CALM = ("static_simple", "rectangular_room", "cluttered_1", "cluttered_2", "u_trap", "moving_3",
        "moving_4", "static_and_moving", "deep_u")  # fmt: skip
CALM_ROWS = tuple((world, "3 × 2") for world in CALM)


def _calm(column: int, part: int, pick: str) -> Source:
    return Source(FIDELITY_CMD, FIDELITY, column, CALM_ROWS, part=part, pick=pick)


KINEMATIC_ROW = (
    # docs/kinematic.md's first fidelity row summarises nine worlds of BENCHMARKS.md's table:
    # (its column, the number's part in the cell, the source)
    (2, 0, _calm(2, 0, "min")), (2, 1, _calm(2, 1, "min")), (2, 2, _calm(2, 2, "min")),
    (3, 0, _calm(3, 0, "max")), (3, 1, _calm(3, 1, "max")), (3, 2, _calm(3, 2, "max")),
    (4, 0, _calm(4, 0, "min")), (4, 1, _calm(4, 0, "max")), (4, 2, _calm(5, 0, "max")),
    (5, 0, _calm(7, 0, "max")), (6, 0, _calm(8, 0, "min")), (6, 1, _calm(8, 0, "max")),
)  # fmt: skip


def _kinematic_row_claims() -> tuple[Claim, ...]:
    key = (", ".join(CALM), "3 each")
    return tuple(
        Claim(
            f"summary: kinematic.md: nine calm worlds: column {column} number {part}",
            KINEMATIC_SPEED,
            cell_text(key, column, after="## How close it is to the dynamic engine"),
            source.command,
            source.value,
            tolerance=0.0,
            cheap=True,
            part=part,
        )
        for column, part, source in KINEMATIC_ROW
    )


def target_claims() -> tuple[Claim, ...]:
    summaries = tuple(
        Claim(
            f"summary: {name}",
            doc,
            pattern,
            source.command,
            source.value,
            tolerance=0.0,
            cheap=True,
        )  # fmt: skip
        for name, doc, pattern, source in SUMMARIES
    )
    return (
        summaries
        + _kinematic_row_claims()
        + tuple(
            Claim(
                f"targets: {target[:60]}: number {part}",
                BENCH,
                cell_text((target,), 1, after=TARGETS),
                source.command,
                source.value,
                tolerance=0.0,
                cheap=True,
                part=part,
            )
            for target, sources in TARGET_ROWS
            for part, source in enumerate(sources)
        )
    )
