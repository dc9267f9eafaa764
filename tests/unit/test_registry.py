"""The stack registry: one class per name, and what a stack needs is checked at load."""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from lfbullet.agents.base import Agent
from lfbullet.core import registry
from lfbullet.world import WorldError, parse_world


@dataclass(frozen=True)
class _NoParams:
    pass


@pytest.fixture
def clean_registry():
    saved = dict(registry.stacks())
    yield
    registry.stacks().clear()
    registry.stacks().update(saved)


def test_a_second_class_under_a_taken_name_is_refused(clean_registry):
    with pytest.raises(ValueError, match=r"registered twice.*braitenberg.*test_registry"):

        @registry.register_stack("braitenberg", _NoParams, doc="a copy")
        class Impostor(Agent):
            pass


def test_the_same_class_registered_again_is_kept(clean_registry):
    for _ in range(2):

        @registry.register_stack("twice_same", _NoParams, doc="same class")
        class Same(Agent):
            pass

    assert registry.stacks()["twice_same"].build.__qualname__.endswith("Same")


def test_unknown_needs_are_refused():
    with pytest.raises(ValueError, match="unknown needs"):
        registry.register_stack("nothing", _NoParams, doc="x", needs=("lidar",))


def test_needs_declared_at_registration_are_checked_at_load(clean_registry):
    @registry.register_stack("needs_ring", _NoParams, doc="reads the ring", needs=("ring",))
    class NeedsRing(Agent):
        pass

    text = """
name: needs_ring
sim: {duration_s: 1.0, stop: duration}
arena: {size: [1.0, 1.0]}
robots: [{name: a, role: scout, pose: [0.0, 0.0, 0.0]}]
agents: {scout: {stack: needs_ring}}
sensors: {scout: {ring: null}}
"""
    with pytest.raises(WorldError, match=r"sensors\.scout\.ring.*needs_ring"):
        parse_world(text, "t.yaml")
