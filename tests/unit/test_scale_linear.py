"""Nothing quadratic outside the loop (issue 28): load-time overlap check, clearances, results
and trajectory.csv linear in N, each against the all-pairs computation it replaces; the YAML
guard and the load-time estimate at large N (issue 25, items 2 and 11)."""

from __future__ import annotations

import csv
import io

import numpy as np
import pytest

from lfbullet.metrics import mission
from lfbullet.results.document import trajectory_csv
from lfbullet.simulation.loop import Simulation
from lfbullet.simulation.recorder import Contact, ModeLog, Trajectory
from lfbullet.world import WorldError, parse_world
from lfbullet.world.checks import first_overlap
from lfbullet.world.safe_yaml import MAX_ALIAS_NODES, parse_yaml


def _brute_overlap(xy: np.ndarray, min_gap: float):
    gap = np.hypot(*(xy[:, None, :] - xy[None, :, :]).transpose(2, 0, 1))
    close = np.argwhere(np.triu(gap < min_gap, k=1))
    if not close.size:
        return None
    i, j = (int(v) for v in close[np.lexsort((close[:, 0], close[:, 1]))[0]])
    return i, j, float(gap[i, j])


@pytest.mark.parametrize("seed", range(6))
def test_overlap_check_finds_the_pair_the_all_pairs_test_finds(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 400))
    xy = rng.uniform(-1.0, 1.0, (n, 2)) * rng.uniform(0.2, 3.0)
    xy[rng.integers(n)] = xy[rng.integers(n)]  # sometimes two at the same place
    assert first_overlap(xy, 0.074) == _brute_overlap(xy, 0.074)


def test_a_10000_robot_world_loads_and_an_overlap_is_named():
    rows = [
        f"  - {{name: r{k}, role: solo, pose: [{0.1 * (k % 100) - 5:.2f}, "
        f"{0.1 * (k // 100) - 5:.2f}, 0.0]}}"
        for k in range(10_000)
    ]
    head = (
        "name: big\nsim: {engine: kinematic, duration_s: 1}\narena: {size: [11, 11]}\n"
        "goal: {position: [5, 5]}\nagents: {solo: {stack: go_to_goal, estimator: odometry}}\n"
        "robots:\n"
    )
    world = parse_world(head + "\n".join(rows) + "\n", "<big>")  # > 100,000 YAML nodes
    assert len(world.robots) == 10_000
    rows[7345] = "  - {name: r7345, role: solo, pose: [-4.3, 0.0, 0.0]}"  # r7345 on r5007
    with pytest.raises(WorldError, match=r"robots\[7345\].pose: overlaps robots\[5007\]"):
        parse_world(head + "\n".join(rows) + "\n", "<big>")


def test_yaml_guard_takes_large_plain_files_and_refuses_alias_expansion():
    plain = "".join(f"- [{k}, {k}]\n" for k in range(40_000))  # 120,001 nodes, no alias
    assert len(parse_yaml(plain)) == 40_000
    small = "".join(f"- [{k}, {k}]\n" for k in range(400))  # the pure parser's path too
    assert len(parse_yaml(small)) == 400
    # Aliases that add more than MAX_ALIAS_NODES to a small file: refused however it is built.
    block = "a: &a [" + ", ".join(["x"] * 1000) + "]\n"
    copies = MAX_ALIAS_NODES // 1000 + 5
    bomb = block + "b: [" + ", ".join(["*a"] * copies) + "]\n"
    with pytest.raises(WorldError, match="alias bomb"):
        parse_yaml(bomb)
    # The same aliases in a file that writes more than they add are plain reuse.
    written = "c:\n" + "".join(f"  - [{k}, {k}]\n" for k in range(60_000))
    assert len(parse_yaml(bomb + written)["b"]) == copies


def _swarm_text(n: int, side: float, extra: str = "") -> str:
    cols = int(np.ceil(np.sqrt(n)))
    rows = "\n".join(
        f"  - {{name: r{k}, role: solo, pose: [{0.1 * (k % cols) - 0.5 * side + 0.2:.2f}, "
        f"{0.1 * (k // cols) - 0.5 * side + 0.2:.2f}, 0.0]}}"
        for k in range(n)
    )
    return (
        "name: pairs\nsim: {engine: kinematic, duration_s: 10}\n"
        f"arena: {{size: [{side}, {side}]}}\n"
        "goal: {position: [0, 0]}\nagents: {solo: {stack: go_to_goal, estimator: odometry}}\n"
        f"robots:\n{rows}\n{extra}"
    )


def test_estimate_refuses_range_and_bearing_that_everyone_hears():
    text = _swarm_text(5000, 10.0, "sensors: {solo: {range_bearing: {range_m: 20.0}}}\n")
    with pytest.raises(WorldError, match=r"sensors.solo.range_bearing: .*range-and-bearing"):
        parse_world(text, "<rb>")
    parse_world(_swarm_text(5000, 10.0), "<no rb>")  # the same swarm without it loads


def test_estimate_counts_radio_messages_of_broadcasting_stacks():
    from lfbullet.world.estimate import estimate

    world = parse_world(_swarm_text(50, 6.0), "<quiet>")
    assert not [c for c in estimate(world) if c.field == "radio.range_m"]
    text = _swarm_text(50, 6.0).replace(
        "stack: go_to_goal, estimator: odometry", "stack: step_probe"
    )
    text = text.replace("goal: {position: [0, 0]}\n", "")
    loud = [c for c in estimate(parse_world(text, "<loud>")) if c.field == "radio.range_m"]
    assert loud and loud[0].bytes > 0 and loud[0].seconds > 0


OBSTACLE_WORLD = """\
name: linear
sim: {engine: kinematic, duration_s: 3}
arena: {size: [2.0, 2.0]}
goal: {position: [0.8, 0.0]}
obstacles:
  - {shape: cylinder, center: [0.2, 0.05], radius: 0.1}
  - {shape: box, center: [0.0, 0.6], size: [0.3, 0.1]}
  - shape: cylinder
    radius: 0.05
    motion: {waypoints: [[-0.5, -0.6], [0.5, -0.6]], speed_mps: 0.1}
robots:
  - {name: a, role: solo, pose: [-0.7, 0.0, 0.0]}
  - {name: b, role: solo, pose: [-0.7, 0.2, 0.0]}
  - {name: c, role: solo, pose: [-0.6, -0.2, 0.0]}
  - {name: d, role: wanderer, pose: [0.5, 0.5, 1.0]}
  - {name: e, role: wanderer, pose: [0.4, -0.4, 2.0]}
agents: {solo: {stack: go_to_goal, estimator: odometry}}
"""


@pytest.fixture(scope="module", params=["off", "on"])
def obstacle_run(request):
    text = OBSTACLE_WORLD + f"render: {{rays: '{request.param}'}}\n"
    with Simulation(parse_world(text, "<linear>")) as sim:
        return sim.run()


def test_all_robot_metrics_equal_the_per_robot_ones(obstacle_run):
    world, traj = obstacle_run.world, obstacle_run.trajectory
    every = mission.all_robot_metrics(world, traj)
    assert every == [mission.robot_metrics(world, traj, i) for i in range(len(world.robots))]


def _brute_nearest(pose: np.ndarray) -> np.ndarray:
    n = pose.shape[1]
    out = np.full(n, np.inf)
    for i in range(n):
        for j in range(n):
            if i != j:
                gap = np.hypot(*(pose[:, i, :2] - pose[:, j, :2]).T) - mission.EPUCK.body_radius_m
                out[i] = np.min([out[i], np.min(gap)])
    return out


def _traj(pose: np.ndarray) -> Trajectory:
    t, n = pose.shape[:2]
    return Trajectory(
        t=np.arange(t) * 0.05,
        pose=pose,
        estimate=np.full((t, n, 3), np.nan),
        wheels=np.zeros((t, n, 2)),
        modes=ModeLog(np.zeros((t, n), dtype=np.int32), ["m"]),
        moving=np.zeros((t, 0, 2)),
        contacts=(Contact(0.0, 0, "robot", 1, (0.0, 0.0)),),
    )


def test_nearest_robot_gaps_equal_the_all_pairs_minimum_bit_for_bit():
    rng = np.random.default_rng(3)
    pose = rng.uniform(-1.0, 1.0, (30, 60, 3))
    assert np.array_equal(mission.nearest_robot_gaps(_traj(pose), ticks=7), _brute_nearest(pose))
    pose[11, 5, 0] = np.nan  # a non-finite tick poisons every robot's minimum, as before
    assert np.isnan(mission.nearest_robot_gaps(_traj(pose))).all()
    assert mission.nearest_robot_gaps(_traj(pose[:, :1])).tolist() == [np.inf]


def _reference_csv(result) -> str:
    """trajectory.csv as the csv module writes it cell by cell (the format's definition)."""
    traj = result.trajectory
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(
        [
            "t",
            "robot",
            "x",
            "y",
            "yaw",
            "est_x",
            "est_y",
            "est_yaw",
            "wheel_left",
            "wheel_right",
            "mode",
            *(["ring_m"] if traj.ring is not None else []),
        ]
    )
    for k, t in enumerate(traj.t):
        for i, robot in enumerate(result.world.robots):
            values = np.concatenate([traj.pose[k, i], traj.estimate[k, i], traj.wheels[k, i]])
            cells = ["" if np.isnan(v) else f"{v:.6f}" for v in values]
            ring = (
                []
                if traj.ring is None
                else [" ".join(f"{r:.4f}" for r in traj.ring[k, i][~np.isnan(traj.ring[k, i])])]
            )
            writer.writerow([f"{t:.4f}", robot.name, *cells, traj.modes[k][i], *ring])
    return buffer.getvalue()


def test_trajectory_csv_in_chunks_is_what_the_csv_module_writes(obstacle_run):
    # braitenberg wanderers keep no estimate (empty cells) beside go_to_goal's
    assert trajectory_csv(obstacle_run) == _reference_csv(obstacle_run)
