"""Study result tables copied into docs/tuning.md, docs/kinematic.md and BENCHMARKS.md, as
claims (lfbullet/bench/claims.py): each doc cell against the same cell of the markdown table the
study writes (``fig5.md`` of scripts/study_pso_tuning.py, the ``.md`` beside the CSV of
scripts/compare_engines.py). The studies take minutes to an hour, so these run only from
``scripts/check_doc_numbers.py`` (``--only tuning:`` / ``--only engines:``; ``--from DIR``
reads a finished run's folder instead of re-running it).

Spreads: the studies are deterministic per seed, so a re-run on the same code gives the same
table; the tolerances allow the last printed digit, one run in a count, and (chaotic
dense_clutter, where any change to the code moves single runs) a wider path margin.
"""

from __future__ import annotations

from functools import partial

import numpy as np

from lfbullet.bench.claims_docs import DocTable, table_claims
from lfbullet.bench.doc_claim import Claim
from lfbullet.studies.pso_tuning import FIG5_HEADING

TUNING_COLUMNS = ("", "hand-tuned", "PSO-tuned", "tuned − hand, paired")
STUDY_COLUMNS = ("hand-tuned", "PSO-tuned", "tuned − hand, paired")


def _tuning(name: str, first: str, setups: tuple[str, ...], extra: tuple[str, ...]) -> DocTable:
    return DocTable(
        f"tuning: {name}",
        "docs/tuning.md",
        "## Measured",
        (first, *TUNING_COLUMNS[1:]),
        ("scripts/study_pso_tuning.py", "--setups", *setups, *extra, "--seeds", "10")
        + ("--workers", "2"),
        "fig5.md",
        FIG5_HEADING,
        tolerance=0.0002,
    )


AVOIDANCE = _tuning("avoidance", "", ("avoidance",), ())
FIG5 = _tuning("Fig. 5", "", ("formation", "flocking"), ("--particles", "6", "--iterations", "2"))
FLOCKING_AVOIDANCE = _tuning(
    "flocking + avoidance",
    "",
    ("flocking_avoidance",),
    ("--particles", "8", "--iterations", "3"),
)


def _tuning_claims() -> list[Claim]:
    rows = (
        (AVOIDANCE, "Floreano–Mondada fitness", "avoidance", 0.002, True),
        (FIG5, "formation metric", "formation", 0.0002, True),
        (FIG5, "flocking metric", "flocking", 0.0002, False),
        (FLOCKING_AVOIDANCE, "flocking × Floreano–Mondada", "flocking_avoidance", 0.0002, True),
    )
    claims = []
    for table, row, setup, tolerance, counted in rows:
        for column in STUDY_COLUMNS:
            for part, what in ((0, ": mean"), (1, ": 95 % half-width")):
                claims.append(
                    table.claim(
                        (row,),
                        TUNING_COLUMNS.index(column),
                        part,
                        study_key=(setup,),
                        study_column=column,
                        tolerance=tolerance,
                        what=what,
                    )
                )
        if counted:  # "(9 of 10 seeds better)" in the difference's cell
            claims.append(
                table.claim(
                    (row,),
                    3,
                    2,
                    study_key=(setup,),
                    study_column="seeds better",
                    tolerance=1.0,
                    what=": seeds better",
                    study_part=0,
                )
            )
    return claims


ENGINE_COLUMNS = ("world", "runs × robots", "leader at goal dyn / kin / nudged",
                  "collisions dyn / kin / nudged", "path kin vs dyn: mean ± 95 %", "mean abs",
                  "path nudged vs dyn: mean ± 95 %", "mean abs", "dyn seed-to-seed sd",
                  "agree")  # fmt: skip
ENGINES_3 = DocTable(
    "engines: 3 seeds",
    "BENCHMARKS.md",
    "## Kinematic vs dynamic fidelity",
    ENGINE_COLUMNS,
    ("scripts/compare_engines.py", "--seeds", "3", "--workers", "2"),
    "engines.md",
    None,
    tolerance=0.5,
    out_name="engines.csv",
)
ENGINES_10 = DocTable(
    "engines: 10 seeds",
    "BENCHMARKS.md",
    "## Kinematic vs dynamic fidelity",
    ENGINE_COLUMNS,
    ("scripts/compare_engines.py", "--seeds", "10", "--worlds", "dense_clutter,moving_2")
    + ("--workers", "2"),
    "engines.md",
    None,
    tolerance=0.5,
    out_name="engines.csv",
)
ENGINE_WORLDS = ("static_simple", "rectangular_room", "cluttered_1", "cluttered_2", "u_trap",
                 "moving_1", "moving_2", "moving_3", "moving_4", "static_and_moving",
                 "dense_clutter", "deep_u")  # fmt: skip
KINEMATIC_COLUMNS = ("world", "seeds", "leader at goal dyn / kin / nudged",
                     "collisions dyn / kin / nudged", "path kin vs dyn: bias, mean abs",
                     "nudged vs dyn: mean abs", "dyn seed-to-seed sd", "agree")  # fmt: skip


def _engine_row(table: DocTable, key: tuple[str, str], paths: float) -> list[Claim]:
    """A BENCHMARKS.md fidelity row: the kinematic and nudged leader successes and collision
    counts (±1 run), the path differences' mean abs and the seed-to-seed sd (±``paths`` %)."""
    return [
        table.claim(key, 2, 1, tolerance=1.0, what=": kin"),
        table.claim(key, 2, 2, tolerance=1.0, what=": nudged"),
        table.claim(key, 3, 1, tolerance=1.0, what=": kin"),
        table.claim(key, 4, 0, tolerance=paths, what=": mean"),
        table.claim(key, 5, 0, tolerance=paths, what=" kin"),
        table.claim(key, 7, 0, tolerance=paths, what=" nudged"),
        table.claim(key, 8, 0, tolerance=paths),
    ]


def _engine_claims() -> list[Claim]:
    claims = []
    for world in ENGINE_WORLDS:
        robots = "3" if world == "dense_clutter" else "2"
        claims += _engine_row(ENGINES_3, (world, f"3 × {robots}"), 5.0 if robots == "3" else 0.5)
    claims += _engine_row(ENGINES_10, ("dense_clutter", "10 × 3"), 5.0)
    claims += _engine_row(ENGINES_10, ("moving_2", "10 × 2"), 0.5)
    for world, seeds, table, robots in (
        ("moving_1", "3", ENGINES_3, "2"),
        ("moving_2", "10", ENGINES_10, "2"),
        ("dense_clutter", "10", ENGINES_10, "3"),
    ):
        doc = DocTable(
            table.name.replace("engines:", "engines (kinematic.md):"),
            "docs/kinematic.md",
            "## How close it is to the dynamic engine",
            KINEMATIC_COLUMNS,
            table.command,
            table.output,
            None,
            tolerance=5.0 if robots == "3" else 0.5,
            out_name=table.out_name,
        )
        study = (world, f"{seeds} × {robots}")
        claims += [
            doc.claim((world, seeds), 2, 1, study, tolerance=1.0, what=": kin"),
            doc.claim((world, seeds), 4, 2, study, 5, what=": mean abs", study_part=0),
            doc.claim((world, seeds), 5, 0, study, study_column=7),
        ]
    return claims


def calm_seeds(which: str, world: str = "dense_clutter") -> float:
    """From the 10-seed fidelity run's engines.csv (one row per world, seed and robot): over the
    seeds where all three runs' leaders reach the goal, their count ("seeds"), the mean |d| of
    the kinematic and nudged paths ("kin_abs", "nudged_abs") and the mean d ("kin_bias",
    "nudged_bias"), in %."""
    import csv
    import io

    from lfbullet.bench.claims_docs import study_outputs

    texts = study_outputs(ENGINES_10.command, ENGINES_10.out_name, ENGINES_10.out_name)
    runs = [[r for r in csv.DictReader(io.StringIO(t)) if r["world"] == world] for t in texts]
    # --from: the first folder whose run has the world at 10 seeds
    rows = next((run for run in runs if len({r["seed"] for r in run}) == 10), None)
    if rows is None:
        raise ValueError(f"engines.csv: no {world} rows at 10 seeds")
    calm = {
        r["seed"]
        for r in rows
        if r["leader"] == "True"
        and all(r[f"success_{k}"] == "True" for k in ("dynamic", "kinematic", "nudged"))
    }
    kept = [r for r in rows if r["seed"] in calm]
    if which == "seeds":
        return float(len(calm))
    kind, stat = which.split("_")
    d = np.array([float(r[f"path_diff_{'nudged' if kind == 'nudged' else 'kinematic'}_pct"])
                  for r in kept])  # fmt: skip
    return float(np.abs(d).mean() if stat == "abs" else d.mean())


def _calm_claims() -> list[Claim]:
    command = "python " + " ".join(ENGINES_10.command)
    texts = (
        ("BENCHMARKS.md", "seeds", r"Over the (\d+) of 10 dense_clutter seeds where all three"),
        ("BENCHMARKS.md", "kin_abs", r"from the dynamic ones by ([0-9.]+) % on average \(bias"),
        ("BENCHMARKS.md", "kin_bias", r"on average \(bias ([−-][0-9.]+) %\) and the nudged"),
        ("BENCHMARKS.md", "nudged_abs", r"nudged dynamic paths by ([0-9.]+) % \(bias"),
        ("BENCHMARKS.md", "nudged_bias", r"paths by [0-9.]+ % \(bias ([−-][0-9.]+) %"),
        ("docs/kinematic.md", "seeds", r"On the (\d+) seeds where all three runs reach the goal"),
        ("docs/kinematic.md", "kin_abs", r"the kinematic paths are ([0-9.]+) % from the dynamic"),
        ("docs/kinematic.md", "nudged_abs", r"the nudged dynamic paths ([0-9.]+) % \(both read"),
    )  # fmt: skip
    return [
        Claim(
            f"engines: dense_clutter calm seeds: {which.replace('_', ' ')} ({doc})",
            doc,
            pattern,
            command,
            partial(calm_seeds, which),
            tolerance=1.0 if which == "seeds" else 0.05,
            part=0,  # reads "−1.1" (a typographic minus)
        )
        for doc, which, pattern in texts
    ]


HYBRID = "docs/hybrid.md"
SWEEP = DocTable(
    "hybrid sweep: 10 seeds",
    HYBRID,
    "## The fault sweep (issue 26): 10 seeds, kinematic engine",
    (),
    ("scripts/study_hybrid.py", "--sweep", "--seeds", "10", "--ablation-seeds", "10")
    + ("--engine", "kinematic", "--workers", "2"),
    "sweep_table.md",
    None,
    tolerance=0.05,
)
UNSEEN = DocTable(
    "hybrid unseen: 1 seed",
    HYBRID,
    "## Unseen faults and an unseen scene (issue 26's check)",
    (),
    ("scripts/study_hybrid.py", "--sweep", "--unseen", "--seeds", "1", "--variants", "hybrid")
    + ("--engine", "kinematic", "--workers", "2"),
    "unseen_table.md",
    None,
    tolerance=0.05,
)


def _hybrid_claims() -> list[Claim]:
    """Every number of docs/hybrid.md's two study tables (the fault sweep and the unseen
    check), keyed by (scenario, variant), read from the doc as main has it: the study is
    deterministic per seed, so each number is held to its printed precision (±0.05: a count, a
    percentage or a 0.1 s time moves past it when a run changes)."""
    return [claim for table in (SWEEP, UNSEEN) for claim in table_claims(table, keys=2)]


def study_claims() -> tuple[Claim, ...]:
    return (*_tuning_claims(), *_engine_claims(), *_calm_claims(), *_hybrid_claims())
