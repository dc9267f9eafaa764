"""The torque trackers on a numpy unicycle with known dynamics (tests/unicycle.py).

Closed forms: the PD baseline's steady lag under a constant drag is F_d / (k1 λ) (the filtered
error settles where K z̃ balances the drag); the adaptive NN removes that lag, and its weights
stay bounded over a 600 s run with a noisy disturbance (e-modification).
"""

from __future__ import annotations

import numpy as np
import pytest

from lfbullet.control.nn_tracking import TorqueGains, input_matrix, rotation
from lfbullet.control.reference import MovingReference
from lfbullet.control.tracking import Polyline
from lfbullet.core.robot_model import EPUCK
from tests.unicycle import li_chen_path, loop_path, run

R = EPUCK.wheel_radius_m


def straight(length: float = 2.0) -> Polyline:
    return Polyline(np.c_[np.linspace(0.0, length, 201), np.zeros(201)])


def test_input_matrix_maps_equal_torques_to_pure_thrust_and_opposite_to_pure_turn():
    g = input_matrix(EPUCK, 0.03)
    assert g @ [1e-3, 1e-3] == pytest.approx([2e-3 / R, 0.0])
    turn = g @ [-1e-3, 1e-3]  # b τ / r is the yaw moment; divided by d on η₂ = d ω
    assert turn == pytest.approx([0.0, EPUCK.axle_m * 1e-3 / R / 0.03])
    assert rotation(0.3) @ rotation(0.3).T == pytest.approx(np.eye(2))


def test_reference_ramps_cruises_and_brakes_to_rest_at_the_end():
    path, v, a, dt = straight(1.0), 0.06, 0.1, 0.05
    ref = MovingReference(path, v, a)
    speeds, ticks = [], 0
    while not ref.finished:
        state = ref.advance(dt)
        speeds.append(np.linalg.norm(state.dp))
        ticks += 1
        assert np.linalg.norm(state.ddp) <= a + 1e-9
    assert max(speeds) == pytest.approx(v)
    assert ref.s == pytest.approx(path.length)
    # trapezoid: L / v + v / a seconds (one tick of discretisation either way)
    assert ticks * dt == pytest.approx(1.0 / v + v / a, abs=2 * dt)


def test_reference_on_a_circle_has_centripetal_acceleration_v2_over_r():
    radius, v = 0.3, 0.06
    ref = MovingReference(loop_path(radius), v, 0.1)
    for _ in range(60):  # 3 s: past the ramp, cruising
        state = ref.advance(0.05)
    centre = np.array([0.0, radius])
    inward = (centre - state.p) / np.linalg.norm(centre - state.p)
    assert state.ddp @ inward == pytest.approx(v * v / radius, rel=0.02)


def test_pd_lags_by_the_closed_form_under_constant_drag_and_the_nn_removes_it():
    drag = 4e-4  # N m on each wheel, against the motion
    gains = TorqueGains()
    lag = (2 * drag / R) / (gains.k_forward * gains.lam)  # F_d / (k1 λ), metres
    pd = run("pd", straight(), 25.0, disturbance=lambda t: np.array([drag, drag]))
    nn = run("nn", straight(), 25.0, disturbance=lambda t: np.array([drag, drag]))
    late = pd.t > 15.0
    assert pd.error[late] == pytest.approx(lag, rel=0.03)
    assert nn.error[late].max() < 0.05 * lag


@pytest.mark.parametrize("seed", [0, 1])
def test_nn_error_converges_on_the_li_chen_path_with_payload_and_drag(seed):
    """Payload +50 % and an uneven drag: the error dies out once the network has learnt.

    The reference ramps up for 0.6 s, cruises until ~17 s, then brakes to rest at the goal;
    each change of acceleration is new to the network and costs a transient.
    """
    drag = np.array([6e-4, 2e-4])
    result = run(
        "nn",
        li_chen_path(),
        25.0,
        mass_kg=0.225,
        inertia_kgm2=1.6e-4,
        disturbance=lambda t: drag,
        seed=seed,
    )
    early = result.error[result.t < 5.0]
    cruise = result.error[(result.t > 8.0) & (result.t < 16.5)]
    assert cruise.max() < 0.02 * early.max()
    assert result.error[-1] < 1e-4  # at rest on the end of the path
    pd = run("pd", li_chen_path(), 25.0, mass_kg=0.225, inertia_kgm2=1.6e-4,
             disturbance=lambda t: drag, seed=seed)  # fmt: skip
    assert np.sqrt(np.mean(result.error**2)) < 0.25 * np.sqrt(np.mean(pd.error**2))


def test_weights_stay_bounded_over_600_s_with_a_noisy_disturbance():
    """e-modification: ‖Ŵ‖, ‖V̂‖ level off; they do not drift up over ten minutes of noise."""
    rng = np.random.default_rng(3)
    noise = rng.uniform(-1.0, 1.0, (6000, 2)) * 8e-4  # held for 0.1 s each
    bias = np.array([3e-4, -2e-4])
    result = run(
        "nn",
        loop_path(0.3, turns=20),
        600.0,
        disturbance=lambda t: bias + noise[min(int(t * 10), len(noise) - 1)],
        substeps=3,
    )
    norms = result.weights
    assert np.isfinite(norms).all()
    first, second = norms[result.t < 300.0], norms[result.t >= 300.0]
    assert (second.max(axis=0) <= 1.05 * first.max(axis=0) + 1e-3).all()
    settled = result.error[(result.t > 60.0) & (result.t < 300.0)]
    assert result.error[result.t >= 300.0].max() <= 1.5 * settled.max()  # no slow blow-up
    assert settled.max() < 0.02
