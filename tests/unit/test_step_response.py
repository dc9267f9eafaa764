"""Step metrics and ITAE against closed-form first- and second-order responses."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lfbullet.metrics.step_response import itae, step_metrics

T = np.linspace(0.0, 20.0, 200_001)


@pytest.mark.parametrize("tau", [0.2, 1.0, 2.5])
@pytest.mark.parametrize("band", [0.02, 0.05])
def test_first_order(tau, band):
    """1 - exp(-t/τ): rise τ ln 9, no overshoot, settling τ ln(1/band)."""
    m = step_metrics(T, 1.0 - np.exp(-T / tau), target=1.0, band=band)
    assert m.rise_time_s == pytest.approx(tau * math.log(9.0), rel=1e-4)
    assert m.overshoot_pct == 0.0
    assert m.settling_time_s == pytest.approx(tau * math.log(1.0 / band), rel=1e-4)


@pytest.mark.parametrize("zeta", [0.2, 0.5, 0.7])
def test_second_order_underdamped(zeta):
    """Overshoot exp(-πζ/√(1-ζ²)); settling where the oscillation last leaves the band."""
    wn = 3.0
    wd = wn * math.sqrt(1.0 - zeta**2)
    phi = math.acos(zeta)
    y = 1.0 - np.exp(-zeta * wn * T) * np.sin(wd * T + phi) / math.sqrt(1.0 - zeta**2)
    m = step_metrics(T, y, target=1.0, band=0.02)
    expected = 100.0 * math.exp(-math.pi * zeta / math.sqrt(1.0 - zeta**2))
    assert m.overshoot_pct == pytest.approx(expected, rel=1e-4)
    # Settling: the last time |y - 1| = 0.02, found independently on the dense closed form.
    last_out = T[np.flatnonzero(np.abs(y - 1.0) > 0.02)[-1]]
    assert m.settling_time_s == pytest.approx(last_out, abs=2e-4)
    # Rise 10-90 %: the crossings of the closed form, found by bisection.
    rise = _crossing(0.9, y) - _crossing(0.1, y)
    assert m.rise_time_s == pytest.approx(rise, abs=1e-4)


def _crossing(level: float, y: np.ndarray) -> float:
    return float(T[np.argmax(y >= level)])


def test_step_down_and_offset_is_the_same_shape():
    """A step from 3 down to 1 has the metrics of the unit step of the same shape."""
    up = 1.0 - np.exp(-T)
    a = step_metrics(T, up, target=1.0)
    b = step_metrics(T + 5.0, 3.0 - 2.0 * up, target=1.0)
    assert a.rise_time_s == pytest.approx(b.rise_time_s)
    assert a.settling_time_s == pytest.approx(b.settling_time_s)


def test_undefined_values():
    """Never reaching 90 %: no rise time; ending outside the band: no settling (oscillation)."""
    t = np.linspace(0.0, 10.0, 1001)
    slow = step_metrics(t, 0.5 * (1.0 - np.exp(-t)), target=1.0)
    assert math.isnan(slow.rise_time_s) and math.isnan(slow.settling_time_s)
    ringing = step_metrics(t, 1.0 - np.cos(3.0 * t), target=1.0)
    assert ringing.overshoot_pct == pytest.approx(100.0, abs=0.1)
    assert math.isnan(ringing.settling_time_s)
    with pytest.raises(ValueError):
        step_metrics(t, np.ones_like(t), target=1.0)


def test_final_value_target():
    """Without a target the last sample is the final value: a response to 2 normalises by 2."""
    y = 2.0 * (1.0 - np.exp(-T))
    assert step_metrics(T, y).rise_time_s == pytest.approx(math.log(9.0), rel=1e-4)


@pytest.mark.parametrize("tau", [0.3, 1.0])
def test_itae_of_first_order_is_tau_squared(tau):
    """∫ t e^(-t/τ) dt = τ²; the same step taken downwards and offset has the same ITAE."""
    y = 1.0 - np.exp(-T / tau)
    assert itae(T, y, target=1.0) == pytest.approx(tau**2, rel=1e-4)
    assert itae(T, 3.0 - 2.0 * y, target=1.0) == pytest.approx(tau**2, rel=1e-4)


def test_itae_counts_overshoot_that_settling_does_not_see():
    """Two responses with the same rise and settling inside the record: the one that overshoots
    (and comes back) has the larger ITAE."""
    tau = 0.5
    plain = 1.0 - np.exp(-T / tau)
    bump = plain + 0.3 * np.exp(-(((T - 1.5) / 0.4) ** 2))
    assert itae(T, bump, 1.0) > itae(T, plain, 1.0) + 0.1
