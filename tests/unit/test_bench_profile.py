"""The profile suite's stage shares add up: the top-level stages and the rest make the whole
run, each "of which" stays within its stage, and every stage was found in the profile (a
renamed loop function would otherwise read as a 0 % share)."""

from __future__ import annotations

import pytest

from lfbullet.bench.profile import REST, STAGES, shares


def test_the_stage_shares_add_up_and_every_stage_is_found():
    got = shares(3, 0.5)
    top = [s.label for s in STAGES if not s.label.startswith("of which")]
    assert sum(got[label] for label in top) + got[REST] == pytest.approx(100.0)
    assert got["of which plan-view ray casting"] <= got["sensors"]
    assert got["of which the estimator"] <= got["agents"]
    assert all(got[s.label] > 0.0 for s in STAGES), got
    assert got[REST] >= 0.0
