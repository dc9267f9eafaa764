"""Flocking and formation metrics against values worked out by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lfbullet.metrics.swarm import V_MAX_MPS, flocking_series, formation_series


def test_flocking_metric_by_hand() -> None:
    """Two robots 0.2 m apart (D = 0.2), headings 0 and π/2, both moving at v_max along x."""
    dt = 0.05
    step = V_MAX_MPS * dt
    t = np.array([0.0, dt, 2 * dt])
    xy = np.array([[[0.0, 0.0], [0.2, 0.0]]]) + np.array([[[k * step, 0.0]] for k in range(3)])
    yaw = np.tile([0.0, math.pi / 2], (3, 1))
    series = flocking_series(t, xy, yaw, spacing=0.2)
    # o = 1 − (π/2)/π = 0.5; d = 1/(1 + 0.1) · min(1, 1/(1 − 0.2 + 0.2)²) = 1/1.1; v = 1
    np.testing.assert_allclose(series.terms["orientation"], [0.5, 0.5])
    np.testing.assert_allclose(series.terms["distance"], [1 / 1.1, 1 / 1.1])
    np.testing.assert_allclose(series.terms["velocity"], [1.0, 1.0])
    np.testing.assert_allclose(series.value, [0.5 / 1.1, 0.5 / 1.1])
    np.testing.assert_allclose(series.t, t[1:])


def test_flocking_distance_term_on_either_side_of_the_target() -> None:
    """Three robots on a line 0.1 m apart, D = 0.2; headings wrap (π − ε vs −π + ε agree)."""
    t = np.array([0.0, 1.0])
    xy = np.array([[[0.0, 0.0], [0.1, 0.0], [0.2, 0.0]]] * 2)
    yaw = np.array([[math.pi - 0.01, -math.pi + 0.01, math.pi - 0.01]] * 2)
    series = flocking_series(t, xy, yaw, spacing=0.2)
    spread = (0.1 + 0.0 + 0.1) / 3
    pair = (min(0.1 / 0.2, 1 / 0.9**2) * 2 + min(0.2 / 0.2, 1.0)) / 3  # gaps 0.1, 0.1, 0.2
    assert series.terms["distance"][0] == pytest.approx(pair / (1 + spread))
    assert series.terms["orientation"][0] == pytest.approx(1 - (0.02 + 0.0 + 0.02) / 3 / math.pi)
    assert series.value[0] == 0.0  # nobody moved


def test_formation_metric_by_hand() -> None:
    """Leader and one follower: follower 0.05 m off its slot, centroid moving at v_max / 2."""
    dt = 0.1
    t = np.array([0.0, dt])
    slots = np.array([[0.0, 0.0], [-0.1, -0.1]])
    move = 0.5 * V_MAX_MPS * dt
    xy = np.array([[[0.0, 0.0], [-0.1, -0.15]], [[move, 0.0], [-0.1 + move, -0.15]]])
    series = formation_series(t, xy, leader=0, slots=slots)
    # d = 1 / (1 + (0 + 0.05)/2) = 1/1.025; v = 0.5
    assert series.terms["distance"][0] == pytest.approx(1 / 1.025)
    assert series.terms["velocity"][0] == pytest.approx(0.5)
    assert series.value[0] == pytest.approx(0.5 / 1.025)
