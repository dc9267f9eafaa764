"""Swarm control laws: Laplacian consensus, Mataric friend law (P / PI / NPI), Reynolds rules,
subsumption hysteresis and the motor-schema sum, against closed forms and hand-worked cases.

Closed loops integrate unicycle kinematics with exact relative range and bearing.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from lfbullet.control.arbitration import Subsumption, motor_schema
from lfbullet.control.consensus import (
    DisplacementLaw,
    LaplacianGains,
    consensus_error,
    displacement_error,
    laplacian_command,
)
from lfbullet.control.flocking import (
    FlockingParams,
    detour_goal,
    detour_side,
    migration_velocity,
    relative_positions,
    reynolds_velocity,
    velocity_to_twist,
)
from lfbullet.control.mataric import FriendLaw, MataricGains, npi_weight
from lfbullet.core.types import Pose2D


def range_bearing(pose: np.ndarray, other: np.ndarray) -> tuple[float, float]:
    dx, dy = other[0] - pose[0], other[1] - pose[1]
    return math.hypot(dx, dy), math.remainder(math.atan2(dy, dx) - pose[2], 2 * math.pi)


def step(pose: np.ndarray, u: float, omega: float, dt: float) -> np.ndarray:
    heading = pose[2] + 0.5 * omega * dt
    return pose + dt * np.array([u * math.cos(heading), u * math.sin(heading), omega])


@pytest.mark.parametrize("d0", [0.5, 0.3])
def test_laplacian_closes_a_range_bias_exponentially(d0: float) -> None:
    """Leader straight ahead, desired range B: u = K_u (d − B), d(t) = B + (d0 − B) e^{−K_u t}."""
    gains = LaplacianGains()
    bias, dt = 0.1414, 1e-3
    leader = np.array([0.0, 0.0])
    pose = np.array([-d0, 0.0, 0.0])
    for k in range(1, 3001):
        r, b = range_bearing(pose, leader)
        u, omega = laplacian_command(np.array([r]), np.array([b]), np.array([bias]), gains)
        pose = step(pose, float(u), float(omega), dt)
        if k % 500 == 0:
            expected = bias + (d0 - bias) * math.exp(-gains.k_u * k * dt)
            assert math.hypot(*pose[:2]) == pytest.approx(expected, abs=2e-4)


def test_laplacian_graph_reaches_the_biased_shape() -> None:
    """Two followers and a static leader on a complete graph settle at the slots' distances."""
    gains = LaplacianGains()
    slots = np.array([[0.0, 0.0], [-0.1, -0.1], [-0.1, 0.1]])
    desired = np.hypot(*(slots[:, None] - slots[None]).transpose(2, 0, 1))
    poses = np.array([[0.0, 0.0, 0.0], [-0.35, -0.05, 0.3], [-0.3, 0.3, -0.5]])
    for _ in range(4000):
        new = poses.copy()
        for i in (1, 2):
            others = [j for j in range(3) if j != i]
            rb = np.array([range_bearing(poses[i], poses[j]) for j in others])
            u, w = laplacian_command(rb[:, 0], rb[:, 1], desired[i, others], gains)
            new[i] = step(poses[i], float(u), float(w), 0.01)
        poses = new
    got = np.hypot(*(poses[:, None, :2] - poses[None, :, :2]).transpose(2, 0, 1))
    np.testing.assert_allclose(got, desired, atol=2e-3)


def test_consensus_error_is_the_sum_of_neighbour_pulls() -> None:
    ranges, bearings = np.array([0.3, 0.1]), np.array([0.0, math.pi / 2])
    error = consensus_error(ranges, bearings, np.array([0.2, 0.2]))
    np.testing.assert_allclose(error, [0.1, -0.1], atol=1e-12)
    halved = consensus_error(ranges, bearings, np.array([0.2, 0.2]), normalise=True)
    np.testing.assert_allclose(halved, error / 3.0)


def test_course_laplacian_drops_the_cos_factor() -> None:
    """The group's obstacle code: u = K_u Δr whatever the direction; ours scales by cos Δθ."""
    ranges, bearings, desired = np.array([0.3]), np.array([2.0]), np.array([0.1])
    ours = laplacian_command(ranges, bearings, desired, LaplacianGains())
    course = laplacian_command(
        ranges, bearings, desired, LaplacianGains(normalise=True, cos_factor=False)
    )
    assert float(course[0]) == pytest.approx(LaplacianGains().k_u * 0.2 / 2.0)
    assert float(ours[0]) == pytest.approx(LaplacianGains().k_u * 0.2 * math.cos(2.0))
    assert float(course[1]) == pytest.approx(float(ours[1]))


@pytest.mark.parametrize("yaw", [0.0, 1.0, -2.5])
def test_displacement_error_is_zero_on_the_shape_and_frame_independent(yaw: float) -> None:
    """Neighbours exactly at their slot offsets give zero error whatever the robot's heading;
    a neighbour displaced by δ (world) pulls by δ, seen in the robot frame."""
    offsets = np.array([[0.1, 0.1], [-0.1, -0.1]])
    pose = np.array([0.3, -0.2, yaw])
    rb = np.array([range_bearing(pose, pose[:2] + o) for o in offsets])
    zero = displacement_error(rb[:, 0], rb[:, 1], offsets, yaw)
    np.testing.assert_allclose(zero, [0.0, 0.0], atol=1e-12)
    moved = offsets + np.array([[0.05, 0.0], [0.0, 0.0]])
    rb = np.array([range_bearing(pose, pose[:2] + o) for o in moved])
    got = displacement_error(rb[:, 0], rb[:, 1], offsets, yaw)
    expected = [0.05 * math.cos(yaw), -0.05 * math.sin(yaw)]
    np.testing.assert_allclose(got, expected, atol=1e-12)


def test_distance_form_folds_a_path_graph_displacement_form_holds_it() -> None:
    """An echelon on a path graph L - 1 - 2, started as a column: the distance law only fixes
    the two edge lengths (any bend satisfies it), the displacement law restores the echelon."""
    slots = np.array([[0.0, 0.0], [-0.1, -0.1], [-0.2, -0.2]])
    edges = {1: (0, 2), 2: (1,)}
    finals = {}
    for form in ("distance", "displacement"):
        gains = LaplacianGains(form=form)
        law = DisplacementLaw(gains)
        poses = np.array([[0.0, 0.0, 0.0], [-0.14, 0.0, 0.0], [-0.28, 0.0, 0.0]])
        for _ in range(3000):
            new = poses.copy()
            for i, nbrs in edges.items():
                rb = np.array([range_bearing(poses[i], poses[j]) for j in nbrs])
                if form == "distance":
                    desired = np.array([np.hypot(*(slots[j] - slots[i])) for j in nbrs])
                    u, w = laplacian_command(rb[:, 0], rb[:, 1], desired, gains)
                else:
                    offsets = np.array([slots[j] - slots[i] for j in nbrs])
                    u, w = law.step(rb[:, 0], rb[:, 1], offsets, poses[i, 2], 0.01)
                new[i] = step(poses[i], float(u), float(w), 0.01)
            poses = new
        finals[form] = np.hypot(*(poses[:, :2] - poses[0, :2] - slots).T).max()
    assert finals["displacement"] < 2e-3
    assert finals["distance"] > 0.05


def test_displacement_integral_removes_the_lag_behind_a_moving_leader() -> None:
    """A leader at 0.05 m/s along x: P trails by v/K_u, the world-frame integral closes it."""
    lags = {}
    for k_i in (0.0, 2.0):
        law = DisplacementLaw(LaplacianGains(form="displacement", k_i=k_i))
        leader, pose = np.array([0.1, 0.0]), np.array([0.0, 0.0, 0.0])
        for _ in range(int(60 / 0.05)):
            r, b = range_bearing(pose, leader)
            u, w = law.step(np.array([r]), np.array([b]), np.array([[0.1, 0.0]]), pose[2], 0.05)
            pose = step(pose, float(u), float(w), 0.05)
            leader = leader + np.array([0.05 * 0.05, 0.0])
        lags[k_i] = leader[0] - 0.1 - pose[0]
    assert lags[0.0] == pytest.approx(0.05 / LaplacianGains().k_u, rel=0.05)
    assert abs(lags[2.0]) < 0.002


def test_friend_law_course_integrand_integrates_the_bearing_error() -> None:
    """The group's code: PI integrates Δθ (Tustin), not Δr."""
    dt, n = 0.05, 40
    law = FriendLaw(MataricGains(controller="PI", integrand="bearing", k_i=0.1, i_limit_mps=10.0))
    for _ in range(n):
        u, _ = law.step(0.2, 0.5, 0.1, 0.3, dt)
    u_p = MataricGains().k_u * 0.1 * math.cos(0.2)
    assert float(u) == pytest.approx(u_p + 0.1 * dt * (n - 0.5) * 0.2)


def test_npi_sigmoid_is_one_at_zero_and_zero_at_alpha0() -> None:
    gains = MataricGains(controller="NPI")
    assert float(npi_weight(np.array(0.0), gains)) == pytest.approx(1.0, abs=1e-3)
    assert float(npi_weight(np.array(gains.alpha0), gains)) == pytest.approx(0.0, abs=1e-12)
    assert float(npi_weight(np.array(-gains.alpha0), gains)) == pytest.approx(0.0, abs=1e-12)
    assert float(npi_weight(np.array(math.pi), gains)) == pytest.approx(1.0 - gains.beta, abs=1e-3)


def test_friend_law_p_pi_npi_integrals() -> None:
    """Constant errors: P has no memory, PI integrates Δr (Tustin), NPI integrates Δr f(Δθ)."""
    dt, n = 0.05, 40
    cases = {}
    for controller in ("P", "PI", "NPI"):
        law = FriendLaw(MataricGains(controller=controller, k_i=0.1, i_limit_mps=10.0))
        for _ in range(n):
            u, omega = law.step(0.2, 0.5, 0.1, 0.3, dt)
        cases[controller] = (float(u), float(omega))
    gains = MataricGains()
    u_p = gains.k_u * 0.1 * math.cos(0.2)
    assert cases["P"] == pytest.approx((u_p, gains.k_omega * 0.2))
    # Tustin from a zero start: integral = dt * (n - 0.5) * g
    assert cases["PI"][0] == pytest.approx(u_p + 0.1 * dt * (n - 0.5) * 0.1)
    f = float(npi_weight(np.array(0.2), gains))
    assert cases["NPI"][0] == pytest.approx(u_p + 0.1 * dt * (n - 0.5) * 0.1 * f)


def test_friend_law_integral_is_clipped() -> None:
    law = FriendLaw(MataricGains(controller="PI", k_i=0.1, i_limit_mps=0.02))
    for _ in range(1000):
        u, _ = law.step(1.0, 0.0, 0.1, 0.0, 0.05)
    assert float(u) == pytest.approx(MataricGains().k_u * 0.9 + 0.02)


def test_mataric_pi_removes_the_p_lag_behind_a_moving_friend() -> None:
    """A friend driving ahead at 0.05 m/s: P settles Δr = v/K_u behind, PI closes it."""
    errors = {}
    for controller in ("P", "PI"):
        law = FriendLaw(MataricGains(controller=controller, k_i=0.2))
        friend, pose = np.array([0.2, 0.0]), np.array([0.0, 0.0, 0.0])
        for _ in range(int(60 / 0.05)):
            r, b = range_bearing(pose, friend)
            u, omega = law.step(r, b, 0.1414, 0.0, 0.05)
            pose = step(pose, float(u), float(omega), 0.05)
            friend = friend + np.array([0.05 * 0.05, 0.0])
        errors[controller] = range_bearing(pose, friend)[0] - 0.1414
    assert errors["P"] == pytest.approx(0.05 / MataricGains().k_u, rel=0.02)
    assert abs(errors["PI"]) < 0.005


def test_reynolds_rules_by_hand() -> None:
    p = FlockingParams(
        cohesion_weight=1.0, cohesion_threshold_m=0.2, separation_weight=1.0,
        separation_threshold_m=0.15, migration_weight=0.5,
    )  # fmt: skip
    rel = relative_positions(np.array([0.5, 0.1]), np.array([0.0, math.pi / 2]))
    np.testing.assert_allclose(rel, [[0.5, 0.0], [0.0, 0.1]], atol=1e-12)
    # centroid (0.25, 0.05) beyond 0.2 m: cohesion; the mate at 0.1 m pushes by 1/0.1 = 10
    np.testing.assert_allclose(reynolds_velocity(rel, p), [0.25, 0.05 - 10.0], atol=1e-9)
    near = relative_positions(np.array([0.12, 0.12]), np.array([0.0, math.pi]))
    np.testing.assert_allclose(reynolds_velocity(near, p), [0.0, 0.0], atol=1e-9)
    assert reynolds_velocity(np.zeros((0, 2)), p).tolist() == [0.0, 0.0]
    batched = reynolds_velocity(np.stack([rel, rel]), p)
    assert batched.shape == (2, 2)
    urge = migration_velocity(Pose2D(1.0, 1.0, math.pi / 2), (1.0, 3.0), 0.5)
    np.testing.assert_allclose(urge, [1.0, 0.0], atol=1e-12)
    twist = velocity_to_twist(np.array([0.0, 0.1]), 2.0)
    assert twist.v == pytest.approx(0.0, abs=1e-12)
    assert twist.omega == pytest.approx(math.pi)


def test_subsumption_enters_and_leaves_with_hysteresis() -> None:
    arbiter = Subsumption(enter=1800.0, leave=70.0)
    quiet, side, front = np.zeros(8), np.zeros(8), np.zeros(8)
    side[2] = 3000.0  # ps2 (right side) is not a front sensor: no entry
    front[7] = 1900.0
    assert not arbiter.update(side)
    assert arbiter.update(front)
    mid = np.full(8, 100.0)  # between the thresholds: stays in avoidance
    assert arbiter.update(mid)
    assert arbiter.update(side)
    assert not arbiter.update(quiet)
    assert not arbiter.update(mid)


def test_motor_schema_is_the_weighted_sum() -> None:
    out = motor_schema(np.array([[1.0, 2.0], [3.0, -1.0]]), np.array([0.5, 2.0]))
    np.testing.assert_allclose(out, [6.5, -1.0])


@pytest.mark.parametrize(
    ("bearing", "side"), [(0.6, -1.0), (-0.6, 1.0), (0.05, -1.0), (-0.05, -1.0)]
)
def test_detour_side_passes_away_from_the_other_leader(bearing: float, side: float) -> None:
    """Rival on the left: pass right; on the right: pass left; dead ahead: keep right."""
    assert detour_side(bearing) == side


def test_detour_goal_moves_the_goal_sideways_of_the_line() -> None:
    """Heading north to (0, 2): left is −x; a leader heading east to (2, 0): left is +y."""
    north = detour_goal(Pose2D(0.0, 0.0, 0.0), (0.0, 2.0), 0.5, 1.0)
    assert north == pytest.approx((-0.5, 2.0))
    east_right = detour_goal(Pose2D(0.0, 0.0, 0.0), (2.0, 0.0), 0.5, -1.0)
    assert east_right == pytest.approx((2.0, -0.5))
