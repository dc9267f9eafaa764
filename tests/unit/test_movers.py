"""Moving-obstacle tracking on synthetic ring scans and the velocity-obstacle speed choice."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lfbullet.core.types import Pose2D, RangeScan
from lfbullet.perception.movers import MoverParams, MoverTracker
from lfbullet.planning.velocity_obstacle import Motion, Surroundings, choose_motion

RAYS = np.linspace(-math.pi, math.pi, 16, endpoint=False)
ORIGIN, RANGE = 0.037, 0.3


def disc_scan(pose: Pose2D, centre: tuple[float, float], radius: float) -> RangeScan:
    """Exact ring ranges (from the shell) to one disc, from ``pose``."""
    heading = RAYS + pose.yaw
    d = np.column_stack([np.cos(heading), np.sin(heading)])
    o = np.array([pose.x, pose.y]) + ORIGIN * d
    rel = o - np.asarray(centre)
    b = (rel * d).sum(axis=1)
    c = (rel * rel).sum(axis=1) - radius * radius
    disc = b * b - c
    t = -b - np.sqrt(np.maximum(disc, 0.0))
    hits = (disc > 0) & (t > 0) & (t < RANGE)
    return RangeScan(RAYS, np.where(hits, t, RANGE), hits, RANGE, ORIGIN)


@pytest.mark.parametrize(
    ("velocity", "start"), [((0.0, 0.05), (0.15, -0.05)), ((-0.03, 0.03), (0.2, -0.08))]
)
def test_tracker_estimates_a_crossing_robots_velocity_while_driving(velocity, start):
    tracker = MoverTracker(MoverParams())
    start = np.array(start)  # it ends 8-10 cm from the observer's centre
    for k in range(40):  # 2 s at 20 Hz while the observer drives forward at 3 cm/s
        t = 0.05 * k
        pose = Pose2D(0.03 * t, 0.0, 0.0)
        tracker.update(pose, disc_scan(pose, tuple(start + np.multiply(velocity, t)), 0.037), t)
    positions, velocities = tracker.movers(t)
    assert len(velocities) == 1
    assert velocities[0] == pytest.approx(velocity, abs=0.012)
    assert positions[0] == pytest.approx(start + np.multiply(velocity, t), abs=0.03)


def test_a_static_disc_passed_by_is_not_a_mover():
    tracker = MoverTracker(MoverParams())
    for k in range(40):
        t = 0.05 * k
        pose = Pose2D(0.06 * t - 0.05, 0.0, 0.0)  # drives past a post 0.12 m to the side
        tracker.update(pose, disc_scan(pose, (0.0, 0.12), 0.04), t)
    positions, _ = tracker.movers(t)
    assert len(positions) == 0


@pytest.mark.parametrize(
    ("wobble", "start", "velocity"),
    [(2.0, (0.1, -0.12), (0.0, 0.05)), (0.5, (0.12, -0.1), (-0.02, 0.05))],
)
def test_a_turning_observer_keeps_a_close_movers_velocity(wobble, start, velocity):
    # A robot turning back and forth sees a close mover by one ray, then two, in turn: the
    # two centre estimates differ by up to a few cm, which is no motion. (Taking the jump
    # out by shifting the history made the velocity race to 0.1-0.2 m/s: the track was
    # dropped as an artefact right next to the robot.)
    tracker = MoverTracker(MoverParams())
    for k in range(60):  # 3 s at 20 Hz, heading swinging ±wobble rad at 1.5 Hz
        t = 0.05 * k
        pose = Pose2D(0.0, 0.0, wobble * math.sin(3.0 * math.pi * t))
        centre = np.asarray(start) + np.multiply(velocity, t)
        tracker.update(pose, disc_scan(pose, tuple(centre), 0.037), t)
        if t >= 1.0:
            _, velocities = tracker.movers(t)
            assert len(velocities) == 1
            assert velocities[0] == pytest.approx(velocity, abs=0.02)


def test_a_mover_hidden_by_a_team_mate_stays_avoided_with_its_velocity():
    # Hits within a team mate's disc are taken out of the scan before tracking, so a mover
    # brushing past a mate vanishes; it is kept at its last velocity while it may be hidden.
    velocity = np.array([0.0, 0.05])
    mate = np.array([[0.17, 0.0]])
    for hidden, kept in ((mate, True), (None, False)):
        tracker = MoverTracker(MoverParams())
        for k in range(50):
            t = 0.05 * k
            pose = Pose2D(0.0, 0.0, 0.0)
            centre = np.array([0.1, -0.12]) + velocity * t
            scan = disc_scan(pose, tuple(centre), 0.037)
            if 1.5 <= t < 2.1:  # next to the mate (its hits taken out): nothing seen
                scan = disc_scan(pose, (5.0, 5.0), 0.037)
            tracker.update(pose, scan, t, hidden, 0.077)
            positions, velocities = tracker.movers(t)
            if t >= 1.4 and (kept or not 1.75 <= t < 2.1):
                assert len(velocities) == 1, t
                assert velocities[0] == pytest.approx(velocity, abs=0.015)
                assert positions[0] == pytest.approx(centre, abs=0.03)
            elif t >= 1.75 and not kept:
                assert len(velocities) == 0  # unseen and not hidden: forgotten after fresh_s


def wall_scan(pose: Pose2D, wall_y: float) -> RangeScan:
    """Exact ring ranges to the infinite wall y = wall_y."""
    heading = RAYS + pose.yaw
    o_y = pose.y + ORIGIN * np.sin(heading)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (wall_y - o_y) / np.sin(heading)
    hits = np.isfinite(t) & (t > 0) & (t < RANGE)
    return RangeScan(RAYS, np.where(hits, t, RANGE), hits, RANGE, ORIGIN)


def test_single_rays_sliding_along_a_wall_are_not_movers():
    tracker = MoverTracker(MoverParams())
    for k in range(60):  # 3 s at 6 cm/s, 0.1 m from a wall on the left
        t = 0.05 * k
        pose = Pose2D(0.06 * t, 0.0, 0.0)
        tracker.update(pose, wall_scan(pose, 0.1), t)
    assert len(tracker.movers(t)[0]) == 0


def closest_approach(speed, pose, centre, velocity, horizon):
    """Closed form: the least distance of robot and mover over [0, horizon] (linear motions)."""
    r0 = np.asarray(centre) - (pose.x, pose.y)
    v = np.asarray(velocity) - speed * np.array([math.cos(pose.yaw), math.sin(pose.yaw)])
    t = 0.0 if not v.any() else float(np.clip(-(r0 @ v) / (v @ v), 0.0, horizon))
    return float(np.hypot(*(r0 + v * t)))


NONE = np.zeros((0, 2))
LIMITS = (0.1, 0.03, 3.0)  # fastest candidate, reverse speed, turn-rate limit


def drive_past(mover_start, mover_velocity, seconds=14.0, dt=0.05):
    """Closed loop: a unicycle heading for (1, 0) at 8 cm/s, steered by a proportional
    heading law, and choose_motion on the mover's exact state each tick. Returns the robot's
    and the mover's positions per tick."""
    params = MoverParams()
    pose = Pose2D(0.0, 0.0, 0.0)
    mover = np.asarray(mover_start, dtype=float)
    robots, movers = [], []
    for _ in range(int(seconds / dt)):
        bearing = math.atan2(-pose.y, 1.0 - pose.x)
        wanted = Motion(0.08, 3.0 * math.remainder(bearing - pose.yaw, math.tau))
        preferred = 0.08 * np.array([math.cos(bearing), math.sin(bearing)])
        around = Surroundings(mover[None], np.asarray([mover_velocity]), NONE, NONE, NONE)
        chosen = choose_motion(pose, wanted, preferred, LIMITS, around, params) or wanted
        yaw = pose.yaw + chosen.omega * dt
        pose = Pose2D(
            pose.x + chosen.v * dt * math.cos(yaw), pose.y + chosen.v * dt * math.sin(yaw), yaw
        )
        mover = mover + np.asarray(mover_velocity) * dt
        robots.append((pose.x, pose.y))
        movers.append(mover.copy())
    return np.array(robots), np.array(movers)


def test_a_robot_crossing_ahead_is_passed_behind_with_the_clearance():
    params = MoverParams()
    # It crosses the way at x = 0.3 going +y at 5 cm/s; driving straight on meets it, and
    # it is too close to pass in front of.
    start, velocity = (0.3, -0.12), (0.0, 0.05)
    straight = closest_approach(0.08, Pose2D(0.0, 0.0, 0.0), start, velocity, 10.0)
    assert straight < 0.074  # the undisturbed robot would touch it (two e-puck radii)
    robot, mover = drive_past(start, velocity)
    gap = np.hypot(*(robot - mover).T)
    assert gap.min() >= params.clearance_m - 0.01
    crossing = int(np.argmax(robot[:, 0] >= 0.3))
    assert crossing > 0 and robot[-1, 0] > 0.6  # it got past, not waited for good
    assert robot[crossing, 1] < mover[crossing, 1]  # behind the mover, not in front of it


def test_no_change_for_a_mover_going_away_and_escape_from_one_coming_from_behind():
    params = MoverParams()
    pose = Pose2D(0.0, 0.0, 0.0)
    wanted = Motion(0.05, 0.0)
    preferred = np.array([0.05, 0.0])
    away = Surroundings(np.array([[0.15, -0.1]]), np.array([[0.0, -0.1]]), NONE, NONE, NONE)
    assert choose_motion(pose, wanted, preferred, LIMITS, away, params) is None
    # Standing, a robot comes straight at it from behind: it moves off and keeps clear.
    robot, mover = drive_past((-0.3, 0.0), (0.06, 0.0), seconds=6.0)
    assert np.hypot(*(robot - mover).T).min() > 0.074
