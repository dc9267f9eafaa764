"""The cheap numbers the docs state re-run here and hold within their stated spread; every
claim (cheap or not) is still stated by its doc (scripts/check_doc_numbers.py re-runs the rest)."""

from __future__ import annotations

import pytest

from lfbullet.bench.claims import CLAIMS, check


@pytest.mark.parametrize("claim", CLAIMS, ids=lambda c: c.name)
def test_every_claim_is_still_stated_by_its_doc(claim):
    assert claim.stated() == claim.stated()  # raises when the doc no longer says it
    assert claim.command.split()[-1] and ("scripts/" in claim.command)


@pytest.mark.parametrize("claim", [c for c in CLAIMS if c.cheap], ids=lambda c: c.name)
def test_a_cheap_claim_reproduces_within_its_spread(claim):
    result = check(claim)
    assert result.ok, result.line()


def test_a_drifted_number_fails():
    claim = next(c for c in CLAIMS if c.cheap)
    assert not claim.holds(claim.stated(), claim.stated() + 2 * (claim.tolerance or 1.0))


def test_a_study_table_cell_is_found_by_its_row_and_header():
    from lfbullet.bench.claims_docs import table_value

    text = "\n".join(
        [
            "## Other",
            "| world | cost | opso |",
            "|---|---|---:|",
            "| u_trap | paper | 1/10 |",
            "",
            "## Leader success",
            "",
            "| world | cost | gpso | opso |",
            "|---|---|---:|---:|",
            "| u_trap | paper | 0/10 | 7/10, 1.07–1.10 (1.08) |",
        ]
    )
    assert table_value(text, "## Leader success", ("u_trap", "paper"), "opso") == 7.0
    with pytest.raises(ValueError):
        table_value(text, "## Leader success", ("deep_u", "paper"), "opso")


def test_a_cell_of_several_numbers_states_the_one_asked_for():
    from lfbullet.bench.claims_docs import cell_text
    from lfbullet.bench.doc_claim import Claim

    doc = "BENCHMARKS.md"
    claim = Claim(
        "kin",
        doc,
        cell_text(("dense_clutter", "10 × 3"), 2, after="## Kinematic vs dynamic fidelity"),
        "python scripts/compare_engines.py",
        lambda: 9.0,
        tolerance=0.0,
        part=1,
    )
    assert claim.stated() == 9.0  # "10 / 9 / 9": the kinematic count, not the first number


def test_the_tuning_study_writes_a_table_the_checker_reads():
    import numpy as np

    from lfbullet.bench.claims_docs import table_value
    from lfbullet.studies.pso_tuning import FIG5_HEADING, Comparison, comparison_markdown

    rows = [Comparison("formation", np.array([0.40, 0.41, 0.42]), np.array([0.43, 0.40, 0.45]))]
    text = comparison_markdown(rows)
    assert table_value(text, FIG5_HEADING, ("formation",), "hand-tuned") == 0.41
    assert table_value(text, FIG5_HEADING, ("formation",), "PSO-tuned") == pytest.approx(
        0.4267, abs=1e-4
    )
    assert table_value(text, FIG5_HEADING, ("formation",), "tuned − hand, paired") == pytest.approx(
        0.0167, abs=1e-4
    )
    assert table_value(text, FIG5_HEADING, ("formation",), "seeds better") == 2.0


def test_a_doc_table_is_compared_with_the_study_table_cell_by_cell():
    from lfbullet.bench.claims_docs import compare_tables

    doc = "\n".join(
        [
            "### Ours",
            "",
            "| | OPSO leader | DPSO leader |",
            "|---|---:|---:|",
            "| Time (s) | 29.06 (23.32) | 29.79 |",
            "| Success rate | 0.80 | 1.00 |",
        ]
    )
    study = "\n".join(
        [
            "## T",
            "",
            "| | OPSO leader | OPSO follower | DPSO leader |",
            "|---|---:|---:|---:|",
            "| Success rate | 0.80 | 0.80 | 0.90 |",
            "| Time (s) | 29.06 (23.32) | – | 29.79 (14.94) |",
        ]
    )
    compared, bad = compare_tables(doc, "### Ours", study, "## T")
    assert compared == 4
    assert [(m.row, m.column) for m in bad] == [
        ("Time (s)", "DPSO leader"),
        ("Success rate", "DPSO leader"),
    ]
    assert compare_tables(doc, "### Ours", study, "## T", tolerance=0.1)[1][0].row == "Time (s)"


def test_the_checker_reads_finished_study_folders_and_compares_tables(tmp_path, capsys):
    from tests.helpers import script_main

    main = script_main("check_doc_numbers")
    geodesic, paper = tmp_path / "geodesic", tmp_path / "paper"
    for folder, cost, count in (
        (geodesic, "geodesic", "10/10, 1.08–1.10"),
        (paper, "paper", "3/10"),
    ):
        folder.mkdir()
        (folder / "table.md").write_text(
            "## Leader success and path / A* shortest\n\n| world | cost | opso |\n|---|---|---:|\n"
            f"| u_trap | {cost} | {count} |\n",
            encoding="utf-8",
        )
    code = main(
        [
            "--only",
            "u_trap geodesic: opso",
            "u_trap paper: opso",
            "--from",
            str(geodesic),
            str(paper),
        ]
    )
    out = capsys.readouterr().out
    assert "u_trap geodesic: opso" in out and "u_trap paper: opso" in out
    assert code == (1 if "DRIFTED" in out else 0)
    assert "not re-run" in out.splitlines()[-1]
    doc = tmp_path / "doc.md"
    doc.write_text("### A\n\n| | x |\n|---|---:|\n| u_trap | 7 |\n", encoding="utf-8")
    study = tmp_path / "study.md"
    study.write_text("| | x |\n|---|---:|\n| u_trap | 7 |\n", encoding="utf-8")
    assert main(["--compare", str(doc), "### A", str(study)]) == 0
    assert main(["--compare", str(doc), "### B", str(study)]) == 2


def test_a_recurring_heading_is_named_by_the_heading_above_it():
    from lfbullet.bench.claims_docs import markdown_table

    block = "### moving\n| a |\n|---|\n| {} |\n"
    text = "## paper\n" + block.format(1) + "## geodesic\n" + block.format(2)
    assert markdown_table(text, "### moving")[1] == ["1"]
    assert markdown_table(text, "## geodesic >> ### moving")[1] == ["2"]
    with pytest.raises(ValueError):
        markdown_table(text, "## global >> ### moving")


def test_a_doc_cell_is_read_against_another_part_of_the_study_cell(tmp_path):
    from lfbullet.bench import claims_docs
    from lfbullet.bench.claims_studies import FIG5

    name = "tuning: Fig. 5: formation metric: tuned − hand, paired: seeds better"
    claim = next(c for c in CLAIMS if c.name == name)
    (tmp_path / "fig5.md").write_text(
        f"{FIG5.output_heading}\n\n| setup | seeds better |\n|---|---:|\n| formation | 7 of 10 |\n",
        encoding="utf-8",
    )
    claims_docs.FROM[:] = [tmp_path]
    try:
        assert claim.measure() == 7.0  # the doc's third number against the study's first
    finally:
        claims_docs.FROM.clear()


def test_a_summary_figure_is_read_from_the_table_it_names(tmp_path):
    from lfbullet.bench.claims_targets import Source

    doc = tmp_path / "doc.md"
    doc.write_text(
        "\n".join(
            [
                "## Loop",
                "",
                "| robots | other |",
                "|---:|---:|",
                "| 5 | 99 |",
                "",
                "text",
                "",
                "| robots | rtf | ms |",
                "|---:|---:|---:|",
                "| 5 | 24.5 | 1.0 / 2.0 |",
                "| 100 | 1.8 | 3.0 / 4.0 |",
            ]
        ),
        encoding="utf-8",
    )
    only = Source("python scripts/bench.py loop", "## Loop", "rtf", (("5",),), doc=str(doc))
    assert only.value() == 24.5
    assert Source("x", "## Loop", "ms", (), part=1, pick="max", doc=str(doc)).value() == 4.0
    assert Source("x", "## Loop", "rtf", (), pick="min", doc=str(doc)).value() == 1.8
    with pytest.raises(ValueError):  # two rows where the summary copies one
        Source("x", "## Loop", "rtf", (), doc=str(doc)).value()
    with pytest.raises(ValueError):
        Source("x", "## Loop", "rtf", (("50",),), doc=str(doc)).value()


def test_the_calm_seeds_are_those_where_all_three_leaders_reach_the_goal(tmp_path, monkeypatch):
    from lfbullet.bench import claims_docs
    from lfbullet.bench.claims_studies import calm_seeds

    header = ("world,seed,robot,leader,success_dynamic,success_kinematic,success_nudged,"
              "path_diff_kinematic_pct,path_diff_nudged_pct")  # fmt: skip
    rows = [
        "dense_clutter,0,0,True,True,True,True,2.0,-1.0",
        "dense_clutter,0,1,False,True,True,True,-4.0,3.0",
        "dense_clutter,1,0,True,True,False,True,50.0,50.0",  # kinematic leader failed
        "dense_clutter,1,1,False,True,True,True,50.0,50.0",
        *(f"dense_clutter,{s},0,True,False,False,False,0,0" for s in range(2, 10)),
        "moving_2,0,0,True,True,True,True,9.0,9.0",
    ]
    short = tmp_path / "three_seeds"  # a 3-seed run's dense_clutter is not the 10-seed table's
    short.mkdir()
    (short / "engines.csv").write_text("\n".join([header, *rows[:4]]) + "\n", encoding="utf-8")
    (tmp_path / "engines.csv").write_text("\n".join([header, *rows]) + "\n", encoding="utf-8")
    monkeypatch.setattr(claims_docs, "FROM", [short, tmp_path])
    assert calm_seeds("seeds") == 1.0
    assert calm_seeds("kin_abs") == 3.0 and calm_seeds("kin_bias") == -1.0
    assert calm_seeds("nudged_abs") == 2.0 and calm_seeds("nudged_bias") == 1.0


def test_a_recurring_column_header_is_compared_by_its_occurrence():
    from lfbullet.bench.claims_docs import compare_tables

    doc = "## T\n\n| world | mean abs | mean abs |\n|---|---:|---:|\n| a | 0.1 % | 0.5 % |\n"
    same = doc.replace("## T\n\n", "")
    assert compare_tables(doc, "## T", same, None) == (2, [])
    swapped = same.replace("0.1 % | 0.5 %", "0.5 % | 0.1 %")
    compared, bad = compare_tables(doc, "## T", swapped, None)
    assert compared == 2 and len(bad) == 2
