"""The engine comparison's verdict: the kinematic engine is held to the dynamic engine's own
spread under a nudge, and to run-by-run agreement where a nudge changes nothing."""

from __future__ import annotations

import pytest

from lfbullet.studies.engine_fidelity import PATH_AGREEMENT_PCT, RUNS, per_world


def _rows(world: str, paths: list[tuple[float, float, float]], collisions=(0, 0, 0)):
    """A leader's rows, one per seed: (dynamic, kinematic, nudged) path lengths."""
    rows = []
    for seed, (d, k, n) in enumerate(paths):
        row = {"world": world, "seed": seed, "robot": 0, "leader": True}
        for kind, path, hits in zip(RUNS, (d, k, n), collisions, strict=True):
            row |= {f"success_{kind}": True, f"collisions_{kind}": hits, f"path_{kind}_m": path}
        for kind, path in (("kinematic", k), ("nudged", n)):
            row[f"path_diff_{kind}_pct"] = 100.0 * (path / d - 1.0)
        rows.append(row)
    return rows


def test_a_world_a_nudge_does_not_change_needs_paths_within_the_target():
    close = 1.0 + 0.5 * PATH_AGREEMENT_PCT / 100
    far = 1.0 + 2.0 * PATH_AGREEMENT_PCT / 100
    (ok,) = per_world(_rows("a", [(2.0, 2.0 * close, 2.0)] * 2))
    (bad,) = per_world(_rows("b", [(2.0, 2.0 * far, 2.0)] * 2))
    assert ok["agree"] and ok["spread_nudged_pct"] == 0.0
    assert not bad["agree"]
    assert bad["spread_kinematic_pct"] == pytest.approx(2.0 * PATH_AGREEMENT_PCT)


def test_a_chaotic_world_is_judged_against_the_nudged_runs_spread():
    """The nudged dynamic run moves 20 % on one seed: a kinematic run as far off agrees, one
    that moves twice as far on both seeds does not."""
    chaotic = [(2.0, 2.4, 2.4), (3.0, 3.0, 3.0)]
    wild = [(2.0, 2.4, 2.4), (3.0, 3.6, 3.0)]
    (ok,) = per_world(_rows("c", chaotic))
    (bad,) = per_world(_rows("d", wild))
    assert ok["agree"] and ok["bias_kinematic_pct"] == pytest.approx(10.0)
    assert not bad["agree"]


def test_collisions_the_nudge_does_not_change_must_match():
    (same,) = per_world(_rows("e", [(2.0, 2.0, 2.0)], collisions=(1, 1, 1)))
    (extra,) = per_world(_rows("f", [(2.0, 2.0, 2.0)], collisions=(0, 1, 0)))
    (both,) = per_world(_rows("g", [(2.0, 2.0, 2.0)], collisions=(0, 1, 1)))
    assert same["agree"] and both["agree"]
    assert not extra["agree"]
