"""The follower study's bookkeeping: what a contact counts as, which runs it makes, and the
table's sums and baseline verdicts."""

from __future__ import annotations

import pytest

from lfbullet.studies.followers import NONE, OWN, table, tasks_for, touched
from lfbullet.system.files import bundled_worlds
from lfbullet.world import load_world
from tests.helpers import script_main

WORLDS = bundled_worlds()


def test_contacts_count_by_what_was_touched():
    world = load_world(WORLDS["dense_clutter"])  # leader, f1, f2
    assert touched(world, 1, "obstacle", 3) == "static"
    assert touched(world, 1, "wall", -1) == "static"
    assert touched(world, 2, "moving_obstacle", 0) == "mover"
    assert touched(world, 1, "robot", 0) == "leader"
    assert touched(world, 1, "robot", 2) == "follower"
    assert touched(world, 0, "robot", 2) == "follower"


def test_route_worlds_run_each_variant_once_and_other_worlds_once():
    worlds = {n: WORLDS[n] for n in ("moving_1", "li_chen_2005")}
    own_planner = load_world(WORLDS["moving_1"]).agents["leader"].params.planner
    tasks = tasks_for(worlds, 2, (OWN, own_planner, "opso"), (OWN, "paper"))
    route = {(t.planner, t.cost) for t in tasks if t.world.endswith("moving_1.yaml")}
    assert route == {(own_planner, "geodesic"), (own_planner, "paper")} | {
        ("opso", "geodesic"),
        ("opso", "paper"),
    }
    assert sum(t.world.endswith("moving_1.yaml") for t in tasks) == 2 * len(route)
    other = [t for t in tasks if t.world.endswith("li_chen_2005.yaml")]
    assert [(t.planner, t.cost, t.seed) for t in other] == [(NONE, NONE, 0), (NONE, NONE, 1)]


def _row(seed, robot, role, error, mover=0, static=0, success=True):
    counts = {"static": static, "mover": mover, "leader": 0, "follower": 0, "robot": 0}
    return {
        "world": "w",
        "planner": "dpso",
        "cost": "geodesic",
        "seed": seed,
        "robot": robot,
        "role": role,
        "team_success": success,
        **{f"contacts_{k}": v for k, v in counts.items()},
        "formation_error_mean_m": error,
    }


def test_table_sums_follower_contacts_only_and_judges_the_error_against_the_baseline():
    rows = [
        _row(0, "leader", "leader", "", mover=5, static=1),
        _row(0, "f1", "follower", 0.02, mover=1),
        _row(1, "leader", "leader", "", success=False),
        _row(1, "f1", "follower", 0.04, mover=2),
    ]
    line = next(x for x in table(rows).splitlines() if x.startswith("| w |"))
    cells = [c.strip() for c in line.strip("|").split("|")]
    assert cells[3:11] == ["2", "0.50", "0", "3", "0", "0", "0", "0.0300"]
    near = [_row(0, "f1", "follower", 0.027)]  # +11 %: inside the +20 % bound
    far = [_row(0, "f1", "follower", 0.02)]  # +50 %
    assert table(rows, near).splitlines()[-1].endswith("| +11% | yes |")
    assert table(rows, far).splitlines()[-1].endswith("| +50% | NO |")


def test_unknown_world_or_planner_is_a_usage_error(tmp_path, capsys):
    main = script_main("study_followers")
    assert main(["--worlds", "moving_1,swarm_crossing", "--out", str(tmp_path)]) == 2
    assert "swarm_crossing has no formation follower" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:
        main(["--planners", "pso2", "--out", str(tmp_path)])
    assert exc.value.code == 2
    assert "unknown planner 'pso2'" in capsys.readouterr().err
    assert not any(tmp_path.iterdir())
