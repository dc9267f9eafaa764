"""The hybrid formation's parts: offset-point law, saturated repulsion, team view, online PSO."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from lfbullet.agents.messages import TeamMessage
from lfbullet.agents.team_radio import TeamRadio
from lfbullet.agents.team_state import TeamParams
from lfbullet.control.offset_point import heading, offset_point_rates, slot_target
from lfbullet.core.types import Message, Pose2D, Twist
from lfbullet.planning.potential import (
    PotentialParams,
    repulsion_from_points,
    saturated_magnitude,
    with_vortex,
)
from tests.hybrid_agent import hybrid_agent


def test_offset_point_error_decays_exponentially_at_the_gains():
    """Feedback linearisation: the steered point obeys ė = −diag(a1, a2) e exactly."""
    a1, a2, d, dt = 0.8, 1.6, 0.03, 1e-4
    xy, yaw = np.array([0.0, 0.0]), 0.3
    target = np.array([0.2, -0.1])
    e0 = target - (xy + d * heading(np.array(yaw)))
    for _ in range(int(1.0 / dt)):
        v, omega = offset_point_rates(xy, yaw, target, np.zeros(2), a1, a2, d)
        xy = xy + dt * v * heading(np.array(yaw))
        yaw += dt * omega
    error = target - (xy + d * heading(np.array(yaw)))
    np.testing.assert_allclose(error, e0 * np.exp(-np.array([a1, a2])), rtol=2e-3)


def test_follower_on_its_slot_moves_with_the_leader():
    leader_xy, leader_yaw, offset, d = np.array([1.0, 2.0]), 0.5, np.array([-0.2, 0.15]), 0.03
    target, velocity = slot_target(leader_xy, leader_yaw, 0.07, 0.0, offset, d)
    follower_xy = target - d * heading(np.array(leader_yaw))
    v, omega = offset_point_rates(follower_xy, leader_yaw, target, velocity, 1.0, 1.0, d)
    assert float(v) == pytest.approx(0.07) and float(omega) == pytest.approx(0.0, abs=1e-12)
    # Turning leader: the slot point moves at v_L e + ω_L J (d e + R o) (finite difference).
    dt = 1e-6
    later = leader_xy + 0.07 * dt * heading(np.array(leader_yaw))
    moved, _ = slot_target(later, leader_yaw + 0.4 * dt, 0.07, 0.4, offset, d)
    start, velocity = slot_target(leader_xy, leader_yaw, 0.07, 0.4, offset, d)
    np.testing.assert_allclose((moved - start) / dt, velocity, rtol=1e-5)


def test_saturated_repulsion_is_the_piecewise_law():
    p = PotentialParams(repulsion_gain=0.5, influence_m=0.2, min_distance_m=0.05)
    got = saturated_magnitude(np.array([0.01, 0.05, 0.1, 0.2, 0.3]), p)
    expected = [0.5 * (20 - 5), 0.5 * (20 - 5), 0.5 * (10 - 5), 0.0, 0.0]
    np.testing.assert_allclose(got, expected)
    force, gap = repulsion_from_points(np.array([[0.0, 0.0]]), np.array([[0.0, 0.15]]), 0.05, p)
    np.testing.assert_allclose(force[0], [0.0, -0.5 * (10 - 5)])  # straight away from it
    assert gap[0] == pytest.approx(0.1)


def test_vortex_broadcasts_row_by_row():
    rng = np.random.default_rng(0)
    push, toward = rng.normal(size=(6, 2)), rng.normal(size=(6, 2))
    rows = np.array([with_vortex(p, t, 0.6) for p, t in zip(push, toward, strict=True)])
    np.testing.assert_allclose(with_vortex(push, toward, 0.6), rows)


def _message(
    sender: str, t: float, xy, v: float = 0.07, slot=(0.0, 0.0), leader=None, failed=()
) -> Message:
    pose, twist = Pose2D(xy[0], xy[1], 0.0), Twist(v, 0.0)
    return Message(sender, t, TeamMessage(pose, twist, slot, 0.07, leader, tuple(failed)))


def _view(name: str = "b", **params) -> TeamRadio:
    return TeamRadio(name, (2.0, 0.0), TeamParams(**params), 0.05, 2.0, 2.5, 0.1)


def test_the_robot_nearest_the_goal_is_elected_by_every_robot():
    poses = {"a": (1.0, 0.5), "b": (0.5, 0.0), "c": (1.0, -0.5)}  # a and c tie: a wins on name
    leaders = set()
    for name in poses:
        view = _view(name)
        view.broadcast(Pose2D(*poses[name], 0.0), Twist(0.0, 0.0), (0.0, 0.0), 0.07)
        view.hear(tuple(_message(n, 0.05, xy) for n, xy in poses.items() if n != name), 0.1)
        view.update(0.1)
        leaders.add(view.leader)
    assert leaders == {"a"}


@pytest.mark.parametrize("failure", ["silent", "stalled"])
def test_a_failed_leader_is_replaced_by_a_virtual_leader_then_by_an_election(failure):
    view = _view("b", timeout_s=0.5, stall_s=0.75, virtual_s=2.0)
    view.broadcast(Pose2D(0.0, 0.3, 0.0), Twist(0.0, 0.0), (-0.2, 0.3), 0.07)
    t, dt = 0.0, 0.05
    leader_x = 1.0
    detected = None
    while t < 6.0:
        t = round(t + dt, 10)
        inbox = [_message("c", t - dt, (0.5, -0.3), v=0.0, slot=(-0.2, -0.3))]
        if t < 2.0 or failure == "stalled":
            leader_x += 0.07 * dt if t < 2.0 else 0.0  # stalled: commanded, not moving
            inbox.append(_message("a", t - dt, (leader_x, 0.0)))
            last_sent = t - dt
        view.hear(tuple(inbox), t)
        view.update(t)
        if view.virtual is not None and detected is None:
            detected = t
            start = view.virtual
    assert detected is not None
    assert detected - 2.0 <= (0.55 if failure == "silent" else 0.8) + 1e-9
    # Silent: carried on from its last message at its radioed speed; stalled: where it stopped.
    carried = 0.07 * (detected - last_sent) if failure == "silent" else 0.0
    assert start.x == pytest.approx(leader_x + carried, abs=1e-6)
    # The nearest live robot after virtual_s; a stays failed. c never claims in this inbox, so
    # b (the smaller live name) claims itself after timeout_s (bully).
    assert any(e == "elected c" for _, e in view.events)
    assert view.leader == "b"
    assert view.mates["a"].failed


def test_a_leader_the_team_counts_failed_stands_down():
    view = _view("a")
    view.broadcast(Pose2D(1.0, 0.0, 0.0), Twist(0.07, 0.0), (0.0, 0.0), 0.07)
    view.hear((_message("b", 0.05, (0.5, 0.0)),), 0.1)
    view.update(0.1)
    assert view.leader == "a"
    view.hear((_message("b", 0.1, (0.5, 0.0), leader="b", failed=["a"]),), 0.15)
    view.update(0.15)
    assert view.leader == "b"


def test_shape_error_ignores_rigid_motion_and_measures_a_displaced_robot():
    from lfbullet.studies.hybrid_metrics import shape_error

    slots = np.array([[0.0, 0.0], [-0.2, 0.15], [-0.2, -0.15], [-0.4, 0.0]])
    c, s = math.cos(1.1), math.sin(1.1)
    placed = slots @ np.array([[c, s], [-s, c]]) + np.array([3.0, -1.0])
    working = np.ones((2, 4), dtype=bool)
    moved = placed.copy()
    moved[3] += [0.0, 0.1]
    xy = np.stack([placed, moved])
    error = shape_error(xy, slots, working)
    assert error[0] == pytest.approx(0.0, abs=1e-12)
    # Against the best fit (which itself moves by the displacement) the RMS is bounded by it.
    assert 0.0 < error[1] < 0.1 / 2.0
    # A robot that no longer works does not count.
    assert shape_error(xy[1:], slots, np.array([[True, True, True, False]]))[0] == pytest.approx(
        0.0, abs=1e-12
    )


def test_recovery_time_is_when_the_error_is_back_and_stays():
    from lfbullet.studies.hybrid_metrics import recovery_time

    dt = 0.05
    t = np.arange(0.0, 40.0, dt)
    error = np.full_like(t, 0.06)
    error[(t >= 20.0) & (t < 26.0)] = 0.2  # disturbed for 6 s after a fault at 20 s
    recovery, before = recovery_time(t, error, 20.0, dt)
    assert before == pytest.approx(0.06)
    assert 6.0 < recovery <= 7.0  # plus part of the 1 s mean's memory
    error[t >= 26.0] = 0.2  # never recovers
    assert recovery_time(t, error, 20.0, dt)[0] == math.inf


def _trace(dt: float = 0.05) -> tuple[np.ndarray, np.ndarray]:
    """A fault-free run's formation error: 1 cm in the open start, 6 cm among the obstacles
    from 10 s to 30 s (peaks of 7 cm), 1 cm after."""
    t = np.arange(0.0, 50.0, dt)
    error = np.full_like(t, 0.01)
    among = (t >= 10.0) & (t < 30.0)
    error[among] = 0.06 + 0.01 * np.sin(t[among])
    return t, error


def test_recovery_of_a_fault_that_changes_nothing_is_immediate():
    """Wherever the fault falls — in the open start, just before the obstacles, among them —
    the trace of a team that lost nothing is recovered at once. The old measure (1.5 × the mean
    from 5 s on, or half the fault time) said "never" for a fault at 8 s: the error among the
    obstacles is 6 × that of the open start."""
    from lfbullet.studies.hybrid_metrics import recovery_time

    dt = 0.05
    t, error = _trace(dt)
    for fault in (2.0, 5.0, 8.0, 10.0, 17.3, 29.0, 35.0):
        recovery, band = recovery_time(t, error, fault, dt)
        assert recovery == 0.0, fault
        assert band >= 0.05
    # The fixed tolerance is what covers a fault in the open: without it, not back in 10 s.
    assert recovery_time(t, error, 8.0, dt, floor_m=0.0)[0] > 10.0


def test_recovery_band_is_the_one_held_just_before_the_fault():
    from lfbullet.studies.hybrid_metrics import recovery_time

    dt = 0.05
    t, error = _trace(dt)
    hit = (t >= 20.0) & (t < 24.0)
    error[hit] = 0.3  # a fault among the obstacles at 20 s costs 4 s
    recovery, band = recovery_time(t, error, 20.0, dt)
    assert band == pytest.approx(0.07, abs=0.002)  # the obstacles' band, not the open start
    assert 4.0 < recovery <= 5.0
    # A dip under the threshold that does not last hold_s is not a recovery.
    error[(t >= 21.0) & (t < 22.0)] = 0.05
    assert recovery_time(t, error, 20.0, dt)[0] == pytest.approx(recovery)
    # Back, but only to twice the band: never recovered.
    error[t >= 24.0] = 0.16
    assert recovery_time(t, error, 20.0, dt)[0] == math.inf


def test_recovery_counts_a_consequence_that_shows_seconds_after_the_fault():
    """A leader stopping at 5 s: the followers keep their shape on the virtual leader for a
    while, and only once the new leader is elected is one of them wedged (7 s after the fault,
    for 5 s). Judged by "back under the threshold and stays there 5 s" it would be recovered
    at 0 s; it is recovered when that excursion ends, 12 s (more than 10 s) after the fault."""
    from lfbullet.studies.hybrid_metrics import recovery_time

    dt = 0.05
    t, error = _trace(dt)
    error[(t >= 12.0) & (t < 17.0)] = 0.25
    recovery, band = recovery_time(t, error, 5.0, dt)
    assert band == pytest.approx(0.05)
    assert 11.0 < recovery <= 13.0


def test_study_table_round_trips_through_its_csv(tmp_path):
    from lfbullet.results.document import write_csv
    from lfbullet.studies.hybrid import COLUMNS, load_rows, table

    base = {c: 0 for c in COLUMNS if c.startswith("collisions_")}
    rows = [
        base
        | {
            "world": "hybrid_formation_leader_failure",
            "variant": "hybrid",
            "seed": s,
            "success": ok,
            "time_s": 50.0 + s,
            "path_length_m": 3.0,
            "path_ratio": 1.25,
            "formation_error_m": 0.1,
            "fitness": 1000.0 + s,
            "pso_iterations": 0,
            "wall_s": 1.0,
            "virtual_delay_s": 0.8,
            "recovery_s": recovery,
            "formation_error_before_m": 0.05,
            "max_mode_changes": 4,
            "leader_settle_s": 0.05,
            "scenario": "x",
        }
        for s, (ok, recovery) in enumerate([(True, 2.0), (False, math.inf)])
    ]
    write_csv(tmp_path / "runs.csv", COLUMNS, ([r[c] for c in COLUMNS] for r in rows))
    loaded = load_rows(tmp_path / "runs.csv")
    assert loaded == rows
    text = table(loaded)
    assert "| paper (Fig. 3) |" in text
    line = next(x for x in text.splitlines() if "| hybrid_formation_leader_failure | hybrid |" in x)
    assert "| 2 | 50 |" in line and "1/2 within 10 s" in line  # success % and recoveries


def _tick(
    views: dict[str, TeamRadio],
    poses: dict[str, tuple[float, float]],
    t: float,
    dt: float,
    radio: bool = True,
) -> None:
    """One tick of a team of views: each broadcasts, then hears the others' last broadcasts."""
    sent = {}
    for name, view in views.items():
        sent[name] = view.broadcast(Pose2D(*poses[name], 0.0), Twist(0.07, 0.0), (0.0, 0.0), 0.07)
    for name, view in views.items():
        inbox = tuple(Message(n, t, m) for n, m in sent.items() if n != name) if radio else ()
        view.hear(inbox, t + dt)
        view.update(t + dt)


def _team_views(**params) -> dict[str, TeamRadio]:
    return {n: TeamRadio(n, (2.0, 0.0), TeamParams(**params), 0.05, 2.0, 2.5, 0.1) for n in "abc"}


def test_a_blackout_of_everyone_leaves_one_leader_and_two_mode_changes():
    """Everyone deaf for 2 s (longer than timeout_s and virtual_s): followers keep the virtual
    leader while they hear nobody (no robot claims the lead), the leader keeps leading, and
    when the radio is back all follow the leader they had (before: every robot counted every
    mate failed for good, elected itself, and the team cycled virtual / lead)."""
    views = _team_views(virtual_s=1.0)
    poses = {"a": (1.0, 0.0), "b": (0.8, 0.2), "c": (0.8, -0.2)}
    t, dt = 0.0, 0.05
    roles: list[tuple[str | None, ...]] = []
    while t < 6.0:
        _tick(views, poses, t, dt, radio=not 2.0 <= t < 4.0)
        t = round(t + dt, 10)
        roles.append(tuple(v.leader if v.virtual is None else "virtual" for v in views.values()))
        poses = {n: (x + 0.07 * dt, y) for n, (x, y) in poses.items()}
    assert roles[-1] == ("a", "a", "a")
    for i, name in enumerate(views):
        changes = sum(1 for k in range(1, len(roles)) if roles[k][i] != roles[k - 1][i])
        assert changes <= (1 if name == "a" else 3)  # None → a (→ virtual → a)
    assert all(r[1] != "b" and r[2] != "c" for r in roles)  # nobody claimed during the outage


def test_rival_leaders_settle_on_the_smaller_name_on_the_first_tick_they_hear_each_other():
    """a deaf for a while (b took over), then heard again: b stands down for a (bully rule)
    and c follows a, one tick after the radio is back."""
    views = _team_views(virtual_s=0.5)
    poses = {"a": (1.0, 0.0), "b": (0.9, 0.2), "c": (0.8, -0.2)}
    t, dt = 0.0, 0.05
    for _ in range(10):
        _tick(views, poses, t, dt)
        t = round(t + dt, 10)
        poses = {n: (x + 0.07 * dt, y) for n, (x, y) in poses.items()}
    views["a"].mates.clear()  # a is cut off: the others stop hearing it
    cut = {n: v for n, v in views.items() if n != "a"}
    for _ in range(40):
        _tick(cut, poses, t, dt)
        t = round(t + dt, 10)
        poses = {n: (x + 0.07 * dt, y) for n, (x, y) in poses.items()}
    assert views["b"].leader == "b" and views["c"].leader == "b"
    _tick(views, poses, t, dt)  # everyone hears everyone again
    t = round(t + dt, 10)
    _tick(views, poses, t, dt)
    assert [v.leader for v in views.values()] == ["a", "a", "a"]


def test_silence_is_not_taken_for_a_stall_and_a_heard_mate_counts_again():
    view = _view("b", timeout_s=0.5, stall_s=0.75)
    view.broadcast(Pose2D(0.0, 0.3, 0.0), Twist(0.0, 0.0), (-0.2, 0.3), 0.07)
    view.hear((_message("a", 0.0, (1.0, 0.0)),), 0.05)
    view.update(0.05)
    view.hear((), 2.0)
    view.update(2.0)  # silent 2 s while commanding motion: failed, not stalled
    assert view.mates["a"].failed and not view.mates["a"].stalled
    view.hear((_message("a", 2.0, (1.2, 0.0)),), 2.05)
    view.update(2.05)
    assert not view.mates["a"].failed


def _follower():
    return hybrid_agent()


def test_a_slot_on_a_stalled_mates_body_is_shifted_off_it_and_a_held_follower_goes_round():
    agent = _follower()
    body = np.array([0.3, 0.0])
    agent.detour.bodies = body[None]  # a stalled mate radioing this position
    pose = Pose2D(0.0, 0.0, 0.0)
    target, _ = agent.detour.follower_target(pose, body + [0.01, 0.0], np.zeros(2), 0.0)
    d, r = agent.params.law.d_m, agent.context.geometry.body_radius_m
    assert np.hypot(*(target - body)) >= 2 * r + d - 1e-9  # off the body
    assert agent.detour._round is not None  # and, the shifted slot being behind it, going round it
    agent.detour._round = None
    # Held still short of that target for stuck_s: a waypoint beside the body, not behind it.
    t = 0.0
    while t < agent.params.stuck_s + 0.1:
        t = round(t + 0.05, 10)
        waypoint, velocity = agent.detour.follower_target(pose, body + [0.2, 0.0], np.zeros(2), t)
    assert agent.detour._detour is not None
    assert abs(waypoint[1]) >= 2 * r + d  # beside the body
    assert not np.any(velocity)


def test_settle_time_is_from_the_radio_back_to_one_leader_for_good():
    from lfbullet.studies.hybrid import settle_time

    t = np.arange(0.0, 5.0, 0.5)
    leaders = np.array([1, 1, 0, 0, 2, 1, 2, 1, 1, 1])
    assert settle_time(t, leaders, 1.0) == pytest.approx(2.5)  # one for good from 3.5 s
    assert settle_time(t, np.ones(10, dtype=int), 1.0) == 0.0
    assert settle_time(t, np.r_[np.ones(9, dtype=int), 2], 1.0) == math.inf


def test_the_unseen_check_draws_other_faults_than_the_sweep_and_its_scene_loads():
    from lfbullet.studies.hybrid_sweep import (
        SWEEP_BLACKOUT_S,
        SWEEP_FAILURE_S,
        UNSEEN_SCENE,
        sweep_scenarios,
        unseen_scenarios,
    )
    from lfbullet.world import parse_world

    plan = unseen_scenarios()
    assert plan == unseen_scenarios()  # a fixed generator seed: the same check every time
    names = [n for n, _ in plan]
    assert len(set(names)) == len(names) and not set(names) & {n for n, _ in sweep_scenarios()}
    blackouts = [f.end_s - f.start_s for _, fs in plan for f in fs if f.kind == "radio_blackout"]
    assert blackouts and not any(
        min(abs(b - s) for s in SWEEP_BLACKOUT_S) < 1e-6 for b in blackouts
    )
    failures = [f.start_s for _, fs in plan for f in fs if f.kind == "motor_failure"]
    assert not set(failures) & set(SWEEP_FAILURE_S)
    # A follower failing while the team follows its virtual leader (within 3 s of the leader).
    assert any({f.robot for f in fs if f.kind == "motor_failure"} == {"r1", "r3"} for _, fs in plan)
    scene = parse_world(UNSEEN_SCENE, "UNSEEN_SCENE")
    assert [r.name for r in scene.robots] == ["r1", "r2", "r3", "r4"]


def test_sweep_table_pools_each_kind_of_fault_and_everything():
    from lfbullet.studies.hybrid_sweep import sweep_table

    def row(scenario: str, variant: str, recovery: float) -> dict:
        return {
            "scenario": scenario,
            "variant": variant,
            "success": True,
            "time_s": 40.0,
            "path_ratio": 1.2,
            "collisions_robot": 0,
            "collisions_obstacle": 0,
            "collisions_wall": 0,
            "collisions_moving_obstacle": 0,
            "recovery_s": recovery,
            "leader_settle_s": math.nan,
            "max_mode_changes": 3,
        }

    rows = [
        row("leader motors stop at 5 s", "hybrid", 12.0),
        row("leader motors stop at 10 s", "hybrid", 2.0),
        row("blackout of all, 0.5 s", "hybrid", 0.0),
        row("blackout of all, 1 s", "paper_only", math.inf),
    ]
    lines = sweep_table(rows).splitlines()
    pooled = next(x for x in lines if x.startswith("| **all: leader motors stop** | hybrid |"))
    assert "| 1/2 |" in pooled
    assert any(x.startswith("| **all** | hybrid | 3 |") and "| 2/3 |" in x for x in lines)
    blackouts = next(x for x in lines if x.startswith("| **all: blackout of all** | paper_only"))
    assert "| 0/1 |" in blackouts


def test_a_leader_held_short_of_the_goal_leads_and_only_at_the_goal_is_at_goal(monkeypatch):
    """A leader whose command is (0, 0) short of the goal (the barrier holds it, or it stands
    on a waypoint round a stalled body) still leads: its mode flickered lead / at_goal, 41
    mode changes in a sweep run (leader stopping at 10 s, seed 0)."""
    from lfbullet.core.types import EncoderReading, Observation

    agent = _follower()  # alone: it elects itself
    monkeypatch.setattr(agent, "_lead", lambda pose, t: Twist(0.0, 0.0))
    enc = EncoderReading(0, 0, 1000)
    modes = [
        agent.tick(Observation(t=0.05 * k, dt=0.05, name="r3", role="member", encoders=enc)).mode
        for k in range(1, 10)
    ]
    assert modes[-1] == "lead"
    agent.context = dataclasses.replace(agent.context, goal=(0.04, 0.0))  # now at the goal
    out = agent.tick(Observation(t=0.5, dt=0.05, name="r3", role="member", encoders=enc))
    assert out.mode == "at_goal"


@pytest.mark.parametrize("back_s", [3.0, 6.0])  # a blackout shorter and longer than virtual_s
def test_a_leader_failing_inside_a_blackout_of_everyone_is_replaced_within_a_second(back_s):
    """Everyone deaf from 1 s; the leader a's motors stop at 1.5 s (it keeps commanding).
    a finds from its own pose that it stalled and says so in its heartbeat; when the radio is
    back nobody follows a, and the followers — on the virtual leader through the outage —
    elect at once instead of starting virtual_s over: one working leader within 1 s of the
    radio returning, for good (before: they followed a, found it stalled 0.75 s later, went
    virtual for 3 s more; 0/2 in the unseen check)."""
    views = _team_views()
    poses = {"a": (1.0, 0.0), "b": (0.8, 0.2), "c": (0.8, -0.2)}
    t, dt = 0.0, 0.05
    leaders: list[tuple[str, ...]] = []
    while t < back_s + 3.0:
        radio = not 1.0 <= t < back_s
        sent = {}
        for name, view in views.items():
            pose = Pose2D(*poses[name], 0.0)
            sent[name] = view.broadcast(pose, Twist(0.07, 0.0), (0.0, 0.0), 0.07, t)
        for name, view in views.items():
            inbox = tuple(Message(n, t, m) for n, m in sent.items() if n != name) if radio else ()
            view.hear(inbox, t + dt)
            view.update(t + dt)
        t = round(t + dt, 10)
        leading = tuple(n for n, v in views.items() if v.leader == n and v.virtual is None)
        leaders.append(leading)
        moving = {n: (x + 0.07 * dt, y) for n, (x, y) in poses.items()}
        poses = moving if t < 1.5 else {**moving, "a": poses["a"]}
    assert views["a"].own_stalled
    first = int(round((back_s + 1.0) / dt))  # 1 s after the radio is back
    working = [tuple(n for n in row if n != "a") for row in leaders[first - 1 :]]
    assert all(len(row) == 1 for row in working) and len(set(working)) == 1
    assert all("a" not in row for row in leaders[int(round(2.5 / dt)) :])


def test_a_stalled_body_across_the_way_is_gone_round_the_short_way_unless_blocked():
    """Before it is held: the way from the follower's point to its slot passes the stalled
    body, so it steers to a point on the circle round the body on the slot's side — or on the
    other side when the ring sees an obstacle in that arc (before: it ran into the body, was
    held stuck_s, and its orbit picked the side by the ring alone, often away from its slot,
    ending on the wrong side of the formation)."""
    agent = _follower()
    d = agent.params.law.d_m
    body = np.array([0.3, 0.0])
    agent.detour.bodies = body[None]
    pose = Pose2D(-d, 0.0, 0.0)  # offset point at the origin
    way, velocity = agent.detour.follower_target(pose, np.array([0.6, 0.05]), np.ones(2), 0.0)
    assert way[1] > 0.0 and not np.any(velocity)  # the slot's side (north)
    assert agent.detour.follower_target(pose, np.array([0.0, 0.5]), np.ones(2), 0.05)[0][1] == 0.5
    agent = _follower()
    agent.detour.bodies = body[None]
    agent.detour.points = np.array([[0.3, 0.17], [0.25, 0.17], [0.35, 0.17]])  # a wall just north
    way, _ = agent.detour.follower_target(pose, np.array([0.6, 0.05]), np.ones(2), 0.0)
    assert way[1] < 0.0


def test_a_new_leader_waits_for_a_follower_off_its_slot():
    """Just after taking over, a leader with a follower 0.4 m off its slot stands (turning
    only); once reform_s is over it drives on (wait_gain alone slows it)."""
    from lfbullet.agents.team_state import Mate

    agent = _follower()
    agent.team.leader = "r3"
    far = Pose2D(-0.2, 0.4, 0.0)  # its slot is 0.2 m behind r3
    agent.team.mates["r4"] = Mate(far, Twist(0.0, 0.0), (-0.4, 0.0), 0.08, 0.9, (-0.2, 0.4), 0.9)
    agent.team.took_over_t = 0.5
    assert agent._lead(Pose2D(0.0, 0.0, 0.0), 1.0).v == 0.0
    agent.team.took_over_t = 1.0 - agent.params.reform_s - 0.1
    assert agent._lead(Pose2D(0.0, 0.0, 0.0), 1.0).v > 0.0


@pytest.mark.parametrize("hold_s", [8.0, 0.0])
def test_in_an_outage_of_everyone_the_reference_stands_until_the_radio_is_back(hold_s):
    """Everyone deaf 2–5 s: the followers' virtual leader stands where the leader was when it
    went silent and the leader counts itself held, so the team takes up the plan in shape
    (before, and with hold_s 0 as in the paper, the virtual leader drove the leader's plan
    blind while the real leader went round obstacles: 10 of 140 sweep runs not back in 10 s)."""
    views = _team_views(hold_s=hold_s)
    poses = {"a": (1.0, 0.0), "b": (0.8, 0.2), "c": (0.8, -0.2)}
    t, dt = 0.0, 0.05
    virtual_x: list[float] = []
    held: list[bool] = []
    while t < 6.0:
        _tick(views, poses, t, dt, radio=not 2.0 <= t < 5.0)
        t = round(t + dt, 10)
        if views["b"].virtual is not None:
            virtual_x.append(views["b"].virtual.x)
        held.append(views["a"].holding(t))
        poses = {n: (x + 0.07 * dt, y) for n, (x, y) in poses.items()}
    assert len(virtual_x) > 40  # on the virtual leader through the outage
    moved = virtual_x[-1] - virtual_x[0]
    if hold_s:
        assert moved == 0.0 and all(held[int(2.6 / dt) : int(4.9 / dt)])
    else:
        assert moved > 0.1 and not any(held)
    assert not held[-1] and [v.leader for v in views.values()] == ["a", "a", "a"]


def test_a_leader_stands_for_a_silent_follower_but_not_for_a_silent_old_leader():
    view = _view("b", hold_s=2.0)
    view.broadcast(Pose2D(1.0, 0.0, 0.0), Twist(0.07, 0.0), (0.0, 0.0), 0.07)
    view.leader = "b"
    view._started = True
    view.hear((_message("a", 0.0, (0.5, 0.0), leader="a"),), 0.05)
    view.hear((_message("c", 0.0, (0.5, 0.2), leader="b"),), 0.05)
    for t in (1.0, 2.4, 2.6):
        view.update(t)
        assert view.holding(t) == (0.5 < t < 2.5)  # c silent from 0.5 s, for hold_s


def test_a_follower_held_on_its_orbit_gives_it_up_and_goes_round_the_other_way():
    """Held still beside a stalled body for stuck_s going the short way to its slot, the
    follower orbits the body the other way; held still on that orbit for stuck_s more (the
    barrier keeps it out of a gap between the body and a box), it gives the orbit up and goes
    round the short way after all (before: it stood on the blocked orbit for detour_s, 6 s,
    and took the same way again — leader stopping at 30 s, 4 of 10 seeds not back in 10 s)."""
    agent = _follower()
    p = agent.params
    d, r = p.law.d_m, agent.context.geometry.body_radius_m
    body = np.array([0.3, 0.0])
    agent.detour.bodies = body[None]
    point = body + [0.0, 2.0 * r + d + p.barrier.margin_m + 0.03]
    pose = Pose2D(point[0] - d, point[1], 0.0)  # offset point north of the body, never moving
    sides = []
    t = 0.0
    while t < 2.0 * p.stuck_s + 0.5:
        t = round(t + 0.05, 10)
        agent.detour.follower_target(pose, np.array([0.8, 0.0]), np.zeros(2), t)
        orbit = agent.detour._orbit
        sides.append((t, orbit[1] if orbit is not None else 0.0))
    first = [s for t_, s in sides if p.stuck_s < t_ < 2.0 * p.stuck_s - 0.1]
    last = [s for t_, s in sides if t_ > 2.0 * p.stuck_s + 0.2]
    assert set(first) == {1.0}  # counter-clockwise: away from the short way (east) it was held
    assert set(last) == {-1.0}


def test_a_leader_stopping_while_it_stands_for_an_outage_is_replaced_within_a_second():
    """Everyone deaf 1–3 s; the leader a stands for the outage (commands nothing) and its
    motors stop at 1.5 s, which it can only find when it drives again after the radio is
    back. The followers, back on a from the outage, find it stalled 0.75 s later and elect at
    once, as after an outage, instead of a virtual_s on the virtual leader (3.85 s to one
    working leader in the runs before; the issue asks 1 s)."""
    views = _team_views()
    poses = {"a": (1.0, 0.0), "b": (0.8, 0.2), "c": (0.8, -0.2)}
    t, dt = 0.0, 0.05
    leaders: list[tuple[str, ...]] = []
    while t < 7.0:
        radio = not 1.0 <= t < 3.0
        sent = {}
        for name, view in views.items():
            still = view.holding(t) if view.leader == name else False
            twist = Twist(0.0 if still else 0.07, 0.0)
            sent[name] = view.broadcast(Pose2D(*poses[name], 0.0), twist, (0.0, 0.0), 0.07, t)
        for name, view in views.items():
            inbox = tuple(Message(n, t, m) for n, m in sent.items() if n != name) if radio else ()
            view.hear(inbox, t + dt)
            view.update(t + dt)
        t = round(t + dt, 10)
        leaders.append(tuple(n for n, v in views.items() if v.leader == n and v.virtual is None))
        moving = {n: (x + 0.07 * dt, y) for n, (x, y) in poses.items()}
        poses = moving if t < 1.5 else {**moving, "a": poses["a"]}
    assert views["a"].own_stalled
    working = [tuple(n for n in row if n != "a") for row in leaders[int(round(4.0 / dt)) - 1 :]]
    assert all(len(row) == 1 for row in working) and len(set(working)) == 1
