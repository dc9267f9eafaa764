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
