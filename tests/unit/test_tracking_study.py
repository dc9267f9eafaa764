"""The tracking study's world variants: each controller gets a drive that fits its stack, and
the conditions switch the payload and the world's own disturbance on and off."""

from __future__ import annotations

from pathlib import Path

import pytest

from lfbullet.studies.tracking import CONDITIONS, CONTROLLERS, PAYLOAD, acceptance, variant
from lfbullet.world.checks import check_world
from lfbullet.world.load import load_world

WORLD = Path(__file__).resolve().parents[2] / "worlds" / "li_chen_2005_torque.yaml"


@pytest.mark.parametrize("controller", list(CONTROLLERS))
@pytest.mark.parametrize("condition", CONDITIONS)
def test_variants_are_valid_worlds_with_the_conditions_applied(controller, condition):
    base = load_world(WORLD)
    world = variant(base, controller, condition)
    check_world(world)  # the drive fits the stack, τ̄d within bounds
    leader = world.robots[0]
    stack, drive = CONTROLLERS[controller]
    assert (world.agents["leader"].stack, leader.drive) == (stack, drive)
    assert leader.payload == (PAYLOAD if "payload" in condition else None)
    assert leader.disturbance == (base.robots[0].disturbance if "disturbance" in condition else ())
    assert world.agents["leader"].params.obstacles == base.agents["leader"].params.obstacles
    assert world.robots[1:] == base.robots[1:]


def test_acceptance_counts_seeds_where_nn_beats_pd_and_stays_near_its_nominal():
    rows = [
        {"controller": c, "condition": k, "seed": s, "rms_mm": v}
        for s, (nn_nom, nn_load, pd_load) in enumerate([(2.0, 2.5, 9.0), (2.0, 3.5, 3.0)])
        for c, k, v in (("nn", "nominal", nn_nom), ("nn", "payload", nn_load),
                        ("pd", "payload", pd_load), ("pd", "nominal", 1.0))
    ]  # fmt: skip
    (line,) = acceptance(rows)
    assert "NN < PD on 1/2 seeds" in line and "≤ 1.5 on 1/2 seeds (worst 1.75)" in line
