"""Every kind of figure keeps its text on the canvas: topdown.png, line plots, side-by-side panels.

Labels are chosen long on purpose (long robot names, a long description, many series, a long
title): a figure that runs out of room must wrap, shrink or widen, never cut a word off.
"""

from __future__ import annotations

import numpy as np
import pytest

from lfbullet.render import style
from lfbullet.render.panels import side_by_side
from lfbullet.render.plots import Series, line_plot
from lfbullet.render.topdown import topdown
from lfbullet.simulation.recorder import Contact, Trajectory
from lfbullet.world import parse_world

NAMES = ["leader", "follower_left_wing", "follower_right_wing", "scout_with_a_long_name", "f4"]


def _world(n: int, arena: float) -> str:
    robots = "\n".join(
        f"  - {{name: {NAMES[i]}, role: {'leader' if i == 0 else 'wanderer'}, "
        f"pose: [{-0.3 + 0.15 * i:.2f}, -0.3, 0.0]}}"
        for i in range(n)
    )
    return f"""
name: a_world_with_a_rather_long_name_for_its_title
description: {"a description long enough to run past the right edge of any picture " * 2}
sim: {{duration_s: 1.0, stop: duration}}
arena: {{size: [{arena}, {arena}]}}
goal: {{position: [0.3, 0.3]}}
obstacles:
  - shape: cylinder
    radius: 0.03
    motion: {{waypoints: [[-0.2, 0.2], [0.2, 0.2]], speed_mps: 0.05}}
robots:
{robots}
agents:
  leader: {{stack: go_to_goal}}
  wanderer: {{stack: braitenberg}}
"""


def _trajectory(n: int) -> Trajectory:
    t = np.linspace(0.0, 1.0, 21)
    pose = np.zeros((len(t), n, 3))
    pose[:, :, 0] = np.linspace(-0.3, 0.2, len(t))[:, None]
    pose[:, :, 1] = np.linspace(-0.3, 0.1, n)[None, :]
    estimate = pose + 0.01
    moving = np.column_stack([np.linspace(-0.2, 0.2, len(t)), np.full(len(t), 0.2)])[:, None]
    return Trajectory(
        t=t,
        pose=pose,
        estimate=estimate,
        wheels=np.zeros((len(t), n, 2)),
        modes=[["go"] * n for _ in t],
        moving=moving,
        contacts=(Contact(t=0.5, robot=0, kind="robot", other=1, xy=(0.0, 0.0)),),
    )


@pytest.mark.parametrize("n, arena", [(2, 1.0), (5, 1.0), (5, 4.0)])
def test_topdown_text_stays_on_the_canvas(n, arena):
    world = parse_world(_world(n, arena), "<figure test>")
    with style.clipped_text() as clipped:
        image = topdown(world, _trajectory(n), long_side_px=500)
    assert clipped == []
    assert image.ndim == 3


def test_line_plot_text_stays_on_the_canvas_and_the_legend_off_the_curves():
    x = np.linspace(0.0, 10.0, 50)
    series = [Series(f"controller number {k} with a long label", x, x * k) for k in range(6)]
    with style.clipped_text() as clipped:
        image = line_plot(
            series,
            title="A title that is much too long for a small figure of four hundred pixels",
            xlabel="time since the start of the run [s]",
            ylabel="y",
            size=(400, 300),
        )
    assert clipped == []
    # The highest curve ends in the axes' top-right corner; a legend there would cover it.
    top_right = image[50:60, 0:400].astype(int)
    color = np.array(style.robot_color(5))
    assert (np.abs(top_right - color).max(axis=2) < 30).any()


def test_panel_captions_stay_on_the_canvas():
    panels = [np.zeros((60, 80, 3), np.uint8) for _ in range(3)]
    with style.clipped_text() as clipped:
        side_by_side(
            panels, ["OPSO with a long caption", "GPSO", "DPSO"], title="a long title " * 4
        )
    assert clipped == []


def test_the_recorder_sees_clipped_text():
    with style.clipped_text() as clipped:
        style.text(np.zeros((20, 40, 3), np.uint8), "far too long for this", (0, 15))
    assert clipped == ["far too long for this"]


def test_table1_draws_its_95_intervals_as_error_bars_not_legend_series(tmp_path, monkeypatch):
    import lfbullet.render.plots as plots
    from lfbullet.studies.swarm import _table1_png

    drawn: list = []
    monkeypatch.setattr(plots, "save_plot", lambda path, series, **kw: drawn.extend(series))
    rows = [
        {"world": f"swarm/{family}_n{n}", "variant": "leader 0.060 m/s", "mean": 0.3, "ci95": 0.05}
        for family in ("test_obstacles", "corridor")
        for n in (3, 5, 7)
    ]
    _table1_png(tmp_path / "table1.png", rows)
    labels = [s.label for s in drawn]
    assert labels == ["test_obstacles, leader 0.060 m/s", "corridor, leader 0.060 m/s", "paper"]
    for s in drawn[:2]:  # each family's bounds are its own whiskers
        np.testing.assert_allclose(s.low, 0.25)
        np.testing.assert_allclose(s.high, 0.35)
    assert not np.allclose(drawn[0].x, drawn[1].x)  # set apart so the bars do not overlap
