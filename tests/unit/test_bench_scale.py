"""The scale benchmark's world (one robot group, loaded from a file) and its runs."""

from __future__ import annotations

import numpy as np
import pytest

from lfbullet.bench import scale


@pytest.mark.parametrize("n", [5, 10, 37])
def test_the_scale_world_is_a_grid_of_n_robots_in_the_arenas_corner(n):
    world = scale.scale_world(n, 1.0, "kinematic")
    xy = np.array([[r.pose.x, r.pose.y] for r in world.robots])
    assert len(xy) == n and len({r.name for r in world.robots}) == n
    half = 0.5 * world.arena.size[0]
    assert (xy > -half).all() and (xy < half - scale.MARGIN_M + 1e-9).all()  # far from the goal
    gap = np.hypot(*(xy[:, None] - xy[None]).transpose(2, 0, 1)) + np.eye(n)
    assert gap.min() == pytest.approx(scale.SPACING_M)  # neighbours on the 0.3 m grid
    assert xy.min(axis=0) == pytest.approx([-half + 0.3, -half + 0.3])


def test_a_large_run_loads_its_world_from_a_file_and_reports_its_memory():
    got = scale.large_run_in_child(20, 0.2)
    assert set(got) == {"load_s", "build_s", "rtf_wall", "rtf_cpu", "rss_mb"}
    assert got["rtf_cpu"] > 0.0 and 20.0 < got["rss_mb"] < 2048.0


def test_irsim_runs_the_same_robots_and_leaves_nothing_in_the_working_directory(
    tmp_path, monkeypatch
):
    pytest.importorskip("irsim")
    monkeypatch.chdir(tmp_path)
    wall, cpu = scale.irsim_rtf(4, 0.1)
    assert wall > 0.0 and cpu > 0.0
    assert list(tmp_path.iterdir()) == []  # its report.log went to a temporary directory
